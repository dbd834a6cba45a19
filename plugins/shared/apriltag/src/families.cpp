#include "yolotag/apriltag/families.hpp"

#include <algorithm>
#include <stdexcept>

extern "C" {
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h10.h>
#include <apriltag/tag36h11.h>
#include <apriltag/tagCircle21h7.h>
#include <apriltag/tagCircle49h12.h>
#include <apriltag/tagCustom48h12.h>
#include <apriltag/tagStandard41h12.h>
#include <apriltag/tagStandard52h13.h>
}

namespace yolotag::apriltag {
namespace {

struct Entry {
  const char* name;
  apriltag_family_t* (*create)();
  void (*destroy)(apriltag_family_t*);
  bool square_border;
};

const Entry kFamilies[] = {
    {"tag36h11", tag36h11_create, tag36h11_destroy, true},
    {"tag36h10", tag36h10_create, tag36h10_destroy, true},
    {"tag25h9", tag25h9_create, tag25h9_destroy, true},
    {"tag16h5", tag16h5_create, tag16h5_destroy, true},
    {"tagCircle21h7", tagCircle21h7_create, tagCircle21h7_destroy, false},
    {"tagCircle49h12", tagCircle49h12_create, tagCircle49h12_destroy, false},
    {"tagCustom48h12", tagCustom48h12_create, tagCustom48h12_destroy, false},
    {"tagStandard41h12", tagStandard41h12_create, tagStandard41h12_destroy, true},
    {"tagStandard52h13", tagStandard52h13_create, tagStandard52h13_destroy, true},
};

std::vector<std::string> names_where(bool only_square) {
  std::vector<std::string> v;
  for (const Entry& e : kFamilies)
    if (!only_square || e.square_border) v.emplace_back(e.name);
  return v;
}

}  // namespace

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names = names_where(false);
  return names;
}

const std::vector<std::string>& square_border_family_names() {
  static const std::vector<std::string> names = names_where(true);
  return names;
}

bool has_square_border(const std::string& family) {
  for (const Entry& e : kFamilies)
    if (family == e.name) return e.square_border;
  return false;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

FamilyPtr create_family(const std::string& name) {
  for (const Entry& e : kFamilies) {
    if (name == e.name) return FamilyPtr(e.create(), FamilyDeleter{e.destroy});
  }
  throw std::invalid_argument("unknown tag family '" + name + "' (libapriltag 3.3 has " +
                              join_names(family_names()) + ")");
}

double code_reach_beyond_corners(const std::string& family) {
  const FamilyPtr f = create_family(family);
  return static_cast<double>(f->total_width - f->width_at_border) / 2.0 / f->width_at_border;
}

double code_reach_beyond_tag36h11(const std::string& family) {
  return std::max(0.0, code_reach_beyond_corners(family) - code_reach_beyond_corners("tag36h11"));
}

}  // namespace yolotag::apriltag
