#pragma once
// One loaded plugin library. Objects it creates hold a reference to it (pluginlib's habit); the
// library is opened RTLD_NODELETE, so it stays loaded for the life of the process even after
// the last reference (plugin_library.cpp says why).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"

namespace yolotag {

class PluginLibrary;

// Deletes a stage, then releases its reference to its library.
struct StageDeleter {
  std::shared_ptr<const PluginLibrary> library;
  void operator()(Stage* stage) {
    delete stage;
    library.reset();
  }
};
template <class T>
using StagePtr = std::unique_ptr<T, StageDeleter>;

class PluginLibrary : public std::enable_shared_from_this<PluginLibrary> {
 public:
  // dlopen()s the file and checks its descriptor. Throws LibraryOpenError,
  // MissingEntryPointError, AbiMismatchError, UnknownKindError or InvalidDescriptorError,
  // each naming the file.
  // A library that declares several plugins (YOLOTAG_PLUGINS) is refused here: use open_all.
  static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& file);
  // Every plugin the library declares, one object each (each holds the library open), in
  // declaration order. The same errors as open(), for any one descriptor.
  static std::vector<std::shared_ptr<PluginLibrary>> open_all(const std::filesystem::path& file);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const std::string& name() const { return name_; }
  PluginKind kind() const { return kind_; }
  const std::string& version() const { return version_; }
  const std::string& description() const { return description_; }
  std::uint32_t needs() const { return needs_; }
  const ParamSchema& schema() const { return schema_; }

  // A new, unconfigured stage of this plugin's kind.
  StagePtr<Stage> create() const;
  template <class T>
  StagePtr<T> create_as() const {
    StagePtr<Stage> stage = create();
    T* typed = dynamic_cast<T*>(stage.get());
    if (typed == nullptr) throw InvalidDescriptorError(path_.string(), "create() returned an object that is not a " + std::string(to_string(kind_)));
    StageDeleter deleter = stage.get_deleter();
    stage.release();
    return StagePtr<T>(typed, std::move(deleter));
  }

 private:
  PluginLibrary() = default;
  // Fills name, kind, ... from `d` after checking it; throws as open() documents.
  void adopt(const PluginDescriptor* d);
  void* handle_ = nullptr;
  const PluginDescriptor* descriptor_ = nullptr;
  std::filesystem::path path_;
  std::string name_, version_, description_;
  PluginKind kind_ = PluginKind::kSource;
  std::uint32_t needs_ = 0;
  ParamSchema schema_;
};

}  // namespace yolotag
