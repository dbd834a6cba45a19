#pragma once
// Typed errors of the framework. Every error says what went wrong and where, so that a user can
// fix the input without reading our code (file:line:column, key path, value, rule).

#include <stdexcept>
#include <string>
#include <vector>

namespace yolotag {

// Base of every error the framework throws on purpose. Every error class has an out-of-line
// destructor, so its vtable lives in libyolotag and not in the plugin that throws it: an error
// thrown by a plugin must survive that plugin's library being unloaded during unwinding.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~Error() override;
};

// ---- configuration (exit code 2) ---------------------------------------------------------

// One problem found in a pipeline file or a --set override.
struct ConfigIssue {
  std::string location;  // "pipe.yaml:12:5" or "--set sinks.0.path=..." or a file name
  std::string key_path;  // "sinks.0.path"; empty for problems of the whole file
  std::string message;   // the broken rule, with the bad value
  std::string to_string() const;
};

// A configuration error carries every issue found, not only the first.
class ConfigError : public Error {
 public:
  ~ConfigError() override;
  explicit ConfigError(std::vector<ConfigIssue> issues);
  // Convenience for one issue raised by a plugin's configure() (location filled by the runtime
  // with the stage name).
  ConfigError(std::string key_path, std::string message);
  const std::vector<ConfigIssue>& issues() const { return issues_; }

 private:
  std::vector<ConfigIssue> issues_;
};

// ---- plugin loading ----------------------------------------------------------------------

// A plugin library could not be used. `path` names the file, `reason` says why.
class PluginLoadError : public Error {
 public:
  ~PluginLoadError() override;
  PluginLoadError(std::string path, std::string reason);
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

// dlopen() itself failed (missing dependency, not a shared object, ...).
class LibraryOpenError : public PluginLoadError {
 public:
  ~LibraryOpenError() override;
  using PluginLoadError::PluginLoadError;
};
// The library does not export `yolotag_plugin_descriptor`.
class MissingEntryPointError : public PluginLoadError {
 public:
  ~MissingEntryPointError() override;
  using PluginLoadError::PluginLoadError;
};
// The library was built against another plugin ABI.
class AbiMismatchError : public PluginLoadError {
 public:
  ~AbiMismatchError() override;
  AbiMismatchError(std::string path, unsigned found, unsigned expected);
  unsigned found() const { return found_; }
  unsigned expected() const { return expected_; }

 private:
  unsigned found_;
  unsigned expected_;
};
// The descriptor names a kind the runtime does not know.
class UnknownKindError : public PluginLoadError {
 public:
  ~UnknownKindError() override;
  using PluginLoadError::PluginLoadError;
};
// The descriptor is malformed (null fields, bad name, schema that throws).
class InvalidDescriptorError : public PluginLoadError {
 public:
  ~InvalidDescriptorError() override;
  using PluginLoadError::PluginLoadError;
};
// Two libraries in the same search directory declare the same plugin name.
class DuplicatePluginError : public PluginLoadError {
 public:
  ~DuplicatePluginError() override;
  DuplicatePluginError(std::string path, std::string other_path, std::string name);
  const std::string& other_path() const { return other_path_; }
  const std::string& name() const { return name_; }

 private:
  std::string other_path_;
  std::string name_;
};

// A pipeline asks for a plugin nobody provides; the message lists what is available.
class UnknownPluginError : public Error {
 public:
  ~UnknownPluginError() override;
  using Error::Error;
};

// ---- running (exit code 1) ----------------------------------------------------------------

// A stage failed while the pipeline ran (corrupt input, device gone, ...).
class StageError : public Error {
 public:
  ~StageError() override;
  StageError(std::string stage, std::string message);
  const std::string& stage() const { return stage_; }
  const std::string& message() const { return message_; }  // without the stage prefix

 private:
  std::string stage_;
  std::string message_;
};

}  // namespace yolotag
