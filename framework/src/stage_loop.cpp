#include "stage_loop.hpp"

#include <algorithm>
#include <ctime>

#include "yolotag/errors.hpp"

namespace yolotag::detail {

StageWork::~StageWork() = default;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void Timings::add(double v, double cpu) {
  cpu_s += cpu;
  ++count;
  sum += v;
  max = std::max(max, v);
  if (ms.size() < kKept) {
    ms.push_back(static_cast<float>(v));
    return;
  }
  // Reservoir sampling (Algorithm R): the call replaces a kept one with probability kKept/count.
  rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;  // xorshift64
  const std::uint64_t j = rng % count;
  if (j < kKept) ms[j] = static_cast<float>(v);
}

StageStats Timings::stats(std::string stage, std::string plugin) const {
  StageStats s;
  s.stage = std::move(stage);
  s.plugin = std::move(plugin);
  s.items = count;
  s.cpu_s = cpu_s;
  if (ms.empty()) return s;
  s.cpu_ms_per_item = 1000.0 * cpu_s / static_cast<double>(count);
  std::vector<float> sorted = ms;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double p) { return double(sorted[std::min(sorted.size() - 1, std::size_t(p * (sorted.size() - 1) + 0.5))]); };
  s.median_ms = pct(0.5);
  s.p95_ms = pct(0.95);
  if (count <= kKept) {  // every call kept: the figures as before, from the floats
    s.max_ms = sorted.back();
    double total = 0;
    for (float v : sorted) total += v;
    s.mean_ms = total / sorted.size();
  } else {
    s.max_ms = max;
    s.mean_ms = sum / static_cast<double>(count);
  }
  return s;
}

std::string describe_current_exception(const std::string& stage, const std::string& plugin) {
  const std::string prefix = stage + " (" + plugin + "): ";
  try {
    throw;
  } catch (const StageFailure& f) {
    return f.message;
  } catch (const StageError& e) {
    // A plugin may name another stage than the one it runs in (it rarely knows its key path).
    std::string message = e.message().empty() ? std::string("failed without saying why") : e.message();
    if (!e.stage().empty() && e.stage() != stage) message = e.stage() + ": " + message;
    return prefix + message;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    return prefix + (what.empty() ? std::string("failed without saying why") : what);
  } catch (...) {
    return prefix + "failed with an exception that is not a std::exception";
  }
}

void RunControl::set_error(const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = message;
}

std::string RunControl::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

void RunControl::fail(const std::string& message) {
  set_error(message);
  end();
}

void RunControl::end() {
  std::call_once(ended_, [&] {
    if (on_ending_) on_ending_();
  });
}

void run_stage_loop(StageWork& work, Queue* in, Queue* out, RunControl& control, std::atomic<bool>* interrupted) {
  Output output(out);
  try {
    if (in == nullptr) {
      while (true) {
        if (control.stop_requested()) {
          if (interrupted) *interrupted = true;
          break;
        }
        if (!work.produce(output) || output.closed()) break;
      }
    } else {
      while (auto item = in->pop()) {
        work.process(std::move(*item), output);
        if (output.closed()) break;
      }
    }
    if (in != nullptr && !output.closed()) work.finish(output);
    // A source woken by a stop request ends its input rather than seeing the request itself.
    if (in == nullptr && interrupted && control.stop_requested()) *interrupted = true;
  } catch (...) {
    control.fail(describe_current_exception(work.stage(), work.plugin()));
  }
  if (in != nullptr) in->close();
  if (out != nullptr) out->close();
}

}  // namespace yolotag::detail
