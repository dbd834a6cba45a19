#pragma once
// The one loop every stage thread runs (take, call, push), and the per-kind work it calls.
//
//   source:  [stop?] -> produce(out) ... until end of input / stop / error / out closed
//   others:  in.pop() -> process(item, out) ... until in is drained / error / out closed,
//            then finish(out) (a non-causal filter flushes here) unless out is closed
//   always, on every way out: close `in` (upstream unblocks and stops) and close `out`
//            (downstream drains what it has and ends)
//
// An error ends the stage's loop, records the first message of the run (prefixed with the
// stage's key path and plugin name), and asks the run to end (RunControl::fail): the source is
// interrupted and the shared objects are told, so that nothing waits for a stage that stopped.

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bounded_queue.hpp"
#include "yolotag/frame_result.hpp"
#include "yolotag/run_stats.hpp"

namespace yolotag::detail {

using Clock = std::chrono::steady_clock;

struct Item {
  FrameResult result;
  Clock::time_point produced;  // latency origin: Frame::received, else the source's output
};
using ItemPtr = std::unique_ptr<Item>;
using Queue = BoundedQueue<ItemPtr>;

// Durations of one stage's calls, and the CPU time its thread spent in them. Every duration is
// kept up to kKept calls (exact median and p95); beyond, a uniform sample of kKept of them
// (reservoir sampling), so that a long flight's memory stays bounded (keeping all grew the runner
// by ~28 bytes a frame: 2.8 MB per 100,000 frames). The count, mean, max and CPU stay exact.
struct Timings {
  static constexpr std::size_t kKept = std::size_t{1} << 16;
  std::vector<float> ms;
  std::uint64_t count = 0;
  double sum = 0, max = 0;
  double cpu_s = 0;
  std::uint64_t rng = 0x9E3779B97F4A7C15ull;  // fixed seed: the same run gives the same figures
  void add(double v, double cpu = 0);
  StageStats stats(std::string stage, std::string plugin) const;
};

double ms_since(Clock::time_point t0);
// CPU time of the calling thread so far, seconds.
double thread_cpu_s();

// One stage call, timed in wall-clock and in the thread's CPU time.
struct CallTimer {
  Clock::time_point t0 = Clock::now();
  double cpu0 = thread_cpu_s();
  void stop(Timings& t) const { t.add(ms_since(t0), thread_cpu_s() - cpu0); }
};

// A stage's downstream side. After push() returned false, downstream has stopped: stop too.
class Output {
 public:
  explicit Output(Queue* queue) : queue_(queue) {}
  bool push(ItemPtr item) {
    if (queue_ == nullptr || closed_) return false;
    if (!queue_->push(std::move(item))) closed_ = true;
    return !closed_;
  }
  bool closed() const { return closed_; }

 private:
  Queue* queue_;
  bool closed_ = false;
};

// A failure already described for the user: stage, plugin and message.
struct StageFailure {
  std::string message;
};
// "sinks.0 (csv): write to out.csv failed"; the current exception, described.
std::string describe_current_exception(const std::string& stage, const std::string& plugin);

// The run-wide state the loops share.
class RunControl {
 public:
  explicit RunControl(const std::atomic<bool>* stop) : stop_(stop) {}
  // Called once, from whichever thread first asks the run to end (error or stop).
  void set_on_ending(std::function<void()> on_ending) { on_ending_ = std::move(on_ending); }
  void fail(const std::string& message);
  bool stop_requested() const { return stop_ != nullptr && stop_->load(); }
  void end();  // error or stop: interrupt the source, tell the shared objects (once)
  std::string error() const;
  void set_error(const std::string& message);  // keeps the first

 private:
  const std::atomic<bool>* stop_;
  std::function<void()> on_ending_;
  std::once_flag ended_;
  mutable std::mutex mutex_;
  std::string error_;
};

// What one stage does per item; the loop around it is run_stage_loop's.
class StageWork {
 public:
  StageWork(std::string stage, std::string plugin) : stage_(std::move(stage)), plugin_(std::move(plugin)) {}
  virtual ~StageWork();
  const std::string& stage() const { return stage_; }
  const std::string& plugin() const { return plugin_; }

  // Sources: produce the next item; false at the end of input.
  virtual bool produce(Output& /*out*/) { return false; }
  // Other stages: one item in, zero or more out.
  virtual void process(ItemPtr item, Output& out) = 0;
  // After the last input, unless downstream has stopped.
  virtual void finish(Output& /*out*/) {}

  Timings timings;

 private:
  std::string stage_, plugin_;
};

// Runs `work` until its input ends or anything fails; see the diagram above. `in` is null for
// the source, `out` null for the last stage. Sets `*interrupted` when a stop request ended it.
void run_stage_loop(StageWork& work, Queue* in, Queue* out, RunControl& control, std::atomic<bool>* interrupted);

}  // namespace yolotag::detail
