#include "yolotag/apriltag/tag_image.hpp"

#include <cstdint>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/families.hpp"

namespace yolotag::apriltag {

TagImage family_tag_image(const std::string& family, int id) {
  FamilyPtr fam = create_family(family);
  if (id < 0 || static_cast<std::uint32_t>(id) >= fam->ncodes) {
    throw std::invalid_argument("tag id " + std::to_string(id) + " is not in " + family + " (0.." +
                                std::to_string(fam->ncodes - 1) + ")");
  }
  image_u8_t* im = apriltag_to_image(fam.get(), id);
  TagImage out;
  out.cells = cv::Mat(im->height, im->width, CV_8UC1);
  for (int r = 0; r < im->height; ++r)
    for (int c = 0; c < im->width; ++c) out.cells.at<std::uint8_t>(r, c) = im->buf[r * im->stride + c] ? 255 : 0;
  image_u8_destroy(im);
  out.total_width = fam->total_width;
  out.width_at_border = fam->width_at_border;
  out.reversed_border = fam->reversed_border;
  out.border_start = (fam->total_width - fam->width_at_border) / 2;
  return out;
}

cv::Matx33d cells_to_image(int border_start, int width_at_border, const std::array<cv::Point2d, 4>& corners) {
  const float b = static_cast<float>(border_start), w = static_cast<float>(width_at_border);
  const cv::Point2f src[4] = {{b, b}, {b + w, b}, {b + w, b + w}, {b, b + w}};
  cv::Point2f dst[4];
  for (int i = 0; i < 4; ++i) dst[i] = cv::Point2f(static_cast<float>(corners[i].x), static_cast<float>(corners[i].y));
  return cv::Matx33d(cv::getPerspectiveTransform(src, dst));
}

int family_size(const std::string& family) { return static_cast<int>(create_family(family)->ncodes); }

}  // namespace yolotag::apriltag
