#pragma once
// Failure injection shared by the test plugins: `fail_at` (the frame index that fails, -1
// never) and `fail_with` (what is thrown), so runner tests can make any stage fail any way.
#include <stdexcept>
#include <string>

#include "yolotag/errors.hpp"
#include "yolotag/params.hpp"

namespace yolotag::test {

class InjectedFailure {
 public:
  static void declare(ParamSchema& s) {
    s.add_int("fail_at", -1).at_least(-1).describe("fail at this frame index (-1: never)");
    s.add_enum("fail_with", {"stage_error", "empty_stage_error", "std_exception", "int"}, "stage_error")
        .describe("what the failure throws");
  }
  void configure(const Params& p) {
    at_ = p.get_int("fail_at");
    with_ = p.get_string("fail_with");
  }
  void check(std::int64_t index, const char* what) const {
    if (index != at_) return;
    const std::string message = std::string(what) + ": injected failure at frame " + std::to_string(index);
    if (with_ == "stage_error") throw StageError("", message);
    if (with_ == "empty_stage_error") throw StageError("", "");
    if (with_ == "std_exception") throw std::runtime_error(message);
    throw 42;  // not a std::exception at all
  }

 private:
  std::int64_t at_ = -1;
  std::string with_;
};

}  // namespace yolotag::test
