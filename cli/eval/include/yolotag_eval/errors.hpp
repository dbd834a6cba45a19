#pragma once
// Errors of the evaluation library. Every message names the file and line (where there is
// one) and the broken rule, so a user can fix the input without reading our code.

#include <cstddef>
#include <stdexcept>
#include <string>

#include "yolotag/common/input_error.hpp"

namespace yolotag::eval {

// A trajectory, detection or statistics file that cannot be used as it is (the common io
// library's error, so the CSV reader and the metrics report alike).
using InputError = common::InputError;

// Arguments that make no sense together (mismatched lengths, too few samples to align).
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace yolotag::eval
