// The commanded-acceleration input in a closed-loop sim flight, end to end through the runner
// (sim source flown by the controller sink from the apriltag + EPnP + kalman pose): two runs
// give byte-identical CSVs (the filter waits for the value of frame n - delay in lockstep),
// the input changes the flight, and a filter asking for it without a controller is a
// configuration error naming the key.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "yolotag/errors.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/plugin_registry.hpp"
#include "yolotag/runner.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

const fs::path kConfig = fs::path(YOLOTAG_SOURCE_DIR) / "pipelines" / "config";

std::string pipeline(const fs::path& csv, const std::string& filter_extra, bool controller = true) {
  return "camera: {calibration: " + (kConfig / "bebop2_camera.yaml").string() +
         ", mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}}\n"
         "map: " + (kConfig / "lab_wall_map.yaml").string() + "\n" +
         (controller ? "source: {plugin: sim, dynamics: closed_loop, preset: paper, seed: 1, color: false}\n"
                     : "source: {plugin: sim, preset: paper, seed: 1, color: false, duration_s: 1}\n") +
         "detector: {plugin: apriltag, family: tag36h11, decimate: 2, threads: 1}\n"
         "solver: {plugin: epnp}\n"
         "filter: {plugin: kalman, process_xy: 0.0725, process_z: 0.1204, process_yaw_deg: 100.7, "
         "covariance_scale: 0.3009" + filter_extra + "}\n"
         "sinks:\n" +
         (controller ? "  - {plugin: controller, output: sim, arm: true, trajectory: spiral_eight, laps: 0.2, "
                       "takeoff_s: 2.5, settle_hold_s: 0.3, ramp_s: 1, landing_s: 1.0, latency_ms: 200}\n"
                     : "") +
         "  - {plugin: csv, path: " + csv.string() + "}\n";
}

RunStats run_yaml(const std::string& yaml) {
  PluginRegistry registry;
  registry.scan(PluginRegistry::search_path({}));
  return run_pipeline(load_pipeline_text(yaml, "closed_loop.yaml", fs::temp_directory_path(), {}, registry),
                      RunOptions{});
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(KalmanClosedLoop, CommandedAccelerationRunsAreByteIdentical) {
  const fs::path dir = fs::temp_directory_path() / "yolotag_kalman_closed_loop";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string csv[3];
  for (int run = 0; run < 3; ++run) {
    const fs::path out = dir / ("poses" + std::to_string(run) + ".csv");
    const RunStats stats = run_yaml(pipeline(out, run < 2 ? ", control_input: commanded_acceleration" : ""));
    ASSERT_EQ(stats.error, "") << run;
    ASSERT_GT(stats.frames, 200u) << run;
    csv[run] = read(out);
  }
  EXPECT_EQ(csv[0], csv[1]) << "two offline closed-loop runs must be byte-identical";
  EXPECT_NE(csv[0], csv[2]) << "the input changed nothing";
}

TEST(KalmanClosedLoop, CommandedAccelerationWithoutAControllerIsAConfigurationError) {
  const fs::path dir = fs::temp_directory_path() / "yolotag_kalman_no_controller";
  try {
    run_yaml(pipeline(dir / "poses.csv", ", control_input: commanded_acceleration", false));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("control_input"), std::string::npos) << what;
    EXPECT_NE(what.find("controller sink"), std::string::npos) << what;
  }
}
