#include "region_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/corner_convention.hpp"
#include "yolotag/apriltag/families.hpp"
#include "yolotag/common/box.hpp"

namespace yolotag::yolov8 {

struct RegionDecoder::Impl {
  apriltag::FamilyPtr family;
  apriltag_detector_t* detector = nullptr;
  double min_margin = 0.0;
  ~Impl() {
    // The detector holds a pointer to the family: destroy it first.
    if (detector) apriltag_detector_destroy(detector);
  }
};

// The shared table: every family the apriltag detector takes decodes here too.
const std::vector<std::string>& RegionDecoder::families() { return apriltag::family_names(); }

double RegionDecoder::default_margin(const std::string& family) {
  return 0.3 + apriltag::code_reach_beyond_tag36h11(family);
}

RegionDecoder::RegionDecoder(const std::string& family, int max_hamming, double min_decision_margin)
    : impl_(std::make_unique<Impl>()) {
  impl_->family = apriltag::create_family(family);  // throws std::invalid_argument naming the known ones
  impl_->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(impl_->detector, impl_->family.get(), max_hamming);
  // The crop is already at (or above) full resolution and small: no decimation, one thread.
  impl_->detector->quad_decimate = 1.0f;
  impl_->detector->quad_sigma = 0.0f;
  impl_->detector->refine_edges = true;
  impl_->detector->decode_sharpening = 0.25;
  impl_->detector->nthreads = 1;
  impl_->min_margin = min_decision_margin;
}

RegionDecoder::~RegionDecoder() = default;

std::optional<DecodedMarker> RegionDecoder::decode(const cv::Mat& grey, const cv::Rect2d& box, double margin,
                                                   double min_side_px) const {
  CV_Assert(grey.type() == CV_8UC1);
  const double grow = std::max(4.0, margin * std::max(box.width, box.height));
  const cv::Rect2d want(box.x - grow, box.y - grow, box.width + 2 * grow, box.height + 2 * grow);
  const cv::Rect crop = cv::Rect(cv::Point(static_cast<int>(std::floor(want.x)), static_cast<int>(std::floor(want.y))),
                                 cv::Point(static_cast<int>(std::ceil(want.br().x)), static_cast<int>(std::ceil(want.br().y)))) &
                        cv::Rect(0, 0, grey.cols, grey.rows);
  if (crop.width < 8 || crop.height < 8) return std::nullopt;
  const double side = std::max(1.0, std::min(box.width, box.height));
  const double up = std::clamp(min_side_px / side, 1.0, 4.0);
  cv::Mat patch;
  if (up > 1.0) {
    cv::resize(grey(crop), patch, cv::Size(), up, up, cv::INTER_CUBIC);
  } else {
    patch = grey(crop).clone();
  }
  image_u8_t im{patch.cols, patch.rows, static_cast<int32_t>(patch.step), patch.data};
  zarray_t* found = apriltag_detector_detect(impl_->detector, &im);
  std::optional<DecodedMarker> best;
  double best_overlap = 0.05;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det;
    zarray_get(found, i, &det);
    if (det->decision_margin < impl_->min_margin) continue;
    DecodedMarker m;
    m.id = det->id;
    m.hamming = det->hamming;
    m.decision_margin = det->decision_margin;
    // The patch is the crop upscaled by `up`: the shared convention maps it back to the frame.
    m.corners = apriltag::framework_corners(*det, up, cv::Point2d(crop.x, crop.y));
    const double ov = common::iou(common::box_of(m.corners), box);
    if (ov > best_overlap) best_overlap = ov, best = m;
  }
  apriltag_detections_destroy(found);
  return best;
}

}  // namespace yolotag::yolov8
