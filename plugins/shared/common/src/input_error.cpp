#include "yolotag/common/input_error.hpp"

namespace yolotag::common {

namespace {
std::string where(const std::string& file, std::size_t line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}
}  // namespace

InputError::InputError(const std::string& file, std::size_t line, const std::string& message)
    : std::runtime_error(where(file, line) + ": " + message), file_(file), line_(line) {}

}  // namespace yolotag::common
