// The test kit as a plugin author uses it.
#include <gtest/gtest.h>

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

TEST(Testkit, RunsAPipelineWithWhatItsStagesPrint) {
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
  EXPECT_EQ(test::lines_of(test::read_file(csv)).size(), 7u) << "the header and the 6 frames";
}
