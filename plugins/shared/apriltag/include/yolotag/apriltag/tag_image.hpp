#pragma once
// The family's own image of one tag (libapriltag's apriltag_to_image, built from the code
// bits): what every renderer of markers draws (the test renderer, the sim), so a rendered
// marker decodes with the corner order corner_convention.hpp documents.

#include <array>
#include <string>

#include <opencv2/core/mat.hpp>

namespace yolotag::apriltag {

struct TagImage {
  cv::Mat cells;            // CV_8UC1, total_width x total_width cells, row 0 at the top; 0 or 255
  int total_width = 0;      // cells across the image (includes its outer ring)
  int border_start = 0;     // first cell of the black square (row and column)
  int width_at_border = 0;  // cells across the black square whose edge the map's `size` gives
  bool reversed_border = false;
};

// Throws std::invalid_argument naming the family (see create_family) or the id range.
TagImage family_tag_image(const std::string& family, int id);

// Cell coordinates of the family's image (cell edges at integers, row 0 at the top) -> image
// pixels: the homography that puts the square's cells [border_start, border_start +
// width_at_border] onto `corners` (TL, TR, BR, BL, OpenCV pixels). In single precision, as the
// reference (train/gen/code_decode.py: cv2.getPerspectiveTransform on float32 points).
cv::Matx33d cells_to_image(int border_start, int width_at_border, const std::array<cv::Point2d, 4>& corners);

// Number of codes in the family (valid ids are 0 .. count-1).
int family_size(const std::string& family);

}  // namespace yolotag::apriltag
