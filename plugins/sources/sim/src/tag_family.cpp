#include "tag_family.hpp"

#include <memory>
#include <stdexcept>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>
}

namespace yolotag::sim {
namespace {

struct FamilyFns {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
};

const FamilyFns kFamilies[] = {
    {"tag16h5", tag16h5_create, tag16h5_destroy},
    {"tag25h9", tag25h9_create, tag25h9_destroy},
    {"tag36h10", tag36h10_create, tag36h10_destroy},
    {"tag36h11", tag36h11_create, tag36h11_destroy},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy},
};

const FamilyFns& find_family(const std::string& family) {
  for (const auto& f : kFamilies)
    if (family == f.name) return f;
  std::string list;
  for (const auto& f : kFamilies) list += std::string(list.empty() ? "" : ", ") + f.name;
  throw std::invalid_argument("tag family '" + family + "' is not supported (supported: " + list + ")");
}

// Owns a family for the duration of one call.
struct FamilyHandle {
  explicit FamilyHandle(const FamilyFns& f) : fns(f), fam(f.create()) {}
  ~FamilyHandle() { fns.destroy(fam); }
  FamilyHandle(const FamilyHandle&) = delete;
  FamilyHandle& operator=(const FamilyHandle&) = delete;
  const FamilyFns& fns;
  apriltag_family_t* fam;
};

}  // namespace

const std::vector<std::string>& supported_families() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& f : kFamilies) v.emplace_back(f.name);
    return v;
  }();
  return names;
}

bool is_supported_family(const std::string& family) {
  for (const auto& f : kFamilies)
    if (family == f.name) return true;
  return false;
}

int family_size(const std::string& family) {
  FamilyHandle h(find_family(family));
  return static_cast<int>(h.fam->ncodes);
}

TagPattern make_tag_pattern(const std::string& family, int id) {
  FamilyHandle h(find_family(family));
  if (id < 0 || id >= static_cast<int>(h.fam->ncodes))
    throw std::invalid_argument("marker id " + std::to_string(id) + " is not in " + family + " (ids 0.." +
                                std::to_string(h.fam->ncodes - 1) + ")");
  image_u8_t* im = apriltag_to_image(h.fam, id);
  TagPattern p;
  p.family = family;
  p.id = id;
  p.total_width = h.fam->total_width;
  p.width_at_border = h.fam->width_at_border;
  p.reversed_border = h.fam->reversed_border;
  p.cells.resize(static_cast<std::size_t>(im->width) * im->height);
  for (int r = 0; r < im->height; ++r)
    for (int c = 0; c < im->width; ++c) p.cells[r * im->width + c] = im->buf[r * im->stride + c] ? 255 : 0;
  image_u8_destroy(im);
  return p;
}

}  // namespace yolotag::sim
