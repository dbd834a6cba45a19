// yolov8-bench: detectors side by side on the same frames, scored against the sim's ground
// truth: recall (right id), precision, recall with any id, corner error, milliseconds.
//
//   yolov8-bench PIPELINE.yaml [--set key.path=value ...] [--frames N] [--min-visible F]
//       [--min-side PX] [--json FILE] [--label TEXT]
//       --detector NAME='{plugin: apriltag, decimate: 1, threads: 2}' [--detector ...]
//
// The pipeline gives the camera, the map and the source (its sinks are not run). Frames are
// rendered once and kept in memory, so every detector sees identical images and the timing
// measures the detector alone (one warm-up frame first); each frame goes through every detector
// in turn, so a busy machine slows them alike.
//
// Scoring: the evaluation library's (yolotag_eval/detection_metrics.hpp, docs/evaluation.md),
// the same as yolotag-eval's and yolotag-ab's, on the boxes around the corners clipped to the
// image. A ground-truth marker counts when at least `min-visible` of its black square is in
// view (default 1: fully visible) and its clipped box is at least `min-side` px; markers seen
// less are "don't care" (a detection of one is neither right nor wrong).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "yolotag/make_stage.hpp"
#include "yolotag/detector.hpp"
#include "tool_main.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/source.hpp"
#include "yolotag/common/box.hpp"
#include "yolotag/common/json.hpp"
#include "yolotag/common/stats.hpp"
#include "yolotag_eval/detection_metrics.hpp"

namespace fs = std::filesystem;
using namespace yolotag;

namespace {

struct Options {
  fs::path pipeline, json;
  std::vector<Override> overrides;
  std::vector<tools::DetectorArg> detectors;
  std::size_t frames = 200;
  double min_visible = 1.0, min_side = 8.0;
  std::string label;
};

[[noreturn]] void usage(const std::string& why) {
  tools::usage_exit("yolov8-bench", why,
                    "usage: yolov8-bench PIPELINE.yaml [--set k=v ...] [--frames N] [--min-visible F] [--min-side PX]\n"
                    "       [--json FILE] [--label TEXT] --detector NAME='{plugin: ..., ...}' [--detector ...]\n");
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&] { return tools::option_value(argc, argv, &i, usage); };
    if (a == "--set") o.overrides.push_back(Override::parse(val()));
    else if (a == "--frames") o.frames = std::stoul(val());
    else if (a == "--min-visible") o.min_visible = std::stod(val());
    else if (a == "--min-side") o.min_side = std::stod(val());
    else if (a == "--json") o.json = val();
    else if (a == "--label") o.label = val();
    else if (a == "--detector") o.detectors.push_back(tools::detector_arg(val(), usage));
    else if (!a.empty() && a[0] == '-') usage("unknown option " + a);
    else if (o.pipeline.empty()) o.pipeline = a;
    else usage("more than one pipeline file");
  }
  if (o.pipeline.empty()) usage("no pipeline file");
  if (o.detectors.empty()) usage("no --detector");
  return o;
}

struct Score {
  std::size_t frames = 0;
  std::vector<eval::MarkerObservation> detections, ground_truth;
  std::vector<double> ms;
};

eval::MarkerObservation observation(const Detection& d, std::int64_t frame) {
  eval::MarkerObservation m;
  m.frame = frame;
  m.id = d.id;
  m.confidence = d.confidence;
  for (std::size_t k = 0; k < 4; ++k) m.corners[k] = Eigen::Vector2d(d.corners[k].x, d.corners[k].y);
  return m;
}

// Collects one frame's ground truth (with the "don't care" rule) and detections.
void add_frame(const Frame& f, std::int64_t index, const std::vector<Detection>& dets, const Options& o, Score* s) {
  const cv::Rect2d frame_box(-0.5, -0.5, f.image.cols, f.image.rows);
  for (const Detection& g : f.gt_markers) {
    const cv::Rect2d b = common::box_of(g.corners) & frame_box;
    eval::MarkerObservation m = observation(g, index);
    m.counted = g.confidence >= o.min_visible - 1e-9 && std::min(b.width, b.height) >= o.min_side;
    s->ground_truth.push_back(m);
  }
  for (const Detection& d : dets) s->detections.push_back(observation(d, index));
}

int run(const Options& o) {
  PluginRegistry registry;
  registry.scan(PluginRegistry::search_path({}));
  PipelineConfig cfg = load_pipeline(o.pipeline, o.overrides, registry);
  StageEnvironment env = environment_of(cfg);
  StagePtr<Source> source = make_stage<Source>(cfg.source, env);
  if (auto camera = source->camera_model()) env.camera = std::move(camera);
  std::vector<Frame> frames;
  while (frames.size() < o.frames) {
    auto f = source->next();
    if (!f) break;
    frames.push_back(std::move(*f));
  }
  source->close();
  if (frames.empty()) throw StageError("source", "no frames");

  std::ofstream json;
  if (!o.json.empty()) json.open(o.json, std::ios::app);
  std::printf("%-28s %6s %6s %7s %7s %8s %8s %7s %7s %7s %7s\n", "detector", "frames", "gt", "recall", "prec",
              "wrong_id", "any_id", "c_err", "c_p95", "ms_med", "ms_mean");
  // Every detector is configured first; then each frame goes through all of them in turn, so
  // that a busy machine slows them alike (timings are only comparable side by side).
  std::vector<StagePtr<Detector>> dets;
  for (const tools::DetectorArg& da : o.detectors) {
    StageConfig sc = load_stage_text(da.yaml, PluginKind::kDetector, fs::current_path(), registry);
    sc.key_path = "detector " + da.name;
    dets.push_back(make_stage<Detector>(sc, env));
    (void)dets.back()->detect(frames.front());  // warm-up
  }
  std::vector<Score> scores(dets.size());
  for (std::size_t fi = 0; fi < frames.size(); ++fi) {
    const Frame& f = frames[fi];
    for (std::size_t i = 0; i < dets.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<Detection> d = dets[i]->detect(f);
      const auto t1 = std::chrono::steady_clock::now();
      scores[i].ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      ++scores[i].frames;
      add_frame(f, static_cast<std::int64_t>(fi), d, o, &scores[i]);
    }
  }
  for (std::size_t i = 0; i < dets.size(); ++i) {
    dets[i]->close();
    const tools::DetectorArg& da = o.detectors[i];
    const Score& sc = scores[i];
    eval::DetectionScoreOptions so;
    so.image_width = frames.front().image.cols;
    so.image_height = frames.front().image.rows;
    const eval::DetectionScore s = eval::score_detections(sc.detections, sc.ground_truth, so);
    const double any = s.n_gt ? static_cast<double>(s.found_any_id) / s.n_gt : NAN;
    const std::size_t fp = s.n_detections - s.not_scored - s.matched;
    const double c_p95 = common::percentile(s.match_corner_mean_px, 0.95);
    std::printf("%-28s %6zu %6zu %7.4f %7.4f %8zu %8.4f %7.3f %7.3f %7.2f %7.2f\n", da.name.c_str(), sc.frames, s.n_gt,
                s.recall, s.precision, s.wrong_id, any, s.corner_mean_px, c_p95, common::percentile(sc.ms, 0.5),
                common::mean(sc.ms));
    std::fflush(stdout);
    if (json.is_open()) {
      common::Json row;
      row["label"] = o.label;
      row["detector"] = da.name;
      row["frames"] = sc.frames;
      row["gt"] = s.n_gt;
      row["tp"] = s.matched;
      row["fp"] = fp;
      row["fp_wrong_id"] = s.wrong_id;
      row["not_scored"] = s.not_scored;
      row["recall"] = common::number_or_null(s.recall);
      row["precision"] = common::number_or_null(s.precision);
      row["recall_any_id"] = common::number_or_null(any);
      row["corner_err_px"] = common::number_or_null(s.corner_mean_px);
      row["corner_err_p95_px"] = common::number_or_null(c_p95);
      row["ms_median"] = common::number_or_null(common::percentile(sc.ms, 0.5));
      row["ms_mean"] = common::number_or_null(common::mean(sc.ms));
      json << common::dump_json(row, 0) << "\n";  // one JSON object a line (bench_table.py reads them)
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  return yolotag::tools::run_reporting_errors("yolov8-bench", [&] { return run(o); });
}
