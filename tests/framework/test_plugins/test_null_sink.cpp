// Test sink that only counts (for the runner-overhead benchmark, so file I/O does not hide the
// runtime's own cost) and fails on request (for the runner's failure tests).
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

#include "injected_failure.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/sink.hpp"

namespace {
using namespace yolotag;

class NullSink final : public Sink {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    test::InjectedFailure::declare(s);
    s.add_double("sleep_ms", 0.0).range(0, 10000).describe("simulated work per frame");
    s.add_string("say_at_close", "").describe("a line written to std::cerr at close, as a stage's summary");
    return s;
  }
  void configure(const Params& p, const StageContext&) override {
    failure_.configure(p);
    sleep_ms_ = p.get_double("sleep_ms");
    say_at_close_ = p.get_string("say_at_close");
  }
  void close() override {
    if (!say_at_close_.empty()) std::cerr << say_at_close_ << "\n";
  }
  void write(const FrameResult& r) override {
    failure_.check(std::int64_t(r.index), "test sink");
    if (sleep_ms_ > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleep_ms_));
    last_ = r.index;
  }

 private:
  std::uint64_t last_ = 0;
  double sleep_ms_ = 0;
  std::string say_at_close_;
  test::InjectedFailure failure_;
};
}  // namespace

YOLOTAG_PLUGIN(NullSink, "test_null_sink", yolotag::PluginKind::kSink, "0.1.0",
               "Discards results", yolotag::kNeedsNothing)
