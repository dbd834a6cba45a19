#pragma once
// Helpers shared by the framework tests.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "yolotag/plugin_registry.hpp"

namespace yolotag::test {

namespace fs = std::filesystem;

// The build's plugins plus the test-only plugins.
inline PluginRegistry registry_with_test_plugins() {
  PluginRegistry r;
  r.scan(PluginRegistry::search_path({TEST_PLUGIN_DIR}));
  return r;
}

// One registry per test process (scanning loads every library once).
inline const PluginRegistry& shared_registry() {
  static const PluginRegistry r = registry_with_test_plugins();
  return r;
}

// A fresh folder under the test's working directory.
inline fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::current_path() / "tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

inline std::size_t field_count(const std::string& line) {
  return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command, capturing its output.
inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string yolotag_run() { return std::string(YOLOTAG_BIN_DIR) + "/yolotag-run"; }

// Seconds yolotag-run takes to start and stop doing nothing (loading and probing every plugin,
// --list-plugins), measured now: time bounds on whole runs are set above it, since a loaded
// machine stretches it several-fold.
inline double runner_startup_s() {
  const auto t0 = std::chrono::steady_clock::now();
  run_command(yolotag_run() + " --plugin-path " + TEST_PLUGIN_DIR + " --list-plugins > /dev/null");
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
inline std::string config_dir() { return std::string(YOLOTAG_SOURCE_DIR) + "/pipelines/config"; }

}  // namespace yolotag::test
