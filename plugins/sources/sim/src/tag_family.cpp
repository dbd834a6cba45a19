#include "tag_family.hpp"

#include <stdexcept>

#include "yolotag/apriltag/families.hpp"
#include "yolotag/apriltag/tag_image.hpp"

namespace yolotag::sim {

// The families and the tag images are the shared apriltag library's; the sim only keeps the
// cells in the layout its texture code reads.

const std::vector<std::string>& supported_families() { return apriltag::square_border_family_names(); }

bool is_supported_family(const std::string& family) { return apriltag::has_square_border(family); }

int family_size(const std::string& family) {
  if (!is_supported_family(family)) make_tag_pattern(family, 0);  // throws the message
  return apriltag::family_size(family);
}

TagPattern make_tag_pattern(const std::string& family, int id) {
  if (!is_supported_family(family))
    throw std::invalid_argument("tag family '" + family + "' is not supported (supported: " +
                                apriltag::join_names(supported_families()) + ")");
  const apriltag::TagImage image = apriltag::family_tag_image(family, id);
  TagPattern p;
  p.family = family;
  p.id = id;
  p.total_width = image.total_width;
  p.width_at_border = image.width_at_border;
  p.reversed_border = image.reversed_border;
  p.cells.assign(image.cells.begin<std::uint8_t>(), image.cells.end<std::uint8_t>());
  return p;
}

}  // namespace yolotag::sim
