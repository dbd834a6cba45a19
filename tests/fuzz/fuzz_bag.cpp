// libFuzzer target: the `bag` source on a mutated bag, in process: open (header, index,
// topics, ground truth, camera_info, the first image) and every frame after it. The first input
// byte picks the options (bit 0: gt_topic, bit 1: camera_info_topic, bit 2: stamp: bag, bit 3:
// compressed image topic); the rest is the .bag file. Every input must end in a yolotag::Error
// (ConfigError at configure, StageError from next()) or in frames: anything else (a crash,
// another exception, a hang, a memory blow-up) is a finding. recover_truncated is off: recovery
// runs `rosbag reindex` in a child process, outside this process and this target (the bag
// tests cover it). Seeds: fuzz_bag_seeds (bags written by rosbag's own writer).
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "yolotag/errors.hpp"
#include "yolotag/make_stage.hpp"
#include "yolotag/pipeline_config.hpp"
#include "fuzz_support.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/source.hpp"

namespace fs = std::filesystem;

namespace {
const yolotag::PluginRegistry& registry() { return yolotag::fuzz::plugin_registry(); }

const fs::path& bag_file() {
  static const fs::path p = yolotag::fuzz::scratch_dir("bag") / "input.bag";
  return p;
}
}  // namespace

// The plugins are loaded before fuzzing starts, so that libFuzzer registers their coverage
// counters with the other modules'.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)registry();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const unsigned options = data[0];
  std::ofstream(bag_file(), std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  std::string yaml = "plugin: bag\npath: " + bag_file().string() + "\nrecover_truncated: false\n";
  yaml += (options & 8) ? "image_topic: /cam/image_raw/compressed\n" : "image_topic: /cam/image_raw\n";
  if (options & 1) yaml += "gt_topic: /vicon/drone\n";
  if (options & 2) yaml += "camera_info_topic: /cam/camera_info\n";
  if (options & 4) yaml += "stamp: bag\n";
  try {
    const yolotag::StageConfig config =
        yolotag::load_stage_text(yaml, yolotag::PluginKind::kSource, bag_file().parent_path(), registry());
    yolotag::StageEnvironment env;
    auto source = yolotag::make_stage<yolotag::Source>(config, env);
    // A bag of at most -max_len bytes holds a few thousand messages at most; the cap only
    // guards the target against a source that never ends (that would be a finding too).
    std::size_t frames = 0;
    while (source->next()) {
      if (++frames > 100000) __builtin_trap();
    }
    source->close();
  } catch (const yolotag::Error& e) {
    // YOLOTAG_FUZZ_VERBOSE=1: what each input ended in (to check that seeds get past the checks).
    if (std::getenv("YOLOTAG_FUZZ_VERBOSE")) std::fprintf(stderr, "error: %s\n", e.what());
    return 0;
  }
  if (std::getenv("YOLOTAG_FUZZ_VERBOSE")) std::fprintf(stderr, "ok\n");
  return 0;
}
