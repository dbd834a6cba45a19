#pragma once
// Test kit for plugin authors (MediaPipe's CalculatorRunner habit): run one plugin from a YAML
// snippet inside a test, push inputs, collect outputs. The snippet is validated with the
// plugin's schema exactly as a pipeline stage would be.
//
//   yolotag::testkit::PluginHarness h("plugin: csv\npath: out.csv", yolotag::PluginKind::kSink);
//   h.write(result);
//   h.close();

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "yolotag/detector.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/make_stage.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/solver.hpp"
#include "yolotag/source.hpp"

namespace yolotag::testkit {

struct HarnessOptions {
  std::vector<std::filesystem::path> plugin_path;  // searched before the default path
  std::shared_ptr<const CameraModel> camera;
  std::shared_ptr<const LandmarkMap> map;
  Eigen::Isometry3d body_from_camera = Eigen::Isometry3d::Identity();
  std::filesystem::path base_dir = std::filesystem::current_path();  // for relative paths
  // Shared objects (see shared_objects.hpp): give two harnesses the same store to test stages
  // that share an object; null: a store of the harness's own.
  std::shared_ptr<SharedObjectStore> shared;
};

class PluginHarness {
 public:
  // Throws ConfigError (bad snippet, unmet needs), UnknownPluginError or StageError (the
  // plugin failed to configure); made by make_stage(), exactly as in a pipeline.
  PluginHarness(const std::string& stage_yaml, PluginKind kind, HarnessOptions options = {});
  ~PluginHarness();  // closes the stage if close() was not called

  const StageConfig& config() const { return config_; }
  SharedObjectStore& shared() { return *shared_; }
  Stage& stage() { return *stage_; }

  // Source: frames until the end of input or `max_frames`.
  std::vector<Frame> pull(std::size_t max_frames = static_cast<std::size_t>(-1));
  std::vector<Detection> detect(const Frame& frame);
  PoseEstimate solve(const Frame& frame, const std::vector<Detection>& detections);
  // Filter: pushes every estimate, then flushes; returns all outputs in order.
  std::vector<PoseEstimate> filter_all(const std::vector<PoseEstimate>& raw);
  // Filter, checking the causal contract on the way: every push returns exactly one estimate
  // with the input's timestamp, and flush() returns nothing. Throws Error naming the push that
  // broke it.
  std::vector<PoseEstimate> filter_causal(const std::vector<PoseEstimate>& raw);
  void write(const FrameResult& result);
  void close();

  static PluginRegistry make_registry(const std::vector<std::filesystem::path>& plugin_path);

 private:
  template <class T>
  T& as();
  PluginRegistry registry_;
  StageConfig config_;
  std::shared_ptr<SharedObjectStore> shared_;  // before stage_: outlives it
  StagePtr<Stage> stage_;
  bool closed_ = false;
};

}  // namespace yolotag::testkit
