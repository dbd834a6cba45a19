#include "blurred_marker.hpp"

#include "template_fit.hpp"
#include "yolotag/apriltag/code_reader.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace yolotag::yolov8 {

std::optional<BlurredFit> fit_blurred_marker(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                             const apriltag::BlurredCodeReader& reader) {
  const apriltag::BlurredReading first = reader.guess(grey, corners);
  if (first.id < 0 || first.explained < kBlurredFirstMinExplained) return std::nullopt;
  const std::array<cv::Point2d, 4> tag_order = apriltag::CodeReader::tag_corners(corners, first.rotation);
  const TemplateFit fit = fit_tag_template(grey, tag_order, apriltag::family_tag_image(reader.family(), first.id));
  if (!fit.ok) return std::nullopt;
  return BlurredFit{reader.fit(grey, fit.corners), fit.corners, fit.sigma_cells};
}

std::optional<BlurredMarker> read_blurred_marker(const cv::Mat& grey, const std::array<cv::Point2d, 4>& corners,
                                                 const apriltag::BlurredCodeReader& reader,
                                                 const apriltag::BlurredLimits& limits) {
  const std::optional<BlurredFit> f = fit_blurred_marker(grey, corners, reader);
  if (!f) return std::nullopt;
  const apriltag::BlurredReading& r = f->reading;
  if (r.refusal == apriltag::BlurredRefusal::kNoFit ||
      !(r.log_ratio >= limits.min_log_ratio && r.explained >= limits.min_explained))
    return std::nullopt;
  if (reader.guard(grey, f->corners, r, apriltag::BlurredGuards::kRivalsOnly) != apriltag::BlurredRefusal::kNone)
    return std::nullopt;
  BlurredMarker m;
  m.id = r.id;
  m.reading = r;
  m.reading.ok = true;
  m.reading.refusal = apriltag::BlurredRefusal::kNone;
  m.sigma_cells = f->sigma_cells;
  // The fitted corners are in the first code's order; the second read may have turned them.
  m.corners = apriltag::CodeReader::tag_corners(f->corners, r.rotation);
  return m;
}

}  // namespace yolotag::yolov8
