#pragma once
// What the fuzz targets that load plugins share: the plugin registry of the build's plugin folder
// (scanned once, before fuzzing, from LLVMFuzzerInitialize, so that libFuzzer registers the
// plugins' coverage counters with the other modules') and a scratch folder per process.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "yolotag/plugin_registry.hpp"

namespace yolotag::fuzz {

inline const PluginRegistry& plugin_registry() {
  static const PluginRegistry r = [] {
    PluginRegistry reg;
    reg.scan({YOLOTAG_FUZZ_PLUGIN_DIR});
    return reg;
  }();
  return r;
}

// <temp>/yolotag_fuzz_<name>_<pid>/, created once.
inline const std::filesystem::path& scratch_dir(const std::string& name) {
  static const std::filesystem::path d = [&] {
    auto p = std::filesystem::temp_directory_path() / ("yolotag_fuzz_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}

}  // namespace yolotag::fuzz
