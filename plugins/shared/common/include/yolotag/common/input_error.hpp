#pragma once
// An input file (CSV, JSON, trajectory) that cannot be used as it is. The message names the
// file and line (where there is one) and the broken rule, so a user can fix the input without
// reading our code.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace yolotag::common {

class InputError : public std::runtime_error {
 public:
  // "est.csv:17: column 'x' is not a number: 'abc'"; line 0 leaves the line out.
  InputError(const std::string& file, std::size_t line, const std::string& message);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

}  // namespace yolotag::common
