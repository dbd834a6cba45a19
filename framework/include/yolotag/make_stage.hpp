#pragma once
// Making one configured stage: the one way the runner, the test kit and the tools turn a
// validated StageConfig into a running plugin object.
//
//   StageEnvironment env;                    // camera, map, mounting, shared objects
//   env.camera = config.camera; env.map = config.map; ...
//   StagePtr<Detector> d = make_stage<Detector>(*config.detector, env);
//
// make_stage checks what the plugin needs (unmet_need), builds its StageContext, creates and
// configures it, and wraps every failure with the stage's key path and plugin name: a
// ConfigError keeps its issues (located), anything else becomes a StageError.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "yolotag/camera_model.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_library.hpp"
#include "yolotag/shared_objects.hpp"

namespace yolotag {

// The named shared objects of one run (see shared_objects.hpp). Owned by whoever runs the
// stages; must outlive them. Thread-safe.
class SharedObjectStore {
 public:
  SharedObjectStore();
  ~SharedObjectStore();
  SharedObjectStore(const SharedObjectStore&) = delete;
  SharedObjectStore& operator=(const SharedObjectStore&) = delete;

  // The view a stage gets in its StageContext; objects it creates keep `library` loaded.
  SharedObjects* view_for(const std::string& stage, std::shared_ptr<const PluginLibrary> library);
  // Calls on_run_ending() of every object, once.
  void end_run();
  std::vector<std::string> names() const;

 private:
  class View;
  struct Entry;
  std::shared_ptr<SharedObject> find_or_make(const std::string& name, std::shared_ptr<const PluginLibrary> library,
                                             const std::function<std::unique_ptr<SharedObject>()>* make);
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<Entry>> entries_;
  std::vector<std::unique_ptr<View>> views_;
  bool ended_ = false;
};

// Everything a stage is made from besides its own parameters.
struct StageEnvironment {
  std::shared_ptr<const CameraModel> camera;  // the pipeline's, or the source's own
  std::shared_ptr<const LandmarkMap> map;
  Eigen::Isometry3d body_from_camera = Eigen::Isometry3d::Identity();
  std::filesystem::path pipeline_dir = std::filesystem::current_path();
  std::string location;                        // pipeline file for messages ("" : the stage key)
  std::shared_ptr<SharedObjectStore> shared;   // created on first use when null
};

// The environment of the stages of `config` (camera, map, mounting, folder, a new store).
StageEnvironment environment_of(const PipelineConfig& config);

// The first thing `needs` asks for that is missing, as a message for the user ("" when all
// is there). The one rule behind validation and make_stage.
std::string unmet_need(std::uint32_t needs, const std::string& plugin, bool has_camera, bool has_map);

// Creates and configures the stage. Throws ConfigError (its issues located at the stage) or
// StageError (the plugin failed otherwise); the stage is not returned half-configured.
StagePtr<Stage> make_stage(const StageConfig& config, StageEnvironment& env);

template <class T>
StagePtr<T> make_stage(const StageConfig& config, StageEnvironment& env) {
  StagePtr<Stage> stage = make_stage(config, env);
  T* typed = dynamic_cast<T*>(stage.get());
  if (typed == nullptr)
    throw StageError(config.key_path, "plugin '" + config.plugin + "' is a " + to_string(config.library->kind()) +
                                          ", not the kind this stage needs");
  StageDeleter deleter = stage.get_deleter();
  stage.release();
  return StagePtr<T>(typed, std::move(deleter));
}

}  // namespace yolotag
