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
// Scoring: a ground-truth marker counts when at least `min-visible` of its black square is in
// view (default 1: fully visible) and its box is at least `min-side` px; markers seen less
// are "don't care" (a detection of one is neither right nor wrong). A detection is right when
// its box overlaps a counted marker's box by IoU >= 0.5 and has its id; a detection with
// another id there, a second detection of a marker, or one on no marker is a false positive.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "yolotag/detector.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/source.hpp"

namespace fs = std::filesystem;
using namespace yolotag;

namespace {

struct DetectorArg {
  std::string name, yaml;
};

struct Options {
  fs::path pipeline, json;
  std::vector<Override> overrides;
  std::vector<DetectorArg> detectors;
  std::size_t frames = 200;
  double min_visible = 1.0, min_side = 8.0;
  std::string label;
};

[[noreturn]] void usage(const std::string& why) {
  std::cerr << "yolov8-bench: " << why << "\n"
            << "usage: yolov8-bench PIPELINE.yaml [--set k=v ...] [--frames N] [--min-visible F] [--min-side PX]\n"
            << "       [--json FILE] [--label TEXT] --detector NAME='{plugin: ..., ...}' [--detector ...]\n";
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--set") o.overrides.push_back(Override::parse(val()));
    else if (a == "--frames") o.frames = std::stoul(val());
    else if (a == "--min-visible") o.min_visible = std::stod(val());
    else if (a == "--min-side") o.min_side = std::stod(val());
    else if (a == "--json") o.json = val();
    else if (a == "--label") o.label = val();
    else if (a == "--detector") {
      const std::string v = val();
      const auto eq = v.find('=');
      if (eq == std::string::npos) usage("--detector wants NAME=YAML");
      o.detectors.push_back({v.substr(0, eq), v.substr(eq + 1)});
    } else if (!a.empty() && a[0] == '-') usage("unknown option " + a);
    else if (o.pipeline.empty()) o.pipeline = a;
    else usage("more than one pipeline file");
  }
  if (o.pipeline.empty()) usage("no pipeline file");
  if (o.detectors.empty()) usage("no --detector");
  return o;
}

cv::Rect2d box_of(const std::array<cv::Point2d, 4>& c) {
  double x0 = c[0].x, y0 = c[0].y, x1 = x0, y1 = y0;
  for (const auto& p : c) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  return cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area(), uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

struct Score {
  std::size_t gt = 0, tp = 0, fp = 0, fp_wrong_id = 0, any_id = 0, frames = 0, detections = 0;
  std::vector<double> corner_err, ms;
};

void score_frame(const Frame& f, const std::vector<Detection>& dets, const Options& o, Score* s) {
  struct Gt {
    const Detection* d;
    cv::Rect2d box;
    bool counted, matched = false, found_any = false;
  };
  std::vector<Gt> gts;
  for (const Detection& g : f.gt_markers) {
    const cv::Rect2d b = box_of(g.corners);
    const bool counted = g.confidence >= o.min_visible - 1e-9 && std::min(b.width, b.height) >= o.min_side;
    gts.push_back({&g, b, counted});
    if (counted) ++s->gt;
  }
  std::vector<const Detection*> order;
  for (const Detection& d : dets) order.push_back(&d);
  std::sort(order.begin(), order.end(), [](auto a, auto b) { return a->confidence > b->confidence; });
  for (const Detection* d : order) {
    ++s->detections;
    Gt* best = nullptr;
    double best_iou = 0.5;
    for (Gt& g : gts) {
      const double v = iou(d->box.area() > 0 ? d->box : box_of(d->corners), g.box);
      if (v >= best_iou) best_iou = v, best = &g;
    }
    if (!best) {
      ++s->fp;
      continue;
    }
    best->found_any = true;
    if (!best->counted) continue;  // don't care
    if (best->d->id != d->id) {
      ++s->fp;
      ++s->fp_wrong_id;
      continue;
    }
    if (best->matched) {
      ++s->fp;
      continue;
    }
    best->matched = true;
    ++s->tp;
    double e = 0;
    for (int k = 0; k < 4; ++k) e += std::hypot(d->corners[k].x - best->d->corners[k].x, d->corners[k].y - best->d->corners[k].y);
    s->corner_err.push_back(e / 4);
  }
  for (const Gt& g : gts)
    if (g.counted && g.found_any) ++s->any_id;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5));
  return v[i];
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

int run(const Options& o) {
  PluginRegistry registry;
  registry.scan(PluginRegistry::search_path({}));
  PipelineConfig cfg = load_pipeline(o.pipeline, o.overrides, registry);
  StageContext ctx;
  ctx.camera = cfg.camera;
  ctx.map = cfg.map;
  ctx.body_from_camera = cfg.camera_mount.body_from_camera();
  ctx.pipeline_dir = cfg.file.parent_path();
  ctx.stage = "source";
  StagePtr<Source> source = cfg.source.library->create_as<Source>();
  source->configure(cfg.source.params, ctx);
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
  for (const DetectorArg& da : o.detectors) {
    StageConfig sc = load_stage_text(da.yaml, PluginKind::kDetector, fs::current_path(), registry);
    dets.push_back(sc.library->create_as<Detector>());
    ctx.stage = "detector " + da.name;
    dets.back()->configure(sc.params, ctx);
    (void)dets.back()->detect(frames.front());  // warm-up
  }
  std::vector<Score> scores(dets.size());
  for (const Frame& f : frames) {
    for (std::size_t i = 0; i < dets.size(); ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<Detection> d = dets[i]->detect(f);
      const auto t1 = std::chrono::steady_clock::now();
      scores[i].ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      ++scores[i].frames;
      score_frame(f, d, o, &scores[i]);
    }
  }
  for (std::size_t i = 0; i < dets.size(); ++i) {
    dets[i]->close();
    const DetectorArg& da = o.detectors[i];
    const Score& s = scores[i];
    const double recall = s.gt ? static_cast<double>(s.tp) / s.gt : NAN;
    const double prec = (s.tp + s.fp) ? static_cast<double>(s.tp) / (s.tp + s.fp) : NAN;
    const double any = s.gt ? static_cast<double>(s.any_id) / s.gt : NAN;
    std::printf("%-28s %6zu %6zu %7.4f %7.4f %8zu %8.4f %7.3f %7.3f %7.2f %7.2f\n", da.name.c_str(), s.frames, s.gt,
                recall, prec, s.fp_wrong_id, any, mean(s.corner_err), percentile(s.corner_err, 0.95),
                percentile(s.ms, 0.5), mean(s.ms));
    std::fflush(stdout);
    if (json.is_open()) {
      char buf[1024];
      std::snprintf(buf, sizeof buf,
                    "{\"label\": \"%s\", \"detector\": \"%s\", \"frames\": %zu, \"gt\": %zu, \"tp\": %zu, \"fp\": %zu, "
                    "\"fp_wrong_id\": %zu, \"recall\": %.5f, \"precision\": %.5f, \"recall_any_id\": %.5f, "
                    "\"corner_err_px\": %.4f, \"corner_err_p95_px\": %.4f, \"ms_median\": %.3f, \"ms_mean\": %.3f}\n",
                    o.label.c_str(), da.name.c_str(), s.frames, s.gt, s.tp, s.fp, s.fp_wrong_id, recall, prec, any,
                    mean(s.corner_err), percentile(s.corner_err, 0.95), percentile(s.ms, 0.5), mean(s.ms));
      json << buf;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    return run(o);
  } catch (const ConfigError& e) {
    for (const auto& issue : e.issues()) std::cerr << "yolov8-bench: " << issue.to_string() << "\n";
    if (e.issues().empty()) std::cerr << "yolov8-bench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "yolov8-bench: " << e.what() << "\n";
    return 1;
  }
}
