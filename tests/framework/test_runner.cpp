#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <cmath>
#include <thread>

#include "stage_loop.hpp"
#include "test_util.hpp"
#include "yolotag/pose_rules.hpp"
#include "yolotag/runner.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {
const PluginRegistry& registry() { return test::shared_registry(); }
PipelineConfig config(const std::string& yaml, const std::vector<Override>& overrides = {}) {
  return load_pipeline_text(yaml, "test.yaml", test::config_dir(), overrides, registry());
}
const char* kChain =
    "map: lab_wall_map.yaml\n"
    "source: {plugin: test_source, count: 500}\n"
    "detector: {plugin: test_detector}\n"
    "solver: {plugin: test_solver, invalid_every: 7}\n"
    "filter: {plugin: test_hold_filter}\n"
    "sinks: [{plugin: csv, path: PLACEHOLDER, detections_path: PLACEHOLDER}]\n";

void expect_whole_rows(const std::string& csv, std::size_t fields) {
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n') << "last row cut";
  for (const auto& line : test::lines_of(csv)) EXPECT_EQ(test::field_count(line), fields) << line;
}
}  // namespace

TEST(Runner, OfflineRunsAreByteIdenticalAndKeepFrameOrderThroughANonCausalFilter) {
  const fs::path dir = test::fresh_dir("runner_determinism");
  std::string outputs[2];
  for (int run = 0; run < 2; ++run) {
    const std::string csv = (dir / ("poses" + std::to_string(run) + ".csv")).string();
    const std::string det = (dir / ("det" + std::to_string(run) + ".csv")).string();
    RunStats stats = run_pipeline(config(kChain, {Override::parse("sinks.0.path=" + csv),
                                                  Override::parse("sinks.0.detections_path=" + det)}),
                                  RunOptions{});
    EXPECT_EQ(stats.error, "");
    EXPECT_EQ(stats.frames, 500u);
    EXPECT_EQ(stats.valid_poses, 500u - 72u);  // every 7th of 0..499 has no pose
    outputs[run] = test::read_file(csv) + test::read_file(det);
  }
  EXPECT_EQ(outputs[0], outputs[1]);
  const auto rows = test::lines_of(test::read_file(dir / "poses0.csv"));
  ASSERT_EQ(rows.size(), 501u);
  EXPECT_EQ(rows[0], "frame,t,valid,x,y,z,yaw,qw,qx,qy,qz,markers,reproj_px,gt_x,gt_y,gt_z,gt_yaw");
  EXPECT_EQ(rows[1].substr(0, 11), "0,0.000000,");  // frame 0 is an invalid one
  EXPECT_EQ(rows[2], "1,0.033333,1,0.033333,3.000000,1.000000,0.000000,1.000000000,0.000000000,0.000000000,"
                     "0.000000000,1,0.2500,0.010000,1.000000,0.950000,0.000000");
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i].substr(0, rows[i].find(',')), std::to_string(i - 1));
  expect_whole_rows(test::read_file(dir / "poses0.csv"), 17);
}

TEST(Runner, AFailingSourceKeepsEverythingProducedBeforeIt) {
  const fs::path dir = test::fresh_dir("runner_fail");
  const std::string csv = (dir / "poses.csv").string();
  RunStats stats = run_pipeline(config(kChain, {Override::parse("source.fail_at=50"), Override::parse("sinks.0.path=" + csv),
                                                Override::parse("sinks.0.detections_path=" + (dir / "d.csv").string())}),
                                RunOptions{});
  EXPECT_NE(stats.error.find("simulated damage at frame 50"), std::string::npos) << stats.error;
  EXPECT_EQ(stats.frames, 50u);
  const std::string text = test::read_file(csv);
  EXPECT_EQ(test::lines_of(text).size(), 51u);
  expect_whole_rows(text, 17);
}

TEST(Runner, StopRequestEndsCleanlyWithWholeRows) {
  const fs::path dir = test::fresh_dir("runner_stop");
  const std::string csv = (dir / "poses.csv").string();
  std::atomic<bool> stop{false};
  RunOptions options;
  options.stop = &stop;
  const fs::path ready = dir / "ready";
  std::thread stopper([&] {
    while (!fs::exists(ready)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    stop = true;
  });
  RunStats stats = run_pipeline(
      config("source: {plugin: test_source, count: 100000, sleep_ms: 0.5, ready_after: 50, ready_file: " +
             ready.string() + "}\nsinks: [{plugin: csv, path: " + csv + "}]\n"),
      options);
  stopper.join();
  EXPECT_TRUE(stats.interrupted);
  EXPECT_EQ(stats.error, "");
  EXPECT_GE(stats.frames, 50u);
  EXPECT_LT(stats.frames, 100000u);
  const std::string text = test::read_file(csv);
  EXPECT_EQ(test::lines_of(text).size(), stats.frames + 1);
  expect_whole_rows(text, 17);
}

TEST(Runner, LiveSourceKeepsTheNewestFrameAndCountsDrops) {
  const fs::path dir = test::fresh_dir("runner_live");
  const std::string csv = (dir / "poses.csv").string();
  RunStats stats = run_pipeline(config("source: {plugin: test_source, count: 200, live: true, sleep_ms: 1}\n"
                                       "detector: {plugin: test_detector, sleep_ms: 6}\n"
                                       "sinks: [{plugin: csv, path: " + csv + "}]\n"),
                                RunOptions{});
  EXPECT_EQ(stats.error, "");
  EXPECT_GT(stats.dropped, 20u) << "the detector is 6x slower than the source";
  EXPECT_EQ(stats.frames + stats.dropped, 200u) << "every frame is either processed or counted as dropped";
  // Frames that got through keep increasing indices: nothing is reordered.
  const auto rows = test::lines_of(test::read_file(csv));
  ASSERT_EQ(rows.size(), stats.frames + 1);
  double last_t = -1;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double t = std::stod(rows[i].substr(rows[i].find(',') + 1));
    EXPECT_GT(t, last_t);
    last_t = t;
  }
}

TEST(Runner, StatsGiveEachStagesThreadCpuTime) {
  const fs::path dir = test::fresh_dir("runner_stage_cpu");
  // The detector burns 2 ms of its thread's CPU per frame; the sink sleeps 2 ms (no CPU).
  RunStats stats = run_pipeline(config(kChain, {Override::parse("source.count=100"),
                                                Override::parse("sinks.0.path=" + (dir / "p.csv").string()),
                                                Override::parse("sinks.0.detections_path=" + (dir / "d.csv").string()),
                                                Override::parse("detector.busy_ms=2")}),
                                RunOptions{});
  EXPECT_EQ(stats.error, "");
  ASSERT_EQ(stats.stages.size(), 5u);
  const StageStats& det = stats.stages[1];
  EXPECT_EQ(det.stage, "detector");
  EXPECT_GE(det.cpu_ms_per_item, 2.0);
  EXPECT_LT(det.cpu_ms_per_item, 4.0);
  EXPECT_NEAR(det.cpu_s, det.cpu_ms_per_item * det.items / 1000.0, 1e-9);
  double sum = 0;
  for (const auto& s : stats.stages) sum += s.cpu_s;
  EXPECT_LE(sum, stats.cpu_s + 1e-3) << "the stages' threads are part of the process";
  EXPECT_LT(stats.stages[0].cpu_ms_per_item, 1.0) << "the test source does next to nothing";
  const std::string json = stats.to_json();
  EXPECT_NE(json.find("\"cpu_ms_per_item\": "), std::string::npos) << json;
  EXPECT_NE(stats.to_table().find("ms in the stages' threads"), std::string::npos) << stats.to_table();
}

TEST(Runner, StatsNameEveryStageWithLatencies) {
  const fs::path dir = test::fresh_dir("runner_stats");
  RunStats stats = run_pipeline(config(kChain, {Override::parse("sinks.0.path=" + (dir / "p.csv").string()),
                                                Override::parse("sinks.0.detections_path=" + (dir / "d.csv").string()),
                                                Override::parse("detector.sleep_ms=1")}),
                                RunOptions{});
  ASSERT_EQ(stats.stages.size(), 5u);
  EXPECT_EQ(stats.stages[0].stage, "source");
  EXPECT_EQ(stats.stages[1].stage, "detector");
  EXPECT_EQ(stats.stages[1].items, 500u);
  EXPECT_GE(stats.stages[1].median_ms, 1.0);
  EXPECT_GE(stats.stages[1].p95_ms, stats.stages[1].median_ms);
  EXPECT_EQ(stats.stages[4].stage, "sinks.0");
  EXPECT_GT(stats.fps, 0);
  const std::string json = stats.to_json();
  EXPECT_NE(json.find("\"frames\": 500"), std::string::npos) << json;
  EXPECT_NE(json.find("\"detector\": {\"plugin\": \"test_detector\""), std::string::npos) << json;
}

TEST(Runner, StopWakesALiveSourceBlockedInNext) {
  const fs::path dir = test::fresh_dir("runner_interrupt");
  const fs::path ready = dir / "ready";
  std::atomic<bool> stop{false};
  RunOptions options;
  options.stop = &stop;
  std::thread stopper([&] {
    while (!fs::exists(ready)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    stop = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  // After 20 frames the source blocks forever unless interrupt() wakes it.
  RunStats stats = run_pipeline(config("source: {plugin: test_source, count: 20, live: true, block_at_end: true, "
                                       "ready_after: 20, ready_file: " + ready.string() + "}\n"
                                       "sinks: [{plugin: csv, path: " + (dir / "p.csv").string() + "}]\n"),
                                options);
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_EQ(stats.error, "");
  EXPECT_GE(stats.frames + stats.dropped, 20u);
}

TEST(Runner, ASourcesOwnCalibrationReplacesThePipelinesForLaterStages) {
  const fs::path dir = test::fresh_dir("runner_own_camera");
  const std::string det = (dir / "d.csv").string();
  const std::string base = "camera: {calibration: bebop2_camera.yaml}\n"
                           "detector: {plugin: test_detector, confidence_is_camera_width: true}\n"
                           "sinks: [{plugin: csv, path: " + (dir / "p.csv").string() + ", detections_path: " + det + "}]\n";
  run_pipeline(config(base + "source: {plugin: test_source, count: 1}\n"), RunOptions{});
  EXPECT_NE(test::read_file(det).find(",0.8560,"), std::string::npos) << "pipeline camera: 856 px wide";
  run_pipeline(config(base + "source: {plugin: test_source, count: 1, own_camera_width: 640}\n"), RunOptions{});
  EXPECT_NE(test::read_file(det).find(",0.6400,"), std::string::npos) << "the source's camera: 640 px wide";
}

// ---- map-guided tracking: the poses flow back to a detector that uses the prediction ----

namespace {
const char* kTrackingChain =
    "camera: {calibration: bebop2_camera.yaml}\n"
    "map: lab_wall_map.yaml\n"
    "source: {plugin: test_source, count: 60, fps: 100}\n"
    "detector: {plugin: test_tracking_detector}\n"
    "solver: {plugin: test_solver, sleep_ms: 3}\n"
    "filter: {plugin: test_hold_filter}\n"
    "sinks: [{plugin: csv, path: PLACEHOLDER, detections_path: PLACEHOLDER}]\n";
}  // namespace

TEST(Runner, ATrackingDetectorGetsThePredictionFromThePreviousFramesPoseInLockstep) {
  // The solver is slow (3 ms) and the filter holds its estimates (non-causal): without the
  // lockstep the detector would run ahead and predict from older poses (ages of 20, 30 ms...).
  const fs::path dir = test::fresh_dir("runner_tracking");
  const std::string det = (dir / "det.csv").string();
  RunStats stats = run_pipeline(config(kTrackingChain, {Override::parse("sinks.0.path=" + (dir / "p.csv").string()),
                                                        Override::parse("sinks.0.detections_path=" + det)}),
                                RunOptions{});
  EXPECT_EQ(stats.error, "");
  ASSERT_EQ(stats.frames, 60u);
  const auto rows = test::lines_of(test::read_file(det));
  ASSERT_EQ(rows.size(), 61u);  // header and one detection per frame
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::stringstream row(rows[i]);
    std::string frame, t, id, confidence;
    std::getline(row, frame, ',');
    std::getline(row, t, ',');
    std::getline(row, id, ',');
    std::getline(row, confidence, ',');
    if (i <= 2) {
      EXPECT_EQ(id, "-1") << "frames 0 and 1 (no pose, no velocity yet) search the whole frame: " << rows[i];
    } else {
      EXPECT_NE(id, "-1") << rows[i];
      EXPECT_NE(id, "-2") << "detect() called instead of detect_with_prediction(): " << rows[i];
      EXPECT_EQ(confidence, "0.0100") << "frame " << frame << " predicted from another frame than the one before";
    }
  }
  EXPECT_GT(stats.cpu_s, 0.0);
  EXPECT_NEAR(stats.cpu_ms_per_frame, 1000.0 * stats.cpu_s / stats.frames, 1e-9);
}

TEST(Runner, AFailingSolverWakesATrackingDetectorWaitingForItsPose) {
  const fs::path dir = test::fresh_dir("runner_tracking_failure");
  // Timed from the run's start: loading the plugins (the first config() of the process) is not
  // what this bound is about.
  const PipelineConfig pipeline = config(kTrackingChain, {Override::parse("source.count=100000"),
                                                          Override::parse("solver.fail_at=20"),
                                                          Override::parse("sinks.0.path=" + (dir / "p.csv").string()),
                                                          Override::parse("sinks.0.detections_path=" +
                                                                          (dir / "d.csv").string())});
  const auto t0 = std::chrono::steady_clock::now();
  RunStats stats = run_pipeline(pipeline, RunOptions{});
  EXPECT_NE(stats.error.find("solver (test_solver)"), std::string::npos) << stats.error;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
}

// Issue 13, point 5: a solver claiming a valid pose with a NaN in it does not reach the sinks as
// valid, and an invalid pose without a reason gets one naming the stage.
TEST(Runner, NoNonFinitePoseReachesTheSinksAsValid) {
  const fs::path dir = test::fresh_dir("runner_nan_pose");
  const std::string csv = (dir / "poses.csv").string();
  RunStats stats = run_pipeline(config("map: lab_wall_map.yaml\n"
                                       "source: {plugin: test_source, count: 100}\n"
                                       "detector: {plugin: test_detector}\n"
                                       "solver: {plugin: test_solver, nan_every: 3, invalid_every: 5, no_reason: true}\n"
                                       "sinks: [{plugin: csv, path: " + csv + "}]\n"),
                                RunOptions{});
  EXPECT_EQ(stats.error, "");
  // 0..99: multiples of 5 are invalid (20); of the rest, multiples of 3 carry a NaN (27).
  EXPECT_EQ(stats.valid_poses, 100u - 20u - 27u);
  const auto rows = test::lines_of(test::read_file(csv));
  ASSERT_EQ(rows.size(), 101u);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::size_t frame = i - 1;
    const std::size_t second = rows[i].find(',', rows[i].find(',') + 1);  // frame,t,valid,...
    const bool valid = rows[i].compare(second, 3, ",1,") == 0;
    EXPECT_EQ(valid, frame % 5 != 0 && frame % 3 != 0) << rows[i];
    if (valid) {
      EXPECT_EQ(rows[i].find("nan"), std::string::npos) << rows[i];
    }
  }
}

TEST(PoseRules, ValidNeedsFiniteNumbersInvalidNeedsAReason) {
  PoseEstimate p;
  p.valid = true;
  EXPECT_TRUE(enforce_pose_rules(p, "solver (x)"));
  EXPECT_TRUE(p.valid);
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    for (int field = 0; field < 4; ++field) {
      PoseEstimate q;
      q.valid = true;
      if (field == 0) q.world_from_body.translation().z() = bad;
      if (field == 1) q.world_from_body.linear()(1, 2) = bad;
      if (field == 2) q.reprojection_error_px = bad;
      if (field == 3) q.covariance = Eigen::Matrix<double, 6, 6>::Constant(bad);
      EXPECT_FALSE(enforce_pose_rules(q, "solver (x)"));
      EXPECT_FALSE(q.valid);
      EXPECT_EQ(q.reason, "solver (x) gave a pose with a NaN or infinite value");
    }
  }
  PoseEstimate silent;
  EXPECT_FALSE(enforce_pose_rules(silent, "filter (y)"));
  EXPECT_EQ(silent.reason, "filter (y) gave no pose and no reason");
}

TEST(Runner, ADetectorThatDoesNotWantThePredictionIsCalledWithoutOne) {
  const fs::path dir = test::fresh_dir("runner_tracking_off");
  const std::string det = (dir / "det.csv").string();
  RunStats stats = run_pipeline(config(kTrackingChain, {Override::parse("detector.wants=false"),
                                                        Override::parse("sinks.0.path=" + (dir / "p.csv").string()),
                                                        Override::parse("sinks.0.detections_path=" + det)}),
                                RunOptions{});
  EXPECT_EQ(stats.error, "");
  const auto rows = test::lines_of(test::read_file(det));
  ASSERT_EQ(rows.size(), 61u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_NE(rows[i].find(",-2,"), std::string::npos) << rows[i];
}

// Issue 13, soak: every stage kept every call's duration (and the sinks every frame's latency)
// for the statistics, ~28 bytes a frame without end. Beyond Timings::kKept calls a uniform
// sample is kept; count, mean and max stay exact, median and p95 close.
TEST(Runner, StageTimingsKeepBoundedMemoryOnLongRuns) {
  yolotag::detail::Timings t;
  for (int i = 0; i < 1000000; ++i) t.add(i % 1000);
  EXPECT_EQ(t.ms.size(), yolotag::detail::Timings::kKept);
  const StageStats s = t.stats("stage", "plugin");
  EXPECT_EQ(s.items, 1000000u);
  EXPECT_NEAR(s.mean_ms, 499.5, 1e-9);
  EXPECT_EQ(s.max_ms, 999.0);
  EXPECT_NEAR(s.median_ms, 500.0, 10.0);
  EXPECT_NEAR(s.p95_ms, 950.0, 10.0);
}
