// Shared objects and the feedback channel: a sink closes a loop back to the source, the run
// stays deterministic whatever the threads' timing, and a loop whose sink fails or is stopped
// never leaves the source waiting.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "test_util.hpp"
#include "yolotag/feedback_channel.hpp"
#include "yolotag/make_stage.hpp"
#include "yolotag/runner.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

PipelineConfig config(const std::string& yaml, const std::vector<Override>& overrides = {}) {
  return load_pipeline_text(yaml, "test.yaml", test::config_dir(), overrides, test::shared_registry());
}

std::vector<double> gt_x_column(const fs::path& csv) {
  std::vector<double> xs;
  const auto rows = test::lines_of(test::read_file(csv));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream in(rows[i]);
    for (std::string cell; std::getline(in, cell, ',');) f.push_back(cell);
    xs.push_back(std::stod(f.at(13)));  // gt_x
  }
  return xs;
}

TEST(FeedbackLoop, ASourceWaitingForTheSinksValueOfFrameNMinusKIsDeterministic) {
  const fs::path dir = test::fresh_dir("feedback_loop");
  constexpr int kDelay = 3, kFrames = 300;
  std::string outputs[2];
  for (int run = 0; run < 2; ++run) {
    const fs::path csv = dir / ("p" + std::to_string(run) + ".csv");
    const std::string yaml = "source: {plugin: test_source, count: " + std::to_string(kFrames) +
                             ", feedback: loop, feedback_delay: " + std::to_string(kDelay) + "}\n"
                             "sinks: [{plugin: csv, path: " + csv.string() + "},"
                             " {plugin: test_feedback_sink, channel: loop, jitter_ms: 0.3}]\n";
    const RunStats stats = run_pipeline(config(yaml), RunOptions{});
    ASSERT_EQ(stats.error, "");
    ASSERT_EQ(stats.frames, std::uint64_t(kFrames));
    outputs[run] = test::read_file(csv);
    // Frame n's x is what the sink computed from frame n - k: x_n = 0.5 x_{n-k} + 1.
    const std::vector<double> x = gt_x_column(csv);
    ASSERT_EQ(x.size(), std::size_t(kFrames));
    for (int n = 0; n < kDelay; ++n) EXPECT_NEAR(x[n], 0.01 * n, 1e-6);
    for (int n = kDelay; n < kFrames; ++n) EXPECT_NEAR(x[n], 0.5 * x[n - kDelay] + 1.0, 2e-6) << "frame " << n;
  }
  EXPECT_EQ(outputs[0], outputs[1]) << "two runs of a closed loop must be byte-identical";
}

TEST(FeedbackLoop, AFailingSinkWakesTheWaitingSource) {
  const fs::path dir = test::fresh_dir("feedback_fail");
  const std::string yaml = "source: {plugin: test_source, count: 100000000, feedback: loop, feedback_delay: 2}\n"
                           "sinks: [{plugin: test_feedback_sink, channel: loop},"
                           " {plugin: test_null_sink, fail_at: 20},"
                           " {plugin: csv, path: " + (dir / "p.csv").string() + "}]\n";
  const PipelineConfig pipeline = config(yaml);
  const auto t0 = Clock::now();
  const RunStats stats = run_pipeline(pipeline, RunOptions{});
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  EXPECT_EQ(stats.error.rfind("sinks.1 (test_null_sink): ", 0), 0u) << stats.error;
  EXPECT_EQ(test::lines_of(test::read_file(dir / "p.csv")).size(), 21u) << "frames 0..19 and the header";
}

TEST(FeedbackLoop, AStopRequestWakesTheWaitingSource) {
  const fs::path dir = test::fresh_dir("feedback_stop");
  // The feedback sink is missing: the source waits for frame 0's value forever, unless the
  // stop request's run-ending notice wakes it.
  const std::string yaml = "source: {plugin: test_source, count: 100, feedback: loop}\n"
                           "sinks: [{plugin: csv, path: " + (dir / "p.csv").string() + "}]\n";
  const PipelineConfig pipeline = config(yaml);
  std::atomic<bool> stop{false};
  RunOptions options;
  options.stop = &stop;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  const auto t0 = Clock::now();
  const RunStats stats = run_pipeline(pipeline, options);
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  EXPECT_EQ(stats.error, "");
  EXPECT_TRUE(stats.interrupted);
  EXPECT_LE(stats.frames, 1u) << "frame 0 needs no feedback; frame 1 waits for frame 0's value";
}

struct Counter : SharedObject {
  int value = 0;
  bool ended = false;
  void on_run_ending() override { ended = true; }
};
struct Other : SharedObject {};

TEST(SharedObjects, OneObjectPerNameWrongTypeIsAConfigErrorAndEndRunNotifiesOnce) {
  auto store = std::make_shared<SharedObjectStore>();
  SharedObjects* a = store->view_for("sinks.0", nullptr);
  SharedObjects* b = store->view_for("source", nullptr);
  int made = 0;
  auto make = [&] {
    ++made;
    return std::make_unique<Counter>();
  };
  auto first = a->get_or_create<Counter>("link", make);
  auto second = b->get_or_create<Counter>("link", make);
  EXPECT_EQ(first.get(), second.get());
  EXPECT_EQ(made, 1);
  EXPECT_EQ(b->find<Counter>("nothing"), nullptr);
  try {
    b->get_or_create<Other>("link", [] { return std::make_unique<Other>(); });
    FAIL() << "a name holding another type must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("shared object 'link'"), std::string::npos) << e.what();
    EXPECT_EQ(e.issues().at(0).key_path, "source");
  }
  store->end_run();
  EXPECT_TRUE(first->ended);
  // An object made after the run ended learns it at once.
  auto late = a->get_or_create<Counter>("late", make);
  EXPECT_TRUE(late->ended);
  // The store's references go with it; the stages' keep the objects alive.
  store.reset();
  EXPECT_EQ(first->value, 0);
  EXPECT_EQ(first.use_count(), 2);
}

TEST(FeedbackChannel, WaitReturnsThePublishedValueOrNulloptOnceTheRunEnds) {
  FeedbackChannel<int> channel;
  std::thread publisher([&] {
    for (int i = 0; i < 5; ++i) channel.publish(std::uint64_t(i), 10 * i);
  });
  EXPECT_EQ(channel.wait_for(4), 40);
  publisher.join();
  EXPECT_EQ(channel.latest(), 40);
  std::thread ender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    channel.on_run_ending();
  });
  EXPECT_EQ(channel.wait_for(99), std::nullopt);
  ender.join();
}

}  // namespace
