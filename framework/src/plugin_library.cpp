#include "yolotag/plugin_library.hpp"

#include <dlfcn.h>

#include <regex>

namespace yolotag {

namespace {
bool valid_name(const char* name) {
  static const std::regex pattern("[a-z][a-z0-9_]*");
  return name != nullptr && std::regex_match(name, pattern);
}
}  // namespace

std::shared_ptr<PluginLibrary> PluginLibrary::open(const std::filesystem::path& file) {
  const std::string path = file.string();
  // RTLD_LOCAL: two plugins may use different versions of the same helper symbols.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw LibraryOpenError(path, std::string("dlopen failed: ") + (why ? why : "unknown error"));
  }
  // From here on the handle is owned by the object, so every throw below closes it.
  std::shared_ptr<PluginLibrary> lib(new PluginLibrary());
  lib->handle_ = handle;
  lib->path_ = file;

  dlerror();
  void* symbol = dlsym(handle, YOLOTAG_PLUGIN_ENTRY_SYMBOL);
  if (symbol == nullptr)
    throw MissingEntryPointError(path, "no entry point '" YOLOTAG_PLUGIN_ENTRY_SYMBOL
                                       "' (is it a yolotag plugin built with YOLOTAG_PLUGIN?)");
  auto entry = reinterpret_cast<yolotag_plugin_descriptor_fn>(symbol);
  const PluginDescriptor* d = entry();
  if (d == nullptr) throw InvalidDescriptorError(path, "entry point returned a null descriptor");
  // The ABI version is the first field at every ABI version: read it before anything else.
  const std::uint32_t abi = *reinterpret_cast<const std::uint32_t*>(d);
  if (abi != kAbiVersion) throw AbiMismatchError(path, abi, kAbiVersion);

  if (d->kind > static_cast<std::uint32_t>(PluginKind::kSink))
    throw UnknownKindError(path, "descriptor declares kind " + std::to_string(d->kind) +
                                     ", not one of source(0), detector(1), solver(2), filter(3), sink(4)");
  if (!valid_name(d->name))
    throw InvalidDescriptorError(path, std::string("plugin name '") + (d->name ? d->name : "<null>") +
                                           "' must match [a-z][a-z0-9_]*");
  if (d->create == nullptr || d->schema == nullptr)
    throw InvalidDescriptorError(path, "descriptor has no factory or no schema function");
  lib->descriptor_ = d;
  lib->name_ = d->name;
  lib->kind_ = static_cast<PluginKind>(d->kind);
  lib->version_ = d->version ? d->version : "";
  lib->description_ = d->description ? d->description : "";
  lib->needs_ = d->needs;
  try {
    lib->schema_ = d->schema();
  } catch (const std::exception& e) {
    throw InvalidDescriptorError(path, std::string("schema() threw: ") + e.what());
  }
  for (const auto& spec : lib->schema_.specs())
    if (spec.name == "plugin")
      throw InvalidDescriptorError(path, "parameter name 'plugin' is reserved");
  return lib;
}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

StagePtr<Stage> PluginLibrary::create() const {
  Stage* stage = descriptor_->create();
  if (stage == nullptr) throw InvalidDescriptorError(path_.string(), "create() returned null");
  return StagePtr<Stage>(stage, StageDeleter{shared_from_this()});
}

}  // namespace yolotag
