#pragma once
// The one table of AprilTag families YoloTag supports: every family libapriltag 3.3 ships, by
// its own name, with owned handles. The apriltag detector, the yolov8 region decoder and the
// sim all take their family from here, so a family name means the same everywhere.

#include <memory>
#include <string>
#include <vector>

extern "C" {
#include <apriltag/apriltag.h>
}

namespace yolotag::apriltag {

// Names exactly as libapriltag spells them ("tag36h11", "tagStandard41h12", ...).
const std::vector<std::string>& family_names();

// The families whose printed marker is a square black border around the data bits, with the
// map's `size` the edge of that border: the sim renders only these. tagCircle21h7,
// tagCircle49h12 and tagCustom48h12 put data bits outside the border square.
const std::vector<std::string>& square_border_family_names();
bool has_square_border(const std::string& family);

struct FamilyDeleter {
  void (*destroy)(apriltag_family_t*) = nullptr;
  void operator()(apriltag_family_t* f) const {
    if (f && destroy) destroy(f);
  }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

// Throws std::invalid_argument listing the known names for an unknown one.
FamilyPtr create_family(const std::string& name);

// How far the family's printed code reaches past the square whose corners a detection gives, on
// each side, as a fraction of that square's side: (total_width - width_at_border) / 2 cells of
// width_at_border. tag36h11 0.125 (its white ring), tagStandard41h12 0.4 (a black ring and the
// outer data ring lie outside its square). A crop around a detected square must reach past this
// for libapriltag to read the code. Throws like create_family.
double code_reach_beyond_corners(const std::string& family);

// How much further than tag36h11's the family's code reaches past its corners (0 where it reaches
// no further; tagStandard41h12 0.275): the crops and regions sized for tag36h11 grow by this.
double code_reach_beyond_tag36h11(const std::string& family);

// "a, b, c": for error messages that list what is supported.
std::string join_names(const std::vector<std::string>& names);

}  // namespace yolotag::apriltag
