// The stage loop's promise: whichever stage fails, whichever way, the run ends at once with the
// stage and plugin named, and every frame before the failure is in the sinks that still work.
// The source produces far more frames than the test waits for, and the queues are small, so a
// loop that does not unblock its upstream hangs here (and the one-second bound catches it).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "test_util.hpp"
#include "yolotag/runner.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kFailAt = 50;

PipelineConfig config(const std::string& yaml, const std::vector<Override>& overrides = {}) {
  return load_pipeline_text(yaml, "test.yaml", test::config_dir(), overrides, test::shared_registry());
}

struct Case {
  const char* stage;      // key path of the stage that fails
  const char* plugin;
  const char* fail_with;  // how it fails
  bool hold;              // the filter holds everything until flush (non-causal)
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  std::string s = std::string(info.param.stage) + "_" + info.param.fail_with + (info.param.hold ? "_hold" : "");
  for (char& c : s)
    if (c == '.') c = '_';
  return s;
}

class StageFailure : public testing::TestWithParam<Case> {};

TEST_P(StageFailure, EndsWithinASecondNamesTheStageAndKeepsEveryEarlierFrame) {
  const Case& c = GetParam();
  const fs::path dir = test::fresh_dir(std::string("stage_failure_") + case_name({c, 0}));
  const std::string csv = (dir / "poses.csv").string();
  const std::string yaml =
      "map: lab_wall_map.yaml\n"
      // A holding filter passes nothing on before the end of input: then the input must end.
      "source: {plugin: test_source, count: " + std::string(c.hold ? "400" : "100000000") + "}\n"
      "detector: {plugin: test_detector}\n"
      "solver: {plugin: test_solver}\n"
      "filter: {plugin: test_hold_filter, hold: " + std::string(c.hold ? "true" : "false") + "}\n"
      "sinks: [{plugin: csv, path: " + csv + "}, {plugin: test_null_sink}]\n";
  std::vector<Override> overrides = {Override::parse(std::string(c.stage) + ".fail_at=" + std::to_string(kFailAt))};
  if (std::string(c.stage) != "source") overrides.push_back(Override::parse(std::string(c.stage) + ".fail_with=" + c.fail_with));
  RunOptions options;
  options.queue_capacity = 2;

  const PipelineConfig pipeline = config(yaml, overrides);
  const auto t0 = Clock::now();
  const RunStats stats = run_pipeline(pipeline, options);
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  EXPECT_LT(seconds, 1.0) << "the run must end promptly after a stage fails";
  const std::string prefix = std::string(c.stage) + " (" + c.plugin + "): ";
  EXPECT_EQ(stats.error.rfind(prefix, 0), 0u) << stats.error;
  if (std::string(c.fail_with) == "empty_stage_error")
    EXPECT_EQ(stats.error, prefix + "failed without saying why");
  else if (std::string(c.fail_with) == "int")
    EXPECT_NE(stats.error.find("not a std::exception"), std::string::npos) << stats.error;
  else if (std::string(c.stage) == "source")
    EXPECT_NE(stats.error.find("simulated damage at frame 50"), std::string::npos) << stats.error;
  else
    EXPECT_NE(stats.error.find("injected failure at frame 50"), std::string::npos) << stats.error;

  // Frames 0..49 reached the csv sink, in order and whole. A failing test_null_sink (sinks.1)
  // comes after the csv sink, so frame 50 is in the csv too.
  const auto rows = test::lines_of(test::read_file(csv));
  const std::size_t expected = std::string(c.stage) == "sinks.1" ? kFailAt + 1 : kFailAt;
  const bool held_frames_are_lost = c.hold && std::string(c.stage) == "filter";
  ASSERT_EQ(rows.size(), (held_frames_are_lost ? 0 : expected) + 1) << "header plus one row per frame";
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].substr(0, rows[i].find(',')), std::to_string(i - 1));
    EXPECT_EQ(test::field_count(rows[i]), 17u) << rows[i];
  }
}

INSTANTIATE_TEST_SUITE_P(
    EveryStageEveryWay, StageFailure,
    testing::Values(Case{"source", "test_source", "stage_error", false},
                    Case{"detector", "test_detector", "stage_error", false},
                    Case{"detector", "test_detector", "std_exception", false},
                    Case{"detector", "test_detector", "int", false},
                    Case{"solver", "test_solver", "stage_error", false},
                    Case{"solver", "test_solver", "empty_stage_error", false},
                    Case{"filter", "test_hold_filter", "std_exception", false},
                    Case{"filter", "test_hold_filter", "stage_error", true},
                    Case{"sinks.1", "test_null_sink", "stage_error", false},
                    Case{"sinks.1", "test_null_sink", "empty_stage_error", false},
                    Case{"sinks.1", "test_null_sink", "std_exception", true},
                    Case{"sinks.1", "test_null_sink", "int", false}),
    case_name);

TEST(StageFailure, ALiveSourceBlockedInNextIsWokenWhenASinkFails) {
  const fs::path dir = test::fresh_dir("stage_failure_live");
  // After 60 frames the live source blocks until interrupt(): only the runtime can wake it.
  // The sink is slower than the source, so the live queue drops frames (keeps the newest), as
  // it may under a sanitizer on a loaded machine: an earlier frame may never reach the sink, but
  // the last one (59) always does, so the sink fails there.
  const std::string yaml = "source: {plugin: test_source, count: 60, live: true, sleep_ms: 1, block_at_end: true}\n"
                           "sinks: [{plugin: csv, path: " + (dir / "p.csv").string() + "},"
                           " {plugin: test_null_sink, fail_at: 59, sleep_ms: 3}]\n";
  const PipelineConfig pipeline = config(yaml);
  const auto t0 = Clock::now();
  const RunStats stats = run_pipeline(pipeline, RunOptions{});
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.5);
  EXPECT_EQ(stats.error.rfind("sinks.1 (test_null_sink): ", 0), 0u) << stats.error;
  EXPECT_GT(stats.dropped, 0u) << "the case under test: frames dropped before the failing one";
}

TEST(StageFailure, ACsvSinkOnAFullDiskEndsTheRunAndSaysWhichSinkAndFile) {
  const fs::path dir = test::fresh_dir("stage_failure_full_disk");
  const std::string yaml = "source: {plugin: test_source, count: 100000000}\n"
                           "sinks: [{plugin: csv, path: /dev/full}, {plugin: csv, path: " + (dir / "ok.csv").string() + "}]\n";
  const PipelineConfig pipeline = config(yaml);
  const auto t0 = Clock::now();
  const RunStats stats = run_pipeline(pipeline, RunOptions{});
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 1.0);
  EXPECT_EQ(stats.error.rfind("sinks.0 (csv): ", 0), 0u) << stats.error;
  EXPECT_NE(stats.error.find("/dev/full"), std::string::npos) << stats.error;
  // The other sink has every frame written before the failure, each row whole. The csv sink
  // writes once per frame, so /dev/full fails on the first frame: the other has its header.
  const auto rows = test::lines_of(test::read_file(dir / "ok.csv"));
  ASSERT_GE(rows.size(), 1u);
  EXPECT_EQ(rows.size() - 1, stats.frames);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(test::field_count(rows[i]), 17u);
}

}  // namespace
