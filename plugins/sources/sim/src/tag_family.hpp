#pragma once
// Bit patterns of fiducial markers: the shared apriltag library's tag images (libapriltag's
// own apriltag_to_image), so that libapriltag decodes our markers with the corner order the
// framework documents.

#include <cstdint>
#include <string>
#include <vector>

namespace yolotag::sim {

struct TagPattern {
  std::string family;
  int id = -1;
  int total_width = 0;      // cells across the family's image (includes its outer white ring)
  int width_at_border = 0;  // cells across the black square whose edge the map's `size` gives
  bool reversed_border = false;
  std::vector<std::uint8_t> cells;  // total_width^2, row-major, row 0 at the top; 0 black, 255 white

  std::uint8_t cell(int row, int col) const { return cells[row * total_width + col]; }
  // First cell row/column of the black square inside the image.
  int border_start() const { return (total_width - width_at_border) / 2; }
};

// The families of the shared table with a square black border (the ones a map's `size`
// describes): tag16h5, tag25h9, tag36h10, tag36h11, tagStandard41h12, tagStandard52h13.
const std::vector<std::string>& supported_families();
bool is_supported_family(const std::string& family);

// Throws std::invalid_argument naming the family (and the supported ones) or the id range.
TagPattern make_tag_pattern(const std::string& family, int id);

// Number of codes in the family (valid ids are 0 .. count-1).
int family_size(const std::string& family);

}  // namespace yolotag::sim
