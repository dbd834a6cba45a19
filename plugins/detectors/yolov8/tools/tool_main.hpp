#pragma once
// What the yolov8 tools share at their edges: how a bad command line ends (exit 2 with the
// usage), how options take their value, and how a run ends (exit 2 with every configuration
// issue, file:line: key: rule; exit 1 with any other error), each line prefixed by the tool.

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "yolotag/errors.hpp"

namespace yolotag::tools {

[[noreturn]] inline void usage_exit(const char* tool, const std::string& why, const char* usage) {
  std::cerr << tool << ": " << why << "\n" << usage;
  std::exit(2);
}

// The value of option argv[*i] (advancing *i), or the usage when there is none.
inline std::string option_value(int argc, char** argv, int* i, void (*usage)(const std::string&)) {
  if (*i + 1 >= argc) usage(std::string(argv[*i]) + " needs a value");
  return argv[++*i];
}

// A detector to compare, as the benchmarks take it: --detector NAME=YAML (YAML: the detector's
// block, e.g. '{plugin: apriltag, decimate: 1}').
struct DetectorArg {
  std::string name, yaml;
};
inline DetectorArg detector_arg(const std::string& value, void (*usage)(const std::string&)) {
  const auto eq = value.find('=');
  if (eq == std::string::npos || eq == 0) usage("--detector wants NAME=YAML, not '" + value + "'");
  return {value.substr(0, eq), value.substr(eq + 1)};
}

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
