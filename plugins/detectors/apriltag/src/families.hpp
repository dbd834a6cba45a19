#pragma once
// The tag families libapriltag 3.3 ships, by name, with owned handles.

#include <memory>
#include <string>
#include <vector>

extern "C" {
#include <apriltag/apriltag.h>
}

namespace yolotag::apriltag {

// Names exactly as libapriltag spells them ("tag36h11", "tagStandard41h12", ...).
const std::vector<std::string>& family_names();

struct FamilyDeleter {
  void (*destroy)(apriltag_family_t*) = nullptr;
  void operator()(apriltag_family_t* f) const {
    if (f && destroy) destroy(f);
  }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

// Throws std::invalid_argument listing the known names for an unknown one.
FamilyPtr create_family(const std::string& name);

}  // namespace yolotag::apriltag
