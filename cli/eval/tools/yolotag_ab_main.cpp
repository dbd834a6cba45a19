// yolotag-ab: runs several configurations (pipeline files, or one pipeline under several
// --set variants) on the same input with yolotag-run, scores every run against the ground
// truth and reports a table, results.json, results.csv and plots.

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "ab_options.hpp"
#include "ab_report.hpp"
#include "plot_runner.hpp"
#include "run_stats_json.hpp"
#include "subprocess.hpp"
#include "yolotag_eval/detection_metrics.hpp"
#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/json_writer.hpp"
#include "yolotag_eval/trajectory_io.hpp"

namespace fs = std::filesystem;
using namespace yolotag::eval;

namespace {

// A configuration that yolotag-run rejects: exit 2 like a usage error, without the usage text.
class ValidationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::vector<std::string> set_args(const std::vector<std::string>& sets) {
  std::vector<std::string> out;
  for (const auto& s : sets) {
    out.push_back("--set");
    out.push_back(s);
  }
  return out;
}

struct Validated {
  std::string filter_plugin;  // "" when the pipeline has no filter
  std::string filter_json;    // the resolved filter stage as a JSON object ("" without one)
  std::string without_filter; // the resolved pipeline minus filter, sinks and name
  std::string map;            // absolute path of the landmark map, "" without one
};

// A resolved stage mapping (scalars and flat lists) as JSON, for the plot scripts.
std::string stage_json(const YAML::Node& stage) {
  JsonWriter w(0);
  w.begin_object();
  for (const auto& kv : stage) {
    const std::string key = kv.first.as<std::string>();
    auto scalar = [&w](const YAML::Node& n) {
      const std::string text = n.as<std::string>();
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (!text.empty() && *end == '\0' && n.Tag() != "!") w.value(v);
      else w.value(text);
    };
    w.key(key);
    if (kv.second.IsSequence()) {
      w.begin_array();
      for (const auto& e : kv.second) scalar(e);
      w.end_array();
    } else if (kv.second.IsScalar()) {
      scalar(kv.second);
    } else {
      w.null();
    }
  }
  w.end_object();
  return w.str();
}

// `yolotag-run P --validate`: checks every configuration before anything runs, and tells
// which configurations differ only in their filter (for the filter plots).
Validated validate(const AbOptions& o, const Configuration& c, const fs::path& log) {
  std::vector<std::string> argv{o.runner.string(), c.pipeline.string()};
  for (const auto& a : set_args(o.sets)) argv.push_back(a);
  for (const auto& a : set_args(c.sets)) argv.push_back(a);
  argv.push_back("--validate");
  fs::remove(log);
  std::string out;
  const int rc = run_process_capture(argv, out, log);
  if (rc != 0)
    throw ValidationError("configuration '" + c.name + "' does not validate (" + shell_quote(argv) +
                     " exited with " + std::to_string(rc) + "):\n" + tail_of_file(log, 30));
  Validated v;
  try {
    YAML::Node root = YAML::Load(out);
    if (root.IsMap()) {
      if (root["filter"] && root["filter"]["plugin"]) {
        v.filter_plugin = root["filter"]["plugin"].as<std::string>();
        v.filter_json = stage_json(root["filter"]);
      }
      if (root["map"] && root["map"].IsScalar()) v.map = root["map"].as<std::string>();
      root.remove("filter");
      root.remove("sinks");
      root.remove("name");
      YAML::Emitter e;
      e << root;
      v.without_filter = e.c_str();
    }
  } catch (const YAML::Exception&) {
    // Not YAML: no filter pairs can be found, the runs themselves are unaffected.
  }
  return v;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw EvalError("cannot write " + path.string());
}

RunRecord run_one(const AbOptions& o, const Configuration& c, int seed, const std::optional<Trajectory>& shared_gt) {
  RunRecord r;
  r.seed = seed;
  r.dir = fs::absolute(o.out / "runs" / c.slug);
  if (seed >= 0) r.dir /= "seed" + std::to_string(seed);
  fs::create_directories(r.dir);
  r.poses_csv = r.dir / "poses.csv";
  r.stats_json = r.dir / "stats.json";
  r.log = r.dir / "run.log";
  fs::remove(r.log);
  fs::remove(r.poses_csv);
  fs::remove(r.stats_json);
  r.command = {o.runner.string(), c.pipeline.string()};
  // Ours last, so that nothing a variant says can move the outputs we read.
  std::vector<std::string> sets = o.sets;
  sets.insert(sets.end(), c.sets.begin(), c.sets.end());
  sets.push_back("sinks.0.path=" + r.poses_csv.string());
  if (o.detections) {
    sets.push_back("sinks.0.detections_path=" + (r.dir / "detections.csv").string());
    sets.push_back("sinks.0.gt_markers_path=" + (r.dir / "gt_markers.csv").string());
  }
  if (seed >= 0) sets.push_back("source.seed=" + std::to_string(seed));
  for (const auto& a : set_args(sets)) r.command.push_back(a);
  r.command.insert(r.command.end(), {"--stats-json", r.stats_json.string(), "--quiet"});

  const int rc = run_process(r.command, r.log);
  if (rc != 0) {
    r.error = "yolotag-run exited with " + std::to_string(rc) + "; log " + r.log.string() + ":\n" + tail_of_file(r.log);
    return r;
  }
  try {
    r.stats = read_run_stats(r.stats_json);
    if (!r.stats.error.empty()) throw EvalError("the run reported an error: " + r.stats.error);
    const LoadedTrajectory lt = read_trajectory_file(r.poses_csv);
    const Trajectory* gt = shared_gt ? &*shared_gt : (lt.ground_truth ? &*lt.ground_truth : nullptr);
    if (!gt)
      throw EvalError(r.poses_csv.string() + " has no gt_x,gt_y,gt_z columns (the source knows no ground truth); give --gt FILE");
    EvalResult e = evaluate(lt.estimate, *gt, o.eval);
    if (o.detections)
      e.detection = score_detections(read_marker_file(r.dir / "detections.csv"),
                                     read_marker_file(r.dir / "gt_markers.csv"));
    r.curves_csv = r.dir / "curves.csv";
    r.pairs_csv = r.dir / "pairs.csv";
    {
      std::ofstream cv(r.curves_csv), pv(r.pairs_csv);
      write_curves_csv(e, cv);
      write_pairs_csv(e, pv);
      // TUM copies for evo and other tools.
      if (lt.estimate.has_time) {
        std::ofstream te(r.dir / "poses.tum"), tg(r.dir / "gt.tum");
        write_tum(lt.estimate, te);
        if (gt->has_time) write_tum(*gt, tg);
      }
    }
    r.eval = std::move(e);
    r.ok = true;
  } catch (const std::exception& ex) {
    r.error = ex.what();
  }
  return r;
}

int run(const AbOptions& o) {
  if (!fs::exists(o.runner))
    throw UsageError("yolotag-run not found at " + o.runner.string() + " (build it, or pass --runner PATH)");
  const auto configs = make_configurations(o);
  fs::create_directories(o.out);
  std::optional<Trajectory> shared_gt;
  if (o.gt) shared_gt = read_trajectory_file(*o.gt).estimate;

  std::vector<ConfigRecord> records;
  std::string map_path;  // the first configuration's map, for the x-y plot
  std::map<std::string, std::vector<std::size_t>> same_but_filter;
  for (const auto& c : configs) {
    fs::create_directories(o.out / "runs" / c.slug);
    const Validated v = validate(o, c, fs::absolute(o.out / "runs" / c.slug / "validate.log"));
    ConfigRecord rec;
    rec.config = c;
    rec.filter_plugin = v.filter_plugin;
    rec.filter_json = v.filter_json;
    if (map_path.empty()) map_path = v.map;
    if (!v.without_filter.empty()) same_but_filter[v.without_filter].push_back(records.size());
    records.push_back(std::move(rec));
  }
  // Raw/filtered pairs: identical pipelines except the filter, one of them unfiltered.
  std::vector<std::pair<std::string, std::string>> filter_pairs;
  for (const auto& [key, idx] : same_but_filter)
    for (std::size_t raw : idx) {
      const auto& f = records[raw].filter_plugin;
      if (!f.empty() && f != "none") continue;
      for (std::size_t filt : idx) {
        const auto& g = records[filt].filter_plugin;
        if (!g.empty() && g != "none") filter_pairs.emplace_back(records[raw].config.name, records[filt].config.name);
      }
    }

  std::vector<int> seeds;
  if (o.repeat == 0) seeds.push_back(-1);
  for (int k = 0; k < o.repeat; ++k) seeds.push_back(o.seed_base + k);
  const std::size_t total = configs.size() * seeds.size();
  std::size_t done = 0, failed = 0;
  for (auto& rec : records) {
    for (int seed : seeds) {
      ++done;
      std::fprintf(stderr, "[%zu/%zu] %s%s ... ", done, total, rec.config.name.c_str(),
                   seed >= 0 ? (" seed " + std::to_string(seed)).c_str() : "");
      const auto t0 = std::chrono::steady_clock::now();
      RunRecord r = run_one(o, rec.config, seed, shared_gt);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r.ok) {
        std::fprintf(stderr, "ok (%.1f s, ATE 3-D %.4f m)\n", s, r.eval->ate_3d.rmse);
      } else {
        ++failed;
        std::fprintf(stderr, "FAILED\n  %s\n  command: %s\n", r.error.c_str(), shell_quote(r.command).c_str());
        if (!o.keep_going) throw EvalError("a run failed (use --keep-going to record it and go on)");
      }
      rec.runs.push_back(std::move(r));
    }
  }
  for (std::size_t i = 1; i < records.size(); ++i) {
    Comparison cmp;
    try {
      const auto series = paired_errors(records[0], records[i]);
      std::size_t n = 0;
      for (const auto& s : series) n += s.a.size();
      if (n == 0) cmp.status = "no common frames";
      else {
        cmp.ate_3d = paired_block_bootstrap(series, o.bootstrap);
        cmp.status = "ok";
      }
    } catch (const EvalError& e) {
      cmp.status = std::string("not compared: ") + e.what();
    }
    records[i].vs_reference = cmp;
  }

  const fs::path results = o.out / "results.json";
  write_text(results, results_json(records, o, map_path, filter_pairs));
  write_text(o.out / "results.csv", results_csv(records));
  const std::string table = markdown_table(records, o);
  write_text(o.out / "results.md", table);
  std::cout << table;
  if (o.plots)
    run_plot_script("plot_ab.py", {"--results", results.string(), "--out", o.out.string()}, o.out / "plot.log");
  std::fprintf(stderr, "results: %s, %s, %s\n", results.string().c_str(), (o.out / "results.csv").string().c_str(),
               (o.out / "results.md").string().c_str());
  return failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const AbOptions o = parse_ab_args(std::vector<std::string>(argv + 1, argv + argc));
    return run(o);
  } catch (const UsageError& e) {
    if (std::string(e.what()).empty()) {
      std::cout << kAbUsage;
      return 0;
    }
    std::cerr << "yolotag-ab: " << e.what() << "\n" << kAbUsage;
    return 2;
  } catch (const ValidationError& e) {
    std::cerr << "yolotag-ab: " << e.what();
    return 2;
  } catch (const InputError& e) {
    std::cerr << "yolotag-ab: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "yolotag-ab: " << e.what() << "\n";
    return 1;
  }
}
