#include "yolotag/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "bounded_queue.hpp"
#include "yolotag/detector.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/solver.hpp"
#include "yolotag/source.hpp"

namespace yolotag {

namespace {

using Clock = std::chrono::steady_clock;

// A non-causal filter may hold many frames; beyond this many, held frames lose their image
// (sinks still get everything else) so that a zero-phase run over a long flight fits in memory.
constexpr std::size_t kMaxHeldImages = 64;

struct Item {
  FrameResult result;
  Clock::time_point produced;
};
using ItemPtr = std::unique_ptr<Item>;
using Queue = detail::BoundedQueue<ItemPtr>;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Durations of one stage's calls.
struct Timings {
  std::vector<float> ms;
  void add(double v) { ms.push_back(static_cast<float>(v)); }
  StageStats stats(std::string stage, std::string plugin) const {
    StageStats s;
    s.stage = std::move(stage);
    s.plugin = std::move(plugin);
    s.items = ms.size();
    if (ms.empty()) return s;
    std::vector<float> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    auto pct = [&](double p) { return double(sorted[std::min(sorted.size() - 1, std::size_t(p * (sorted.size() - 1) + 0.5))]); };
    s.median_ms = pct(0.5);
    s.p95_ms = pct(0.95);
    s.max_ms = sorted.back();
    double sum = 0;
    for (float v : sorted) sum += v;
    s.mean_ms = sum / sorted.size();
    return s;
  }
};

// The first error of the run wins; later ones are usually its consequences.
class ErrorSlot {
 public:
  void set(const std::string& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (message_.empty()) message_ = message;
  }
  std::string get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return message_;
  }

 private:
  mutable std::mutex mutex_;
  std::string message_;
};

std::string describe_exception(const std::string& stage, const std::exception& e) {
  if (dynamic_cast<const StageError*>(&e)) return e.what();
  return stage + ": " + e.what();
}

struct Stages {
  StagePtr<Source> source;
  StagePtr<Detector> detector;
  StagePtr<Solver> solver;
  StagePtr<Filter> filter;
  std::vector<StagePtr<Sink>> sinks;
  std::vector<Stage*> configured;  // in configure order, for closing after a failure
};

StageContext make_context(const PipelineConfig& config, const StageConfig& stage) {
  StageContext ctx;
  ctx.stage = stage.key_path;
  ctx.camera = config.camera;
  ctx.map = config.map;
  ctx.body_from_camera = config.camera_mount.body_from_camera();
  ctx.pipeline_dir = config.file.empty() ? std::filesystem::current_path() : config.file.parent_path();
  return ctx;
}

template <class T>
StagePtr<T> configure_stage(const PipelineConfig& config, const StageConfig& stage, Stages* stages) {
  StagePtr<T> s = stage.library->create_as<T>();
  try {
    s->configure(stage.params, make_context(config, stage));
  } catch (const ConfigError& e) {
    // Plugins raise issues without knowing where they sit in the pipeline: say it.
    std::vector<ConfigIssue> issues = e.issues();
    for (auto& i : issues) {
      if (i.location.empty()) i.location = config.file.empty() ? stage.key_path : config.file.string();
      if (i.key_path.empty()) i.key_path = stage.key_path;
      else if (i.key_path.rfind(stage.key_path, 0) != 0) i.key_path = stage.key_path + "." + i.key_path;
      i.message = "plugin '" + stage.plugin + "': " + i.message;
    }
    throw ConfigError(std::move(issues));
  } catch (const std::exception& e) {
    throw StageError(stage.key_path, "plugin '" + stage.plugin + "' failed to configure: " + e.what());
  }
  stages->configured.push_back(s.get());
  return s;
}

void close_quietly(const std::vector<Stage*>& stages) {
  for (auto it = stages.rbegin(); it != stages.rend(); ++it) {
    try {
      (*it)->close();
    } catch (...) {
    }
  }
}

class Progress {
 public:
  Progress(std::ostream* out, std::optional<std::size_t> total) : out_(out), total_(total) {}
  void update(std::uint64_t frames, Clock::time_point start, bool force = false) {
    if (out_ == nullptr) return;
    const auto now = Clock::now();
    if (!force && now - last_ < std::chrono::milliseconds(500)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    const double fps = elapsed > 0 ? frames / elapsed : 0;
    char line[160];
    if (total_ && *total_ > 0) {
      const double eta = fps > 0 ? (double(*total_) - frames) / fps : 0;
      std::snprintf(line, sizeof line, "\r%llu/%zu frames  %.1f FPS  ETA %.0f s   ",
                    static_cast<unsigned long long>(frames), *total_, fps, std::max(0.0, eta));
    } else {
      std::snprintf(line, sizeof line, "\r%llu frames  %.1f FPS   ", static_cast<unsigned long long>(frames), fps);
    }
    *out_ << line << std::flush;
    shown_ = true;
  }
  void finish() {
    if (out_ != nullptr && shown_) *out_ << "\n" << std::flush;
  }

 private:
  std::ostream* out_;
  std::optional<std::size_t> total_;
  Clock::time_point last_{};
  bool shown_ = false;
};

}  // namespace

RunStats run_pipeline(const PipelineConfig& config, const RunOptions& options) {
  // ---- configure: outputs first, the source (which may open a device) last ----
  // The source comes before the stages that use the camera, because it may carry its own
  // calibration (a bag's camera_info), which then replaces the pipeline's for them.
  Stages st;
  PipelineConfig effective = config;
  try {
    for (const auto& s : config.sinks) st.sinks.push_back(configure_stage<Sink>(config, s, &st));
    st.source = configure_stage<Source>(config, config.source, &st);
    if (auto camera = st.source->camera_model()) effective.camera = std::move(camera);
    if (config.filter) st.filter = configure_stage<Filter>(effective, *config.filter, &st);
    if (config.solver) st.solver = configure_stage<Solver>(effective, *config.solver, &st);
    if (config.detector) st.detector = configure_stage<Detector>(effective, *config.detector, &st);
  } catch (...) {
    close_quietly(st.configured);
    throw;
  }

  const bool live = st.source->is_live();
  const std::size_t capacity = std::max<std::size_t>(1, options.queue_capacity);
  // Queue 0 follows the source; one more after each middle stage.
  std::vector<std::unique_ptr<Queue>> queues;
  queues.push_back(std::make_unique<Queue>(live ? 1 : capacity, live));
  ErrorSlot error;
  std::atomic<bool> interrupted{false};
  Timings t_source, t_detector, t_solver, t_filter;
  std::vector<Timings> t_sinks(st.sinks.size());
  std::vector<float> latencies;
  std::uint64_t frames = 0, detections = 0, valid = 0;
  const auto start = Clock::now();
  Progress progress(live ? nullptr : options.progress, st.source->frame_count());

  std::vector<std::thread> threads;

  // ---- source ----
  threads.emplace_back([&, out = queues[0].get()] {
    std::uint64_t index = 0;
    try {
      while (true) {
        if (options.stop && options.stop->load()) {
          interrupted = true;
          break;
        }
        const auto t0 = Clock::now();
        std::optional<Frame> frame = st.source->next();
        if (!frame) break;
        t_source.add(ms_since(t0));
        auto item = std::make_unique<Item>();
        item->result.index = index++;
        item->result.frame = std::move(*frame);
        item->produced = Clock::now();
        if (!out->push(std::move(item))) break;  // downstream failed
      }
    } catch (const std::exception& e) {
      error.set(describe_exception("source", e));
    }
    out->close();
  });

  // ---- middle stages: each pops from the last queue and pushes to a new one ----
  auto add_stage = [&](auto work) {
    Queue* in = queues.back().get();
    queues.push_back(std::make_unique<Queue>(capacity, false));
    Queue* out = queues.back().get();
    threads.emplace_back([&, in, out, work]() mutable {
      try {
        work(in, out);
      } catch (const std::exception& e) {
        error.set(e.what());
        in->close();  // upstream stops producing
      }
      out->close();
    });
  };
  auto guarded = [](const char* stage, auto&& fn) {
    try {
      fn();
    } catch (const StageError&) {
      throw;
    } catch (const std::exception& e) {
      throw StageError(stage, e.what());
    }
  };

  if (st.detector) {
    add_stage([&](Queue* in, Queue* out) {
      while (auto item = in->pop()) {
        const auto t0 = Clock::now();
        guarded("detector", [&] { (*item)->result.detections = st.detector->detect((*item)->result.frame); });
        t_detector.add(ms_since(t0));
        if (!out->push(std::move(*item))) return;
      }
    });
  }
  if (st.solver) {
    add_stage([&](Queue* in, Queue* out) {
      const bool has_filter = static_cast<bool>(st.filter);
      while (auto item = in->pop()) {
        FrameResult& r = (*item)->result;
        const auto t0 = Clock::now();
        guarded("solver", [&] { r.raw_pose = st.solver->solve(r.frame, r.detections); });
        t_solver.add(ms_since(t0));
        if (!has_filter) r.pose = r.raw_pose;
        if (!out->push(std::move(*item))) return;
      }
    });
  }
  if (st.filter) {
    add_stage([&](Queue* in, Queue* out) {
      std::deque<ItemPtr> held;
      auto release = [&](std::vector<PoseEstimate>& outs) {
        if (outs.size() > held.size())
          throw StageError("filter", "returned " + std::to_string(outs.size()) + " estimates for " +
                                         std::to_string(held.size()) + " pending (each input must come out once)");
        for (auto& p : outs) {
          ItemPtr item = std::move(held.front());
          held.pop_front();
          item->result.pose = std::move(p);
          if (!out->push(std::move(item))) return false;
        }
        return true;
      };
      while (auto item = in->pop()) {
        std::vector<PoseEstimate> outs;
        const auto t0 = Clock::now();
        guarded("filter", [&] { outs = st.filter->push(*(*item)->result.raw_pose); });
        t_filter.add(ms_since(t0));
        held.push_back(std::move(*item));
        if (held.size() > kMaxHeldImages) held[held.size() - kMaxHeldImages - 1]->result.frame.image.release();
        if (!release(outs)) return;
      }
      std::vector<PoseEstimate> outs;
      guarded("filter", [&] { outs = st.filter->flush(); });
      if (!release(outs)) return;
      if (!held.empty())
        throw StageError("filter", std::to_string(held.size()) + " estimates never came out after flush()");
    });
  }

  // ---- sinks: one thread writes to all of them, in order ----
  threads.emplace_back([&, in = queues.back().get()] {
    try {
      while (auto item = in->pop()) {
        const FrameResult& r = (*item)->result;
        for (std::size_t i = 0; i < st.sinks.size(); ++i) {
          const auto t0 = Clock::now();
          try {
            st.sinks[i]->write(r);
          } catch (const StageError&) {
            throw;
          } catch (const std::exception& e) {
            throw StageError(config.sinks[i].key_path, e.what());
          }
          t_sinks[i].add(ms_since(t0));
        }
        ++frames;
        detections += r.detections.size();
        if (r.pose && r.pose->valid) ++valid;
        latencies.push_back(static_cast<float>(ms_since((*item)->produced)));
        progress.update(frames, start);
      }
    } catch (const std::exception& e) {
      error.set(e.what());
      in->close();
    }
  });

  // Wakes a live source blocked in next() when a stop is requested.
  std::atomic<bool> finished{false};
  std::thread interrupter([&] {
    while (!finished.load()) {
      if (options.stop && options.stop->load()) {
        st.source->interrupt();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  for (auto& t : threads) t.join();
  finished = true;
  interrupter.join();
  progress.finish();

  RunStats stats;
  stats.frames = frames;
  stats.detections = detections;
  stats.valid_poses = valid;
  stats.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  stats.fps = stats.wall_s > 0 ? frames / stats.wall_s : 0;
  stats.interrupted = interrupted;
  stats.dropped = queues[0]->dropped();
  {
    Timings lat;
    lat.ms = std::move(latencies);
    StageStats l = lat.stats("", "");
    stats.latency_median_ms = l.median_ms;
    stats.latency_p95_ms = l.p95_ms;
  }
  stats.stages.push_back(t_source.stats("source", config.source.plugin));
  stats.stages.back().dropped = stats.dropped;
  if (config.detector) stats.stages.push_back(t_detector.stats("detector", config.detector->plugin));
  if (config.solver) stats.stages.push_back(t_solver.stats("solver", config.solver->plugin));
  if (config.filter) stats.stages.push_back(t_filter.stats("filter", config.filter->plugin));
  for (std::size_t i = 0; i < st.sinks.size(); ++i)
    stats.stages.push_back(t_sinks[i].stats(config.sinks[i].key_path, config.sinks[i].plugin));

  // ---- close: every stage, even after an error, so every sink is flushed ----
  auto close_one = [&](Stage* s, const std::string& name) {
    try {
      s->close();
    } catch (const std::exception& e) {
      error.set(name + ": close failed: " + e.what());
    }
  };
  close_one(st.source.get(), "source");
  if (st.detector) close_one(st.detector.get(), "detector");
  if (st.solver) close_one(st.solver.get(), "solver");
  if (st.filter) close_one(st.filter.get(), "filter");
  stats.error = error.get();
  for (std::size_t i = 0; i < st.sinks.size(); ++i) {
    try {
      st.sinks[i]->on_run_end(stats);
    } catch (const std::exception& e) {
      error.set(config.sinks[i].key_path + ": " + e.what());
    }
    close_one(st.sinks[i].get(), config.sinks[i].key_path);
  }
  stats.error = error.get();
  return stats;
}

}  // namespace yolotag
