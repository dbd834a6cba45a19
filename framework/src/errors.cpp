#include "yolotag/errors.hpp"
#include "yolotag/library_crash_error.hpp"

#include <sstream>

namespace yolotag {

Error::~Error() = default;
ConfigError::~ConfigError() = default;
PluginLoadError::~PluginLoadError() = default;
LibraryOpenError::~LibraryOpenError() = default;
LibraryCrashError::~LibraryCrashError() = default;
MissingEntryPointError::~MissingEntryPointError() = default;
AbiMismatchError::~AbiMismatchError() = default;
UnknownKindError::~UnknownKindError() = default;
InvalidDescriptorError::~InvalidDescriptorError() = default;
DuplicatePluginError::~DuplicatePluginError() = default;
UnknownPluginError::~UnknownPluginError() = default;
StageError::~StageError() = default;

std::string ConfigIssue::to_string() const {
  std::string out = location.empty() ? std::string() : location + ": ";
  if (!key_path.empty()) out += key_path + ": ";
  return out + message;
}

namespace {
std::string join_issues(const std::vector<ConfigIssue>& issues) {
  std::ostringstream out;
  for (std::size_t i = 0; i < issues.size(); ++i) {
    if (i) out << '\n';
    out << issues[i].to_string();
  }
  return out.str();
}
}  // namespace

ConfigError::ConfigError(std::vector<ConfigIssue> issues)
    : Error(join_issues(issues)), issues_(std::move(issues)) {}

ConfigError::ConfigError(std::string key_path, std::string message)
    : ConfigError(std::vector<ConfigIssue>{ConfigIssue{"", std::move(key_path), std::move(message)}}) {}

PluginLoadError::PluginLoadError(std::string path, std::string reason)
    : Error(path + ": " + reason), path_(std::move(path)), reason_(std::move(reason)) {}

AbiMismatchError::AbiMismatchError(std::string path, unsigned found, unsigned expected)
    : PluginLoadError(std::move(path), "plugin ABI version " + std::to_string(found) +
                                           ", but this runtime has ABI version " +
                                           std::to_string(expected) + "; rebuild the plugin"),
      found_(found), expected_(expected) {}

DuplicatePluginError::DuplicatePluginError(std::string path, std::string other_path, std::string name)
    : PluginLoadError(path, "plugin name '" + name + "' is already declared by " + other_path +
                                " in the same directory"),
      other_path_(std::move(other_path)), name_(std::move(name)) {}

StageError::StageError(std::string stage, std::string message)
    : Error(stage.empty() ? message : stage + ": " + message), stage_(std::move(stage)), message_(std::move(message)) {}

}  // namespace yolotag
