// yolov8-dataset: writes a YOLO pose-format data set (images/<split>/*.jpg,
// labels/<split>/*.txt, data.yaml) from any pipeline's source. Labels come either from the
// frames' ground truth (the sim source) or from the pipeline's detector (auto-labelling of
// real footage: camera -> apriltag -> labels, the paper's way).
//
//   yolov8-dataset PIPELINE.yaml --out DIR [--split train] [--prefix NAME] [--every N]
//                  [--max N] [--labels gt|detector] [--min-visible F] [--min-side PX]
//                  [--ids 1,2,...] [--jpeg-quality Q] [--set key.path=value ...]
//
// Label line: `class cx cy w h x1 y1 v1 ... x4 y4 v4`, normalised by the image size; corners
// TL, TR, BR, BL; v = 2 inside the image, 0 outside. Class k is the k-th id of --ids (default:
// the map's ids in ascending order, else 0..N-1 by id).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "yolotag/make_stage.hpp"
#include "yolotag/detector.hpp"
#include "tool_main.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/source.hpp"

namespace fs = std::filesystem;
using namespace yolotag;

namespace {

struct Options {
  fs::path pipeline, out;
  std::string split = "train", prefix = "f", labels = "gt";
  std::size_t every = 1, max = 0;
  double min_visible = 0.5, min_side = 4.0;
  int jpeg_quality = 95;
  std::vector<int> ids;
  std::vector<Override> overrides;
};

[[noreturn]] void usage(const std::string& why) {
  tools::usage_exit("yolov8-dataset", why,
                    "usage: yolov8-dataset PIPELINE.yaml --out DIR [--split train] [--prefix NAME] [--every N] [--max N]\n"
                    "       [--labels gt|detector] [--min-visible F] [--min-side PX] [--ids 1,2,..] [--jpeg-quality Q]\n"
                    "       [--set key.path=value ...]\n");
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&] { return tools::option_value(argc, argv, &i, usage); };
    try {
      if (a == "--out") o.out = val();
      else if (a == "--split") o.split = val();
      else if (a == "--prefix") o.prefix = val();
      else if (a == "--labels") o.labels = val();
      else if (a == "--every") o.every = std::stoul(val());
      else if (a == "--max") o.max = std::stoul(val());
      else if (a == "--min-visible") o.min_visible = std::stod(val());
      else if (a == "--min-side") o.min_side = std::stod(val());
      else if (a == "--jpeg-quality") o.jpeg_quality = std::stoi(val());
      else if (a == "--set") o.overrides.push_back(Override::parse(val()));
      else if (a == "--ids") {
        std::stringstream ss(val());
        std::string t;
        while (std::getline(ss, t, ',')) o.ids.push_back(std::stoi(t));
      } else if (!a.empty() && a[0] == '-') usage("unknown option " + a);
      else if (o.pipeline.empty()) o.pipeline = a;
      else usage("more than one pipeline file: " + a);
    } catch (const std::invalid_argument&) {
      usage("bad number for " + a);
    }
  }
  if (o.pipeline.empty()) usage("no pipeline file");
  if (o.out.empty()) usage("--out DIR is required");
  if (o.labels != "gt" && o.labels != "detector") usage("--labels must be gt or detector");
  if (o.every == 0) usage("--every must be >= 1");
  return o;
}

int run(const Options& o) {
  PluginRegistry registry;
  registry.scan(PluginRegistry::search_path({}));
  PipelineConfig cfg = load_pipeline(o.pipeline, o.overrides, registry);
  if (o.labels == "detector" && !cfg.detector)
    throw ConfigError("detector", "--labels detector needs a detector in the pipeline");

  std::vector<int> ids = o.ids;
  if (ids.empty() && cfg.map)
    for (const Landmark& l : cfg.map->landmarks()) ids.push_back(l.id);
  std::sort(ids.begin(), ids.end());
  if (ids.empty()) usage("no class ids: give --ids or a map in the pipeline");

  // The source first: its own calibration, if any, is the detector's camera.
  StageEnvironment env = environment_of(cfg);
  StagePtr<Source> source = make_stage<Source>(cfg.source, env);
  if (auto camera = source->camera_model()) env.camera = std::move(camera);
  StagePtr<Detector> detector;
  if (o.labels == "detector") detector = make_stage<Detector>(*cfg.detector, env);

  // The one dataset writer of the tree is the yolo_dataset sink: this tool only feeds it frames
  // (all to one split) with the labels asked for.
  if (o.split != "train" && o.split != "val" && o.split != "test") usage("--split must be train, val or test");
  const auto quoted = [](const std::string& text) {
    std::string q = "\"";
    for (char c : text) q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  };
  std::string id_list;
  for (std::size_t k = 0; k < ids.size(); ++k) id_list += (k ? ", " : "") + std::to_string(ids[k]);
  const std::string split = o.split == "train" ? "[1, 0, 0]" : o.split == "val" ? "[0, 1, 0]" : "[0, 0, 1]";
  const std::string sink_yaml =
      "plugin: yolo_dataset\npath: " + quoted(fs::absolute(o.out).string()) + "\nclass_ids: [" + id_list +
      "]\nlabels: " + std::string(detector ? "detections" : "ground_truth") +
      "\nmin_confidence: " + std::to_string(detector ? 0.0 : o.min_visible) + "\nmin_side: " + std::to_string(o.min_side) +
      "\nsplit: " + split + "\nprefix: " + quoted(o.prefix + "_") + "\njpeg_quality: " + std::to_string(o.jpeg_quality) + "\n";
  StageConfig sink_config = load_stage_text(sink_yaml, PluginKind::kSink, fs::current_path(), registry);
  sink_config.key_path = "yolo_dataset";
  StagePtr<Sink> sink = make_stage<Sink>(sink_config, env);

  std::size_t seen = 0, written = 0, objects = 0;
  while (auto frame = source->next()) {
    if (seen++ % o.every != 0) continue;
    if (frame->image.empty()) continue;
    FrameResult r;
    r.index = written;
    r.frame = std::move(*frame);
    if (detector) r.detections = detector->detect(r.frame);
    objects += detector ? r.detections.size() : r.frame.gt_markers.size();
    sink->write(r);
    ++written;
    if (o.max && written >= o.max) break;
  }
  source->close();
  if (detector) detector->close();
  sink->close();  // writes data.yaml
  std::cout << o.split << "/" << o.prefix << ": " << written << " images, " << objects << " markers seen (" << seen
            << " frames seen)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  return yolotag::tools::run_reporting_errors("yolov8-dataset", [&] { return run(o); });
}
