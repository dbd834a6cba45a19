#pragma once
// Finds plugin libraries on the search path and indexes them by name.
//
// Search path, highest priority first: --plugin-path dirs, $YOLOTAG_PLUGIN_PATH (':'-separated),
// the plugin folder beside the runtime library (build tree: build/lib/yolotag/plugins; install:
// <prefix>/lib/yolotag/plugins), the configured install prefix. A plugin in an earlier
// directory shadows one of the same name in a later directory; two of the same name in one
// directory are a DuplicatePluginError.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "yolotag/plugin_library.hpp"

namespace yolotag {

struct PluginLoadFailure {
  std::filesystem::path file;
  std::string error;  // the typed error's message
  std::string type;   // "MissingEntryPointError", ...
};

class PluginRegistry {
 public:
  static std::vector<std::filesystem::path> search_path(
      const std::vector<std::filesystem::path>& extra_dirs);

  // Loads every *.so in each directory. Failures are recorded, not thrown: a broken library
  // that nobody asks for must not stop a run (it is named when a lookup fails).
  void scan(const std::vector<std::filesystem::path>& dirs);
  // Adds one library at a priority (lower = earlier in the search path). Throws
  // DuplicatePluginError for a name already present at the same priority.
  void add(std::shared_ptr<const PluginLibrary> library, int priority);

  // nullptr when no plugin has that name.
  std::shared_ptr<const PluginLibrary> find(const std::string& name) const;
  // Throws UnknownPluginError listing the plugins of that kind (and load failures), or naming
  // the real kind of a plugin asked for in the wrong place.
  std::shared_ptr<const PluginLibrary> get(PluginKind kind, const std::string& name) const;

  std::vector<std::shared_ptr<const PluginLibrary>> plugins() const;  // sorted by kind, name
  std::vector<std::shared_ptr<const PluginLibrary>> shadowed() const;
  std::vector<std::string> names(PluginKind kind) const;
  const std::vector<PluginLoadFailure>& failures() const { return failures_; }
  const std::vector<std::pair<std::string, std::string>>& skipped() const { return skipped_; }
  const std::vector<std::filesystem::path>& scanned_dirs() const { return dirs_; }

 private:
  void read_skip_note(const std::filesystem::path& file);
  struct Entry {
    std::shared_ptr<const PluginLibrary> library;
    int priority;
  };
  std::vector<Entry> entries_;   // winners, one per name
  std::vector<Entry> shadowed_;  // same name, later directory
  std::vector<PluginLoadFailure> failures_;
  std::vector<std::pair<std::string, std::string>> ambiguous_;  // name, error message
  // Plugins the build skipped (a `yolotag_<kind>_<name>.skipped` note beside the libraries,
  // e.g. ROS plugins on a machine without ROS): name, the note's text.
  std::vector<std::pair<std::string, std::string>> skipped_;
  std::vector<std::filesystem::path> dirs_;
};

}  // namespace yolotag
