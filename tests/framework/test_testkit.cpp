// The test kit as a plugin author uses it.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/testkit.hpp"
#include "yolotag/testkit_run.hpp"

using namespace yolotag;

TEST(Testkit, RunsASourceAndAFilterFromSnippets) {
  testkit::HarnessOptions options;
  options.plugin_path = {TEST_PLUGIN_DIR};
  testkit::PluginHarness source("plugin: test_source\ncount: 4\nfps: 10", PluginKind::kSource, options);
  const auto frames = source.pull();
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_DOUBLE_EQ(frames[3].t, 0.3);

  testkit::PluginHarness filter("plugin: test_hold_filter", PluginKind::kFilter, options);
  std::vector<PoseEstimate> raw(3);
  const auto out = filter.filter_all(raw);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_DOUBLE_EQ(out[0].world_from_body.translation().y(), 1.0);
}

TEST(Testkit, ValidatesTheSnippetLikeAPipelineStage) {
  testkit::HarnessOptions options;
  options.plugin_path = {TEST_PLUGIN_DIR};
  try {
    testkit::PluginHarness h("plugin: test_detector\ndecimate: 99", PluginKind::kDetector, options);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("detector.decimate: value 99 is out of range"), std::string::npos) << e.what();
  }
  EXPECT_THROW(testkit::PluginHarness("plugin: test_solver", PluginKind::kSolver, options), ConfigError)
      << "test_solver needs a map";
  EXPECT_THROW(testkit::PluginHarness("plugin: test_source", PluginKind::kSink, options), ConfigError);
}

TEST(Testkit, RunsAPipelineWithWhatItsStagesPrintAndReadsItsPosesBack) {
  const auto dir = test::fresh_dir("testkit_run");
  const std::string csv = (dir / "p.csv").string();
  const PipelineConfig config = load_pipeline_text(
      "map: lab_wall_map.yaml\n"
      "source: {plugin: test_source, count: 6, fps: 10}\n"
      "detector: {plugin: test_detector}\n"
      "solver: {plugin: test_solver, invalid_every: 3}\n"
      "sinks: [{plugin: csv, path: " + csv + "}, {plugin: test_null_sink, say_at_close: closing the null sink}]\n",
      "p.yaml", test::config_dir(), {}, test::shared_registry());
  const testkit::CapturedRun run = testkit::run_capturing_log(config);
  EXPECT_EQ(run.stats.error, "");
  EXPECT_EQ(run.stats.frames, 6u);
  EXPECT_NE(run.log.find("closing the null sink\n"), std::string::npos) << run.log;
  const auto rows = testkit::read_pose_csv(csv);
  ASSERT_EQ(rows.size(), 6u);
  int valid = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].frame, i);
    EXPECT_NEAR(rows[i].t, 0.1 * double(i), 1e-9);
    ASSERT_TRUE(rows[i].gt_position.has_value()) << i;
    EXPECT_NEAR(rows[i].gt_position->x(), 0.01 * double(i), 1e-6) << "the test source's ground truth";
    valid += rows[i].valid ? 1 : 0;
  }
  EXPECT_EQ(valid, int(run.stats.valid_poses));
  EXPECT_LT(valid, 6) << "invalid_every: 3 leaves frames without a pose";
}

TEST(Testkit, PositionRmseCountsValidRowsWithGroundTruthOnly) {
  std::vector<testkit::PoseCsvRow> rows(4);
  rows[0].valid = true, rows[0].position = {1, 0, 0}, rows[0].gt_position = Eigen::Vector3d::Zero();
  rows[1].valid = true, rows[1].position = {0, 2, 0}, rows[1].gt_position = Eigen::Vector3d::Zero();
  rows[2].valid = false, rows[2].gt_position = Eigen::Vector3d(5, 5, 5);  // no pose: not scored
  rows[3].valid = true, rows[3].position = {9, 9, 9};                     // no truth: not scored
  ASSERT_TRUE(testkit::position_rmse(rows).has_value());
  EXPECT_DOUBLE_EQ(*testkit::position_rmse(rows), std::sqrt((1.0 + 4.0) / 2.0));
  EXPECT_FALSE(testkit::position_rmse({rows[2], rows[3]}).has_value());
}

TEST(Testkit, APoseFileItCannotReadIsNamedWithItsLine) {
  const auto dir = test::fresh_dir("testkit_bad_pose_csv");
  const auto expect_error = [&](const std::string& text, const std::string& message) {
    test::write_file(dir / "p.csv", text);
    try {
      testkit::read_pose_csv(dir / "p.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find((dir / "p.csv").string() + message), std::string::npos) << e.what();
    }
  };
  expect_error("frame,t,x,y,z\n0,0,1,2,3\n", ":1: no column 'valid'");
  expect_error("frame,t,valid,x,y,z\n0,0,1,1,2,3\n1,0.1,1,abc,2,3\n", ":3: x 'abc' is not a number");
  expect_error("frame,t,valid,x,y,z\n0,0,1,1\n", ":2: 4 fields, no 'y'");
  EXPECT_THROW(testkit::read_pose_csv(dir / "missing.csv"), Error);
}
