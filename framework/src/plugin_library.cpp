#include "yolotag/plugin_library.hpp"

#include <dlfcn.h>

#include <regex>

#include "plugin_probe.hpp"
#include "yolotag/library_crash_error.hpp"

namespace yolotag {

namespace {
bool valid_name(const char* name) {
  static const std::regex pattern("[a-z][a-z0-9_]*");
  return name != nullptr && std::regex_match(name, pattern);
}
}  // namespace

namespace {
void* open_handle(const std::string& path) {
  // RTLD_LOCAL: two plugins may use different versions of the same helper symbols.
  // RTLD_NODELETE: a plugin, once loaded, stays for the life of the process (GStreamer's habit).
  // What plugins pull in is not safe to unload: OpenCV's imgcodecs brings GDAL, GDCM and OpenEXR,
  // whose static caches are lost when the last plugin using them goes (LeakSanitizer reports
  // them as leaks once unmapped), and roscpp keeps threads running after its last stage.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw LibraryOpenError(path, std::string("dlopen failed: ") + (why ? why : "unknown error"));
  }
  return handle;
}
}  // namespace

namespace {
thread_local int g_skip_probe = 0;
}  // namespace

namespace detail {
SkipProbe::SkipProbe() { ++g_skip_probe; }
SkipProbe::~SkipProbe() { --g_skip_probe; }
bool SkipProbe::active() { return g_skip_probe > 0; }
}  // namespace detail

std::vector<std::shared_ptr<PluginLibrary>> PluginLibrary::open_all(const std::filesystem::path& file) {
  // A file loaded already ran its constructors here: nothing left to fear from loading it.
  if (!detail::SkipProbe::active() && !detail::already_loaded(file)) {
    const std::string failure = detail::probe_each(
        1,
        [&](std::size_t) {
          detail::SkipProbe in_the_probe;
          open_all(file);
        },
        detail::probe_timeout())[0];
    if (!failure.empty()) throw LibraryCrashError(file.string(), failure);
  }
  const std::string path = file.string();
  // Each object owns one dlopen() reference (dlopen counts them), so the library stays loaded
  // while any of its plugins' objects lives. From here on every throw closes what was opened.
  auto make = [&]() {
    std::shared_ptr<PluginLibrary> lib(new PluginLibrary());
    lib->handle_ = open_handle(path);
    lib->path_ = file;
    return lib;
  };
  std::shared_ptr<PluginLibrary> first = make();

  dlerror();
  if (void* set_symbol = dlsym(first->handle_, YOLOTAG_PLUGIN_SET_ENTRY_SYMBOL)) {
    const PluginDescriptorSet* set = reinterpret_cast<yolotag_plugin_descriptors_fn>(set_symbol)();
    if (set == nullptr) throw InvalidDescriptorError(path, "entry point returned a null descriptor set");
    // The ABI version is the first field at every ABI version: read it before anything else.
    const std::uint32_t abi = *reinterpret_cast<const std::uint32_t*>(set);
    if (abi != kAbiVersion) throw AbiMismatchError(path, abi, kAbiVersion);
    if (set->count == 0 || set->descriptors == nullptr)
      throw InvalidDescriptorError(path, "descriptor set declares no plugins");
    std::vector<std::shared_ptr<PluginLibrary>> out;
    for (std::uint32_t i = 0; i < set->count; ++i) {
      std::shared_ptr<PluginLibrary> lib = i == 0 ? first : make();
      lib->adopt(set->descriptors[i]);
      for (const auto& earlier : out)
        if (earlier->name() == lib->name())
          throw InvalidDescriptorError(path, "declares plugin '" + lib->name() + "' twice");
      out.push_back(std::move(lib));
    }
    return out;
  }

  void* symbol = dlsym(first->handle_, YOLOTAG_PLUGIN_ENTRY_SYMBOL);
  if (symbol == nullptr)
    throw MissingEntryPointError(path, "no entry point '" YOLOTAG_PLUGIN_ENTRY_SYMBOL "' or '"
                                       YOLOTAG_PLUGIN_SET_ENTRY_SYMBOL
                                       "' (is it a yolotag plugin built with YOLOTAG_PLUGIN?)");
  first->adopt(reinterpret_cast<yolotag_plugin_descriptor_fn>(symbol)());
  return {first};
}

std::shared_ptr<PluginLibrary> PluginLibrary::open(const std::filesystem::path& file) {
  auto all = open_all(file);
  if (all.size() != 1)
    throw InvalidDescriptorError(file.string(), "declares " + std::to_string(all.size()) +
                                                    " plugins; open it with PluginLibrary::open_all");
  return all.front();
}

void PluginLibrary::adopt(const PluginDescriptor* d) {
  const std::string path = path_.string();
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
  descriptor_ = d;
  name_ = d->name;
  kind_ = static_cast<PluginKind>(d->kind);
  version_ = d->version ? d->version : "";
  description_ = d->description ? d->description : "";
  needs_ = d->needs;
  try {
    schema_ = d->schema();
  } catch (const std::exception& e) {
    throw InvalidDescriptorError(path, std::string("schema() threw: ") + e.what());
  }
  for (const auto& spec : schema_.specs())
    if (spec.name == "plugin")
      throw InvalidDescriptorError(path, "parameter name 'plugin' is reserved");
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
