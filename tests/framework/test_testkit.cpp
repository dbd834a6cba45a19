// The test kit as a plugin author uses it.
#include <gtest/gtest.h>

#include "test_util.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/testkit.hpp"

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
