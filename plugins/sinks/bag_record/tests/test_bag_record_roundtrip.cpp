// A run recorded with bag_record and replayed with the bag source gives the same results as
// the run itself, through the real runtime (pipeline files, threaded runner, csv sink).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bag_fixtures.hpp"
#include "tag_frames.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/runner.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

using bag::testing::slurp;

RunStats run(const std::string& yaml, const fs::path& dir) {
  return bag::testing::run_pipeline_yaml(yaml, "roundtrip.yaml", dir);
}

class BagRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("yolotag_roundtrip_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

// The source bag has motion capture at 120 Hz, frames at 30 Hz: the direct run interpolates
// ground truth; the recording stores it per frame; the replay must find exactly it again.
TEST_F(BagRoundTrip, BagToBagRecordAndBackGivesTheSameRows) {
  bag::testing::SyntheticBag spec;
  spec.path = (dir_ / "mocap.bag").string();
  spec.frames = 45;
  spec.gt_type = "transform";
  spec.gt_rate = 120.0;
  spec.gt_start = 99.0 + 1.0 / 7000.0;
  bag::testing::write_bag(spec);

  const RunStats direct = run(
      "source: {plugin: bag, path: mocap.bag, image_topic: /cam/image_raw, gt_topic: /vicon/drone}\n"
      "sinks:\n"
      "  - {plugin: csv, path: direct.csv}\n"
      "  - {plugin: bag_record, path: recorded.bag, images: png}\n",
      dir_);
  ASSERT_TRUE(direct.error.empty()) << direct.error;
  EXPECT_EQ(direct.frames, 45u);

  const RunStats replay = run(
      "source: {plugin: bag, path: recorded.bag, gt_topic: /yolotag/ground_truth}\n"
      "sinks: [{plugin: csv, path: replay.csv}]\n",
      dir_);
  ASSERT_TRUE(replay.error.empty()) << replay.error;
  EXPECT_EQ(replay.frames, 45u);

  const std::string a = slurp(dir_ / "direct.csv"), b = slurp(dir_ / "replay.csv");
  EXPECT_NE(a.find("gt_x"), std::string::npos) << a.substr(0, 200);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 46);
  EXPECT_EQ(a, b);
}

// A damaged bag inside a real run: the run reports the error, and every row produced before
// the damage is in the csv.
TEST_F(BagRoundTrip, TruncatedBagKeepsTheRowsBeforeTheDamage) {
  bag::testing::SyntheticBag spec;
  spec.path = (dir_ / "full.bag").string();
  spec.frames = 60;
  bag::testing::write_bag(spec);
  bag::testing::truncated_copy(spec.path, (dir_ / "cut.bag").string(),
                               bag::testing::file_size(spec.path) * 2 / 3);
  const RunStats stats = run(
      "source: {plugin: bag, path: cut.bag, image_topic: /cam/image_raw}\n"
      "sinks: [{plugin: csv, path: cut.csv}]\n",
      dir_);
  EXPECT_NE(stats.error.find("truncated"), std::string::npos) << stats.error;
  EXPECT_NE(stats.error.find("cut.bag"), std::string::npos) << stats.error;
  const std::string rows = slurp(dir_ / "cut.csv");
  const auto lines = std::count(rows.begin(), rows.end(), '\n');
  EXPECT_GT(lines, 10);
  EXPECT_EQ(static_cast<std::uint64_t>(lines - 1), stats.frames);
}
