#include "blurred_marker.hpp"

#include "template_fit.hpp"
#include "yolotag/apriltag/code_reader.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace yolotag::yolov8 {

std::optional<BlurredMarker> read_blurred_marker(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                                 const apriltag::BlurredCodeReader& reader,
                                                 const apriltag::BlurredLimits& limits) {
  const apriltag::BlurredReading first = reader.guess(grey, corners);
  if (first.id < 0 || first.explained < kBlurredFirstMinExplained) return std::nullopt;
  const std::array<cv::Point2d, 4> tag_order = apriltag::CodeReader::tag_corners(corners, first.rotation);
  const TemplateFit fit = fit_tag_template(grey, tag_order, apriltag::family_tag_image(reader.family(), first.id));
  if (!fit.ok) return std::nullopt;
  const apriltag::BlurredReading second = reader.read(grey, fit.corners, limits, apriltag::BlurredGuards::kRivalsOnly);
  if (!second.ok) return std::nullopt;
  BlurredMarker m;
  m.id = second.id;
  m.reading = second;
  m.sigma_cells = fit.sigma_cells;
  // The fitted corners are in the first code's order; the second read may have turned them.
  m.corners = apriltag::CodeReader::tag_corners(fit.corners, second.rotation);
  return m;
}

}  // namespace yolotag::yolov8
