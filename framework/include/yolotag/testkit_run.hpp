#pragma once
// Whole-pipeline runs inside a test (beside PluginHarness, which runs one stage): a pipeline run
// through the runtime with what its stages print captured (a detector's counts at close, for
// instance), and the csv sink's pose file read back to score the run.
//
//   const auto run = yolotag::testkit::run_capturing_log(config);
//   const auto rows = yolotag::testkit::read_pose_csv("out/poses.csv");
//   EXPECT_LT(*yolotag::testkit::position_rmse(rows), 0.05);

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "yolotag/pipeline_config.hpp"
#include "yolotag/run_stats.hpp"
#include "yolotag/runner.hpp"

namespace yolotag::testkit {

struct CapturedRun {
  RunStats stats;
  std::string log;  // everything written to std::cerr during the run
};

// Runs `config`, std::cerr captured for the duration (restored also when the run throws).
CapturedRun run_capturing_log(const PipelineConfig& config, const RunOptions& options = {});

// One row of the csv sink's pose file.
struct PoseCsvRow {
  std::uint64_t frame = 0;
  double t = 0;
  bool valid = false;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // meaningful when valid
  std::optional<Eigen::Vector3d> gt_position;            // when the source had ground truth
};

// The csv sink's pose file, columns found by the header's names. Throws Error naming the file
// and line of a row it cannot read.
std::vector<PoseCsvRow> read_pose_csv(const std::filesystem::path& path);

// RMS 3-D position error of the valid rows that have ground truth; nullopt when there are none.
std::optional<double> position_rmse(const std::vector<PoseCsvRow>& rows);

}  // namespace yolotag::testkit
