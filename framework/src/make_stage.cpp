#include "yolotag/make_stage.hpp"

namespace yolotag {

SharedObject::~SharedObject() = default;
SharedObjects::~SharedObjects() = default;

// An object and the library whose code made it: the object goes first, then the library may
// unload (members are destroyed in reverse order).
struct SharedObjectStore::Entry {
  std::shared_ptr<const PluginLibrary> library;
  std::unique_ptr<SharedObject> object;
};

class SharedObjectStore::View final : public SharedObjects {
 public:
  View(SharedObjectStore* store, std::string stage, std::shared_ptr<const PluginLibrary> library)
      : store_(store), stage_(std::move(stage)), library_(std::move(library)) {}

 protected:
  std::shared_ptr<SharedObject> find_or_make(const std::string& name,
                                             const std::function<std::unique_ptr<SharedObject>()>* make) override {
    return store_->find_or_make(name, library_, make);
  }
  std::string stage_name() const override { return stage_; }

 private:
  SharedObjectStore* store_;
  std::string stage_;
  std::shared_ptr<const PluginLibrary> library_;
};

SharedObjectStore::SharedObjectStore() = default;
SharedObjectStore::~SharedObjectStore() = default;

SharedObjects* SharedObjectStore::view_for(const std::string& stage, std::shared_ptr<const PluginLibrary> library) {
  std::lock_guard<std::mutex> lock(mutex_);
  views_.push_back(std::make_unique<View>(this, stage, std::move(library)));
  return views_.back().get();
}

std::shared_ptr<SharedObject> SharedObjectStore::find_or_make(
    const std::string& name, std::shared_ptr<const PluginLibrary> library,
    const std::function<std::unique_ptr<SharedObject>()>* make) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    if (make == nullptr) return nullptr;
    auto entry = std::make_shared<Entry>();
    entry->library = std::move(library);
    entry->object = (*make)();
    if (!entry->object) throw Error("shared object '" + name + "': its factory returned nothing");
    if (ended_) entry->object->on_run_ending();
    it = entries_.emplace(name, std::move(entry)).first;
  }
  // Aliasing pointer: the entry (made here, in libyolotag) owns object and library together.
  return std::shared_ptr<SharedObject>(it->second, it->second->object.get());
}

void SharedObjectStore::end_run() {
  std::vector<std::shared_ptr<Entry>> entries;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (ended_) return;
    ended_ = true;
    for (auto& [name, entry] : entries_) entries.push_back(entry);
  }
  for (auto& e : entries) e->object->on_run_ending();
}

std::vector<std::string> SharedObjectStore::names() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::string> out;
  for (const auto& [name, entry] : entries_) out.push_back(name);
  return out;
}

StageEnvironment environment_of(const PipelineConfig& config) {
  StageEnvironment env;
  env.camera = config.camera;
  env.map = config.map;
  env.body_from_camera = config.camera_mount.body_from_camera();
  env.pipeline_dir = config.file.empty() ? std::filesystem::current_path() : config.file.parent_path();
  env.location = config.file.empty() ? std::string() : config.file.string();
  env.shared = std::make_shared<SharedObjectStore>();
  return env;
}

std::string unmet_need(std::uint32_t needs, const std::string& plugin, bool has_camera, bool has_map) {
  if ((needs & kNeedsCamera) && !has_camera)
    return "plugin '" + plugin + "' needs the camera model: add 'camera: {calibration: FILE}' "
           "(or use a source whose input carries its calibration)";
  if ((needs & kNeedsMap) && !has_map) return "plugin '" + plugin + "' needs a landmark map: add 'map: FILE'";
  return {};
}

StagePtr<Stage> make_stage(const StageConfig& config, StageEnvironment& env) {
  const std::string location = env.location.empty() ? config.key_path : env.location;
  if (!config.library) throw ConfigError({{location, config.key_path, "no plugin library for '" + config.plugin + "'"}});
  const std::string unmet = unmet_need(config.library->needs(), config.plugin, env.camera != nullptr, env.map != nullptr);
  if (!unmet.empty()) throw ConfigError({{location, config.key_path, unmet}});
  if (!env.shared) env.shared = std::make_shared<SharedObjectStore>();

  StageContext ctx;
  ctx.stage = config.key_path;
  ctx.camera = env.camera;
  ctx.map = env.map;
  ctx.body_from_camera = env.body_from_camera;
  ctx.pipeline_dir = env.pipeline_dir;
  ctx.shared = env.shared->view_for(config.key_path, config.library);

  StagePtr<Stage> stage = config.library->create();
  try {
    stage->configure(config.params, ctx);
  } catch (const ConfigError& e) {
    // Plugins raise issues without knowing where they sit in the pipeline: say it.
    std::vector<ConfigIssue> issues = e.issues();
    for (auto& i : issues) {
      if (i.location.empty() || i.location == config.key_path) i.location = location;
      if (i.key_path.empty()) i.key_path = config.key_path;
      else if (i.key_path.rfind(config.key_path, 0) != 0) i.key_path = config.key_path + "." + i.key_path;
      i.message = "plugin '" + config.plugin + "': " + i.message;
    }
    throw ConfigError(std::move(issues));
  } catch (const StageError& e) {
    throw StageError(config.key_path, "plugin '" + config.plugin + "' failed to configure: " +
                                          (e.message().empty() ? std::string("no reason given") : e.message()));
  } catch (const std::exception& e) {
    // Re-thrown as our own type: the plugin's exception class dies with its library.
    throw StageError(config.key_path, "plugin '" + config.plugin + "' failed to configure: " + e.what());
  } catch (...) {
    throw StageError(config.key_path, "plugin '" + config.plugin + "' failed to configure: unknown exception");
  }
  return stage;
}

}  // namespace yolotag
