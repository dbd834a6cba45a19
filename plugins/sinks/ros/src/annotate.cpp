#include "annotate.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

namespace yolotag::ros1 {

cv::Mat annotate(const cv::Mat& image, const std::vector<Detection>& detections,
                 const PoseEstimate* pose) {
  cv::Mat out;
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  } else {
    out = image.clone();
  }
  const double scale = std::max(0.4, out.cols / 1200.0);
  const int thick = std::max(1, static_cast<int>(std::lround(out.cols / 400.0)));
  for (const Detection& d : detections) {
    std::vector<cv::Point> poly;
    for (const auto& c : d.corners) poly.emplace_back(cvRound(c.x), cvRound(c.y));
    cv::polylines(out, poly, true, cv::Scalar(0, 255, 0), thick, cv::LINE_AA);
    cv::circle(out, poly[kTopLeft], 2 * thick + 1, cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
    cv::putText(out, std::to_string(d.id), poly[kTopLeft] + cv::Point(3 * thick, -3 * thick),
                cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 255, 255), thick, cv::LINE_AA);
  }
  if (pose != nullptr && pose->valid) {
    const PoseXyzYaw v = pose->xyz_yaw();
    char text[128];
    std::snprintf(text, sizeof text, "x %.2f  y %.2f  z %.2f  yaw %.1f deg", v.x, v.y, v.z,
                  v.yaw * 180.0 / M_PI);
    cv::putText(out, text, cv::Point(8, static_cast<int>(24 * scale + 4)), cv::FONT_HERSHEY_SIMPLEX,
                scale, cv::Scalar(255, 255, 255), thick + 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace yolotag::ros1
