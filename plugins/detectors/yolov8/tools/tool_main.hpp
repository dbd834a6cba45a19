#pragma once
// How the yolov8 tools end: exit 2 with every configuration issue (file:line: key: rule), exit
// 1 with any other error, each line prefixed by the tool's name.

#include <exception>
#include <iostream>
#include <string>

#include "yolotag/errors.hpp"

namespace yolotag::tools {

template <class Fn>
int run_reporting_errors(const char* tool, Fn&& fn) {
  try {
    return fn();
  } catch (const ConfigError& e) {
    for (const auto& issue : e.issues()) std::cerr << tool << ": " << issue.to_string() << "\n";
    if (e.issues().empty()) std::cerr << tool << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << tool << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace yolotag::tools
