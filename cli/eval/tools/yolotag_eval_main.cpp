// yolotag-eval: scores one trajectory against ground truth (metrics in docs/evaluation.md),
// exports trajectories as TUM files, and plots the comparison.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "plot_runner.hpp"
#include "yolotag_eval/detection_metrics.hpp"
#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/evaluate.hpp"
#include "yolotag_eval/trajectory_io.hpp"

namespace fs = std::filesystem;
using namespace yolotag::eval;

namespace {

const char* const kUsage =
    "usage: yolotag-eval EST [GT] [options]\n"
    "Scores the trajectory EST against the ground truth GT. Both may be CSV (a header naming\n"
    "x,y,z; the csv sink's output) or TUM files. Without GT, EST's gt_* columns are the truth.\n"
    "  --align MODE          none|se2|se3|sim3 (default none)\n"
    "  --pairing MODE        time|index (default time)\n"
    "  --max-dt S            time-pairing tolerance, seconds (default 0.01)\n"
    "  --rpe-delta S         RPE step, seconds (default 1)\n"
    "  --json                print one JSON object instead of the text report\n"
    "  --plot DIR            write x-y overlay and error-over-time plots (and their data) to DIR\n"
    "  --map FILE            landmark map YAML, to draw the markers in the x-y plot\n"
    "  --detections FILE     detections CSV (frame,t,id,confidence,x0,y0,...,x3,y3)\n"
    "  --gt-markers FILE     ground-truth corners CSV (the csv sink's gt_markers_path:\n"
    "                        frame,t,id[,confidence],x0,y0,...,x3,y3)\n"
    "  --min-iou V           box IoU for a detection to match a marker (default 0.5)\n"
    "  --export-tum FILE     write EST's valid poses as TUM (t x y z qx qy qz qw)\n"
    "  --export-gt-tum FILE  write the ground truth as TUM\n"
    "With only --export-tum/--export-gt-tum, nothing is scored and GT is optional.\n"
    "Exit status: 0 success, 2 bad arguments or input, 1 other failure.\n";

struct Args {
  std::vector<std::string> files;
  EvalOptions eval;
  bool json = false;
  std::optional<fs::path> plot_dir, map, detections, gt_detections, export_tum, export_gt_tum;
  double min_iou = 0.5;
};

double parse_number(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(x >= 0)) throw EvalError(flag + " needs a number >= 0, not '" + v + "'");
  return x;
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw EvalError(s + " needs a value");
      return argv[++i];
    };
    if (s == "-h" || s == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    else if (s == "--align") a.eval.align = parse_align_mode(next());
    else if (s == "--pairing") a.eval.pairing.mode = parse_pairing(next());
    else if (s == "--max-dt") a.eval.pairing.max_dt = parse_number(s, next());
    else if (s == "--rpe-delta") a.eval.rpe_delta_s = parse_number(s, next());
    else if (s == "--json") a.json = true;
    else if (s == "--plot") a.plot_dir = fs::path(next());
    else if (s == "--map") a.map = fs::path(next());
    else if (s == "--detections") a.detections = fs::path(next());
    else if (s == "--gt-markers" || s == "--gt-detections") a.gt_detections = fs::path(next());
    else if (s == "--min-iou") a.min_iou = parse_number(s, next());
    else if (s == "--export-tum") a.export_tum = fs::path(next());
    else if (s == "--export-gt-tum") a.export_gt_tum = fs::path(next());
    else if (s.size() > 1 && s[0] == '-') throw EvalError("unknown option '" + s + "' (see --help)");
    else a.files.push_back(s);
  }
  if (a.files.empty() || a.files.size() > 2) throw EvalError("give EST and optionally GT (see --help)");
  if (a.detections.has_value() != a.gt_detections.has_value())
    throw EvalError("--detections and --gt-markers go together");
  // An export onto one of the inputs would destroy it before (or while) it is read.
  std::vector<fs::path> inputs(a.files.begin(), a.files.end());
  for (const auto& p : {a.map, a.detections, a.gt_detections})
    if (p) inputs.push_back(*p);
  for (const auto& [flag, out] : {std::pair{"--export-tum", a.export_tum}, std::pair{"--export-gt-tum", a.export_gt_tum}}) {
    if (!out) continue;
    std::error_code ec;
    const fs::path target = fs::weakly_canonical(*out, ec);
    for (const fs::path& in : inputs)
      if (!ec && target == fs::weakly_canonical(in, ec))
        throw EvalError(std::string(flag) + " " + out->string() + " is an input of this run; give another file");
  }
  if (a.export_tum && a.export_gt_tum && fs::weakly_canonical(*a.export_tum) == fs::weakly_canonical(*a.export_gt_tum))
    throw EvalError("--export-tum and --export-gt-tum name the same file " + a.export_tum->string());
  // IoU lies in [0, 1]; a threshold above 1 would silently match nothing.
  if (!(a.min_iou > 0.0 && a.min_iou <= 1.0))
    throw EvalError("--min-iou " + std::to_string(a.min_iou) + " is outside (0, 1]");
  return a;
}

void write_file_tum(const Trajectory& t, const fs::path& path) {
  std::ofstream out(path);
  if (!out) throw EvalError("cannot write " + path.string());
  write_tum(t, out);
  if (!out) throw EvalError("writing " + path.string() + " failed");
}

int run(const Args& a) {
  const LoadedTrajectory est_file = read_trajectory_file(a.files[0]);
  std::optional<Trajectory> gt;
  if (a.files.size() == 2) {
    gt = read_trajectory_file(a.files[1]).estimate;
  } else if (est_file.ground_truth) {
    gt = est_file.ground_truth;
  }
  if (a.export_tum) write_file_tum(est_file.estimate, *a.export_tum);
  if (a.export_gt_tum) {
    if (!gt) throw EvalError("--export-gt-tum: no ground truth (no GT file and no gt_* columns in " + a.files[0] + ")");
    write_file_tum(*gt, *a.export_gt_tum);
  }
  const bool export_only = (a.export_tum || a.export_gt_tum) && !a.json && !a.plot_dir && !a.detections;
  if (export_only && !gt) return 0;
  if (!gt)
    throw EvalError(a.files[0] + " has no gt_x,gt_y,gt_z columns; give the ground truth as a second file");

  EvalResult r = evaluate(est_file.estimate, *gt, a.eval);
  if (a.detections) {
    r.detection = score_detections(read_marker_file(*a.detections), read_marker_file(*a.gt_detections), a.min_iou);
  }
  if (a.json) std::cout << r.to_json() << "\n";
  else if (!export_only) std::cout << r.to_text();

  if (a.plot_dir) {
    fs::create_directories(*a.plot_dir);
    const fs::path pairs = *a.plot_dir / "pairs.csv", curves = *a.plot_dir / "curves.csv";
    {
      std::ofstream p(pairs), c(curves);
      write_pairs_csv(r, p);
      write_curves_csv(r, c);
    }
    std::vector<std::string> args{"--pairs", pairs.string(), "--curves", curves.string(), "--out",
                                  a.plot_dir->string(), "--title", fs::path(a.files[0]).filename().string(),
                                  "--align", to_string(a.eval.align)};
    if (a.map) args.insert(args.end(), {"--map", a.map->string()});
    if (run_plot_script("plot_eval.py", args, *a.plot_dir / "plot.log") && !a.json)
      std::cout << "plots: " << (*a.plot_dir / "xy.png").string() << ", " << (*a.plot_dir / "error.png").string() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse_args(argc, argv));
  } catch (const InputError& e) {
    std::cerr << "yolotag-eval: " << e.what() << "\n";
    return 2;
  } catch (const EvalError& e) {
    std::cerr << "yolotag-eval: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "yolotag-eval: " << e.what() << "\n";
    return 1;
  }
}
