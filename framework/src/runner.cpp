#include "yolotag/runner.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <memory>
#include <thread>

#include <sys/resource.h>

#include "prediction_feed.hpp"
#include "stage_loop.hpp"
#include "yolotag/detector.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/make_stage.hpp"
#include "yolotag/pose_rules.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/solver.hpp"
#include "yolotag/source.hpp"

namespace yolotag {

namespace {

using namespace detail;

// A non-causal filter may hold many frames; beyond this many, held frames lose their image
// (sinks still get everything else) so that a zero-phase run over a long flight fits in memory.
constexpr std::size_t kMaxHeldImages = 64;

class Progress {
 public:
  Progress(std::ostream* out, std::optional<std::size_t> total) : out_(out), total_(total) {}
  void update(std::uint64_t frames, Clock::time_point start) {
    if (out_ == nullptr) return;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(500)) return;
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

// CPU time (user + system) of every thread of the process so far, seconds.
double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  auto sec = [](const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

// ---- the work of each stage kind --------------------------------------------------------

class SourceWork final : public StageWork {
 public:
  SourceWork(const StageConfig& c, Source& source) : StageWork(c.key_path, c.plugin), source_(source) {}
  bool produce(Output& out) override {
    const CallTimer call;
    std::optional<Frame> frame = source_.next();
    if (!frame) return false;
    call.stop(timings);
    auto item = std::make_unique<Item>();
    item->result.index = index_++;
    item->result.frame = std::move(*frame);
    // Latency counts from the frame's arrival when a live source knows it (its time in the
    // source, e.g. decoding, is part of what a controller waits for).
    item->produced = item->result.frame.received ? *item->result.frame.received : Clock::now();
    out.push(std::move(item));
    return true;
  }
  void process(ItemPtr, Output&) override {}

 private:
  Source& source_;
  std::uint64_t index_ = 0;
};

class DetectorWork final : public StageWork {
 public:
  // `uses_prediction`: the plugin declared kUsesPrediction; `feed` null: no solver, no poses.
  DetectorWork(const StageConfig& c, Detector& d, bool uses_prediction, PredictionFeed* feed)
      : StageWork(c.key_path, c.plugin), detector_(d), uses_prediction_(uses_prediction), feed_(feed) {}
  void process(ItemPtr item, Output& out) override {
    const Frame& frame = item->result.frame;
    std::optional<MarkerPrediction> prediction;
    // Waiting for the previous frame's pose (offline) is not the detector's time.
    if (uses_prediction_ && feed_ != nullptr) prediction = feed_->for_frame(item->result.index, frame.t);
    const CallTimer call;
    if (uses_prediction_) {
      if (!prediction) {
        prediction.emplace();
        prediction->reason = "no solver: no pose to predict from";
      }
      item->result.detections = detector_.detect_with_prediction(frame, *prediction);
    } else {
      item->result.detections = detector_.detect(frame);
    }
    call.stop(timings);
    out.push(std::move(item));
  }

 private:
  Detector& detector_;
  bool uses_prediction_;
  PredictionFeed* feed_;
};

class SolverWork final : public StageWork {
 public:
  SolverWork(const StageConfig& c, Solver& s, bool has_filter, PredictionFeed* feed)
      : StageWork(c.key_path, c.plugin), solver_(s), has_filter_(has_filter), feed_(feed) {}
  void process(ItemPtr item, Output& out) override {
    FrameResult& r = item->result;
    const CallTimer call;
    r.raw_pose = solver_.solve(r.frame, r.detections);
    call.stop(timings);
    enforce_pose_rules(*r.raw_pose, stage() + " (" + plugin() + ")");
    if (!has_filter_) {
      r.pose = r.raw_pose;
      if (feed_ != nullptr) feed_->publish(r.index, *r.raw_pose);
    }
    out.push(std::move(item));
  }

 private:
  Solver& solver_;
  bool has_filter_;
  PredictionFeed* feed_;
};

// Holds frames until the filter releases their estimates (every input comes out once, in order).
class FilterWork final : public StageWork {
 public:
  FilterWork(const StageConfig& c, Filter& f, PredictionFeed* feed, bool live)
      : StageWork(c.key_path, c.plugin), filter_(f), feed_(feed), live_(live) {}
  void process(ItemPtr item, Output& out) override {
    if (!item->result.raw_pose) throw StageError(stage(), "the filter got a frame without a pose (no solver?)");
    const CallTimer call;
    const Frame& frame = item->result.frame;
    const FilterInput input{*item->result.raw_pose, item->result.index,
                            frame.telemetry ? &*frame.telemetry : nullptr, live_, frame.received};
    std::vector<PoseEstimate> outs = filter_.push_input(input);
    call.stop(timings);
    if (feed_ != nullptr) {
      // This frame's own estimate came out at once when everything held is released.
      const bool at_once = !outs.empty() && outs.size() == held_.size() + 1;
      feed_->publish(item->result.index,
                     PredictionFeed::pose_to_publish(*item->result.raw_pose, at_once ? &outs.back() : nullptr));
    }
    held_.push_back(std::move(item));
    if (held_.size() > kMaxHeldImages) held_[held_.size() - kMaxHeldImages - 1]->result.frame.image.release();
    release(outs, out);
  }
  void finish(Output& out) override {
    std::vector<PoseEstimate> outs = filter_.flush();
    release(outs, out);
    if (!out.closed() && !held_.empty())
      throw StageError(stage(), std::to_string(held_.size()) + " estimates never came out after flush()");
  }

 private:
  void release(std::vector<PoseEstimate>& outs, Output& out) {
    if (outs.size() > held_.size())
      throw StageError(stage(), "returned " + std::to_string(outs.size()) + " estimates for " +
                                    std::to_string(held_.size()) + " pending (each input must come out once)");
    for (auto& p : outs) {
      ItemPtr item = std::move(held_.front());
      held_.pop_front();
      enforce_pose_rules(p, stage() + " (" + plugin() + ")");
      item->result.pose = std::move(p);
      if (!out.push(std::move(item))) return;
    }
  }
  Filter& filter_;
  PredictionFeed* feed_;
  bool live_ = false;
  std::deque<ItemPtr> held_;
};

// One thread writes every frame to all sinks, in sink order, so rows of one frame are complete
// in every sink before the next frame.
class SinksWork final : public StageWork {
 public:
  struct Counters {
    std::uint64_t frames = 0, detections = 0, valid = 0;
    Timings latencies;  // bounded memory on long runs (see Timings)
  };
  SinksWork(const std::vector<StageConfig>& configs, std::vector<StagePtr<Sink>>& sinks, Progress& progress,
            Clock::time_point start)
      : StageWork("sinks", "sinks"), per_sink(sinks.size()), configs_(configs), sinks_(sinks), progress_(progress),
        start_(start) {}
  void process(ItemPtr item, Output&) override {
    const FrameResult& r = item->result;
    for (std::size_t i = 0; i < sinks_.size(); ++i) {
      const CallTimer call;
      try {
        sinks_[i]->write(r);
      } catch (...) {
        throw StageFailure{describe_current_exception(configs_[i].key_path, configs_[i].plugin)};
      }
      call.stop(per_sink[i]);
    }
    ++counters.frames;
    counters.detections += r.detections.size();
    if (r.pose && r.pose->valid) ++counters.valid;
    counters.latencies.add(ms_since(item->produced));
    progress_.update(counters.frames, start_);
  }

  Counters counters;
  std::vector<Timings> per_sink;  // the time of each sink's write(), in sink order

 private:
  const std::vector<StageConfig>& configs_;
  std::vector<StagePtr<Sink>>& sinks_;
  Progress& progress_;
  Clock::time_point start_;
};

// ---- making the stages -------------------------------------------------------------------

struct Stages {
  // Declared first, destroyed last: stages hold views into it and objects from it.
  std::shared_ptr<SharedObjectStore> shared;
  StagePtr<Source> source;
  StagePtr<Detector> detector;
  StagePtr<Solver> solver;
  StagePtr<Filter> filter;
  std::vector<StagePtr<Sink>> sinks;
  std::vector<Stage*> configured;  // in configure order, for closing after a failure

  template <class T>
  StagePtr<T> make(const StageConfig& config, StageEnvironment& env) {
    StagePtr<T> s = make_stage<T>(config, env);
    configured.push_back(s.get());
    return s;
  }
  void close_quietly() {
    for (auto it = configured.rbegin(); it != configured.rend(); ++it) {
      try {
        (*it)->close();
      } catch (...) {
      }
    }
  }
};

}  // namespace

RunStats run_pipeline(const PipelineConfig& config, const RunOptions& options) {
  // ---- configure: outputs first, the source (which may open a device) last ----
  // The source comes before the stages that use the camera, because it may carry its own
  // calibration (a bag's camera_info), which then replaces the pipeline's for them.
  Stages st;
  StageEnvironment env = environment_of(config);
  st.shared = env.shared;
  try {
    for (const auto& s : config.sinks) st.sinks.push_back(st.make<Sink>(s, env));
    st.source = st.make<Source>(config.source, env);
    if (auto camera = st.source->camera_model()) env.camera = std::move(camera);
    if (config.filter) st.filter = st.make<Filter>(*config.filter, env);
    if (config.solver) st.solver = st.make<Solver>(*config.solver, env);
    if (config.detector) st.detector = st.make<Detector>(*config.detector, env);
  } catch (...) {
    st.close_quietly();
    st.shared->end_run();
    throw;
  }

  const bool live = st.source->is_live();
  const std::size_t capacity = std::max<std::size_t>(1, options.queue_capacity);
  const auto start = Clock::now();
  Progress progress(live ? nullptr : options.progress, st.source->frame_count());

  // The chain, in order; queue i connects work i and work i + 1.
  // Map-guided tracking: the poses flow back to a detector that uses the prediction.
  const bool uses_prediction =
      st.detector && (config.detector->library->needs() & kUsesPrediction) && st.detector->wants_prediction();
  std::unique_ptr<PredictionFeed> feed;
  if (uses_prediction && st.solver) {
    std::unique_ptr<MarkerPredictor> predictor;
    if (env.camera && env.map) predictor = std::make_unique<MarkerPredictor>(env.camera, env.map, env.body_from_camera);
    feed = std::make_unique<PredictionFeed>(live, std::move(predictor));
  }

  std::vector<std::unique_ptr<StageWork>> works;
  works.push_back(std::make_unique<SourceWork>(config.source, *st.source));
  if (st.detector)
    works.push_back(std::make_unique<DetectorWork>(*config.detector, *st.detector, uses_prediction, feed.get()));
  if (st.solver)
    works.push_back(std::make_unique<SolverWork>(*config.solver, *st.solver, st.filter != nullptr, feed.get()));
  if (st.filter) works.push_back(std::make_unique<FilterWork>(*config.filter, *st.filter, feed.get(), live));
  auto sinks_work = std::make_unique<SinksWork>(config.sinks, st.sinks, progress, start);
  SinksWork* sinks = sinks_work.get();
  works.push_back(std::move(sinks_work));

  std::vector<std::unique_ptr<Queue>> queues;
  for (std::size_t i = 0; i + 1 < works.size(); ++i)
    queues.push_back(std::make_unique<Queue>(i == 0 && live ? 1 : capacity, i == 0 && live));

  RunControl control(options.stop);
  // An error or a stop wakes whatever may wait on a stage that is gone: a live source blocked
  // in next(), a source waiting for feedback through a shared object.
  control.set_on_ending([&] {
    st.source->interrupt();
    st.shared->end_run();
    if (feed) feed->end();
  });
  std::atomic<bool> interrupted{false};

  const double cpu_at_start = process_cpu_s();
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < works.size(); ++i) {
    Queue* in = i == 0 ? nullptr : queues[i - 1].get();
    Queue* out = i + 1 < works.size() ? queues[i].get() : nullptr;
    threads.emplace_back([&, i, in, out] {
      run_stage_loop(*works[i], in, out, control, &interrupted);
      // The source is done: whatever waits on the run's shared objects may stop waiting.
      if (i == 0) st.shared->end_run();
    });
  }

  // A stop request from a signal handler cannot call interrupt() itself: poll it here.
  std::atomic<bool> finished{false};
  std::thread stop_watch([&] {
    while (!finished.load()) {
      if (control.stop_requested()) {
        control.end();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  for (auto& t : threads) t.join();
  const double cpu_used = process_cpu_s() - cpu_at_start;
  finished = true;
  stop_watch.join();
  progress.finish();

  RunStats stats;
  stats.frames = sinks->counters.frames;
  stats.detections = sinks->counters.detections;
  stats.valid_poses = sinks->counters.valid;
  stats.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  stats.fps = stats.wall_s > 0 ? stats.frames / stats.wall_s : 0;
  stats.interrupted = interrupted;
  stats.cpu_s = cpu_used;
  stats.cpu_ms_per_frame = stats.frames > 0 ? 1000.0 * cpu_used / stats.frames : 0;
  stats.dropped = queues.empty() ? 0 : queues[0]->dropped();
  {
    StageStats l = sinks->counters.latencies.stats("", "");
    stats.latency_median_ms = l.median_ms;
    stats.latency_p95_ms = l.p95_ms;
  }
  for (std::size_t i = 0; i + 1 < works.size(); ++i) stats.stages.push_back(works[i]->timings.stats(works[i]->stage(), works[i]->plugin()));
  stats.stages.front().dropped = stats.dropped;
  for (std::size_t i = 0; i < st.sinks.size(); ++i)
    stats.stages.push_back(sinks->per_sink[i].stats(config.sinks[i].key_path, config.sinks[i].plugin));

  // ---- close: every stage, even after an error, so every sink is flushed ----
  auto close_one = [&](Stage* s, const StageConfig& c) {
    try {
      s->close();
    } catch (...) {
      control.set_error(describe_current_exception(c.key_path, c.plugin) + " (while closing)");
    }
  };
  close_one(st.source.get(), config.source);
  if (st.detector) close_one(st.detector.get(), *config.detector);
  if (st.solver) close_one(st.solver.get(), *config.solver);
  if (st.filter) close_one(st.filter.get(), *config.filter);
  stats.error = control.error();
  for (std::size_t i = 0; i < st.sinks.size(); ++i) {
    try {
      st.sinks[i]->on_run_end(stats);
    } catch (...) {
      control.set_error(describe_current_exception(config.sinks[i].key_path, config.sinks[i].plugin));
    }
    close_one(st.sinks[i].get(), config.sinks[i]);
  }
  stats.error = control.error();
  return stats;
}

}  // namespace yolotag
