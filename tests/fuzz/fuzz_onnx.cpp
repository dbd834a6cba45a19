// libFuzzer target: the yolov8 detector's model loading on a mutated ONNX file and sidecar. The
// input is split at the separator line below: before it, the ONNX bytes (MODEL.onnx); after it,
// the sidecar YAML (MODEL.yaml beside it; no separator: no sidecar, the plugin infers the
// layout and is given input_size: [64, 64]). The plugin is loaded from the build's plugin
// folder and configured as a pipeline would (sidecar, OpenCV's importer, the first inference,
// the output checks); when it configures, it detects on one frame. Every input must end in a yolotag::Error (ConfigError,
// StageError) or a configured detector: anything else (a crash, another exception, a hang, a
// memory blow-up) is a finding. Seeds: tests/fuzz/corpus/onnx (make_onnx_seeds.py).
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>

#include "yolotag/detector.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/make_stage.hpp"
#include "yolotag/pipeline_config.hpp"
#include "fuzz_support.hpp"
#include "yolotag/plugin_registry.hpp"

namespace fs = std::filesystem;

namespace {
const char kSeparator[] = "\n#--yolotag-fuzz-sidecar--\n";

const yolotag::PluginRegistry& registry() { return yolotag::fuzz::plugin_registry(); }

const fs::path& workdir() { return yolotag::fuzz::scratch_dir("onnx"); }

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
}  // namespace

// The plugins are loaded before fuzzing starts, so that libFuzzer registers their coverage
// counters with the other modules'.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)registry();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t sep = input.find(kSeparator);
  const fs::path model = workdir() / "model.onnx", sidecar = workdir() / "model.yaml";
  write(model, input.substr(0, sep));
  std::error_code ec;
  fs::remove(sidecar, ec);
  if (sep != std::string::npos) write(sidecar, input.substr(sep + sizeof kSeparator - 1));
  try {
    // Without a sidecar the plugin needs the input size (and infers the layout from the outputs).
    const std::string yaml = "plugin: yolov8\nmodel: " + model.string() + "\n" +
                             (sep == std::string::npos ? "input_size: [64, 64]\n" : "");
    const yolotag::StageConfig config =
        yolotag::load_stage_text(yaml, yolotag::PluginKind::kDetector, workdir(), registry());
    yolotag::StageEnvironment env;
    env.pipeline_dir = workdir();
    auto detector = yolotag::make_stage<yolotag::Detector>(config, env);
    yolotag::Frame frame;
    frame.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(90, 120, 150));
    (void)detector->detect(frame);
    detector->close();
  } catch (const yolotag::Error& e) {
    // YOLOTAG_FUZZ_VERBOSE=1: what each input ended in (to check that seeds get past the checks).
    if (std::getenv("YOLOTAG_FUZZ_VERBOSE")) std::fprintf(stderr, "error: %s\n", e.what());
    return 0;
  }
  if (std::getenv("YOLOTAG_FUZZ_VERBOSE")) std::fprintf(stderr, "ok\n");
  return 0;
}
