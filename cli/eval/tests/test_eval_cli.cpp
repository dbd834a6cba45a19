// yolotag-eval and yolotag-ab as users call them: exit codes, messages, outputs.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "subprocess.hpp"

namespace fs = std::filesystem;
using yolotag::eval::run_process_capture;

namespace {

struct Result {
  int rc;
  std::string out, err;
};

Result run(std::vector<std::string> argv) {
  const fs::path log = fs::path(::testing::TempDir()) / "cli_stderr.log";
  fs::remove(log);
  Result r;
  r.rc = run_process_capture(argv, r.out, log);
  std::ifstream in(log);
  std::ostringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("eval_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A csv-sink file of a 20-s eight at 30 FPS: EST = GT + (0.03, -0.04, 0), every 10th frame
// without a pose.
fs::path write_run(const fs::path& dir) {
  const fs::path p = dir / "poses.csv";
  std::ofstream f(p);
  f << "frame,t,valid,x,y,z,yaw,qw,qx,qy,qz,markers,reproj_px,gt_x,gt_y,gt_z,gt_yaw\n";
  char buf[400];
  for (int i = 0; i < 600; ++i) {
    const double t = i / 30.0, s = 2 * M_PI * i / 599.0;
    const double gx = 2.8 + 1.8 * std::sin(s), gy = 3.0 + 1.5 * std::sin(s) * std::cos(s), gz = 0.95, yaw = M_PI / 2;
    if (i % 10 == 3)
      std::snprintf(buf, sizeof buf, "%d,%.6f,0,,,,,,,,,0,,%.6f,%.6f,%.6f,%.6f\n", i, t, gx, gy, gz, yaw);
    else
      std::snprintf(buf, sizeof buf, "%d,%.6f,1,%.6f,%.6f,%.6f,%.6f,%.9f,0,0,%.9f,4,0.3,%.6f,%.6f,%.6f,%.6f\n", i, t,
                    gx + 0.03, gy - 0.04, gz, yaw, std::cos(yaw / 2), std::sin(yaw / 2), gx, gy, gz, yaw);
    f << buf;
  }
  return p;
}

double json_number(const std::string& json, const std::string& key) {
  const auto k = json.find("\"" + key + "\":");
  if (k == std::string::npos) return NAN;
  return std::stod(json.substr(json.find(':', k) + 1));
}

bool is_png(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f && std::string(sig + 1, 3) == "PNG" && fs::file_size(p) > 10000;
}

}  // namespace

TEST(YolotagEval, JsonReportOfASinkCsv) {
  const fs::path dir = temp_dir("json");
  const Result r = run({YOLOTAG_EVAL_BIN, write_run(dir).string(), "--json"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NEAR(json_number(r.out, "ate_rmse_2d"), 0.05, 1e-6);
  EXPECT_NEAR(json_number(r.out, "ate_rmse_3d"), 0.05, 1e-6);
  EXPECT_NEAR(json_number(r.out, "availability"), 0.9, 1e-9);
  EXPECT_EQ(json_number(r.out, "n_est"), 600);
  EXPECT_EQ(json_number(r.out, "n_gt"), 600);
  EXPECT_NEAR(json_number(r.out, "yaw_rmse_deg"), 0.0, 1e-6);
  for (const char* k : {"hausdorff_2d", "hausdorff_3d", "frechet_2d", "frechet_3d", "rpe_trans_rmse"})
    EXPECT_TRUE(std::isfinite(json_number(r.out, k))) << k;
}

TEST(YolotagEval, TumExportRoundTripScoresTheSame) {
  const fs::path dir = temp_dir("tum");
  const fs::path csv = write_run(dir);
  ASSERT_EQ(run({YOLOTAG_EVAL_BIN, csv.string(), "--export-tum", (dir / "est.tum").string(), "--export-gt-tum",
                 (dir / "gt.tum").string()}).rc, 0);
  const Result a = run({YOLOTAG_EVAL_BIN, csv.string(), "--json", "--align", "se2"});
  const Result b = run({YOLOTAG_EVAL_BIN, (dir / "est.tum").string(), (dir / "gt.tum").string(), "--json", "--align", "se2"});
  ASSERT_EQ(b.rc, 0) << b.err;
  for (const char* k : {"ate_rmse_3d", "hausdorff_3d", "frechet_3d", "availability"})
    EXPECT_NEAR(json_number(a.out, k), json_number(b.out, k), 1e-6) << k;
  // TUM carries the heading as a quaternion (9 digits): yaw survives to ~1e-7 rad.
  EXPECT_NEAR(json_number(a.out, "yaw_rmse_deg"), json_number(b.out, "yaw_rmse_deg"), 1e-4);
  std::ifstream tum(dir / "est.tum");
  std::string first;
  std::getline(tum, first);
  EXPECT_EQ(std::count(first.begin(), first.end(), ' '), 7) << first;
}

TEST(YolotagEval, BadInputIsExitTwoWithFileAndLine) {
  const fs::path dir = temp_dir("bad");
  std::ofstream(dir / "nan.csv") << "t,x,y,z\n0,1,2,3\n0.1,nan,2,3\n";
  Result r = run({YOLOTAG_EVAL_BIN, (dir / "nan.csv").string(), (dir / "nan.csv").string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("nan.csv:3: column 'x' is not a finite number: 'nan'"), std::string::npos) << r.err;

  std::ofstream(dir / "nogt.csv") << "t,x,y,z\n0,1,2,3\n";
  r = run({YOLOTAG_EVAL_BIN, (dir / "nogt.csv").string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("no gt_x,gt_y,gt_z columns"), std::string::npos) << r.err;

  std::ofstream(dir / "empty.csv") << "";
  r = run({YOLOTAG_EVAL_BIN, (dir / "empty.csv").string(), (dir / "nogt.csv").string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("empty.csv: empty file"), std::string::npos) << r.err;

  r = run({YOLOTAG_EVAL_BIN, (dir / "nogt.csv").string(), "--align", "affine"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("--align must be one of none, se2, se3, sim3"), std::string::npos) << r.err;
}

TEST(YolotagEval, PlotsArePngFiles) {
  const fs::path dir = temp_dir("plot");
  const Result r = run({YOLOTAG_EVAL_BIN, write_run(dir).string(), "--plot", (dir / "plots").string(), "--map",
                        std::string(YOLOTAG_EVAL_TEST_DATA) + "/lab_wall_map.yaml"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(is_png(dir / "plots" / "xy.png")) << r.err;
  EXPECT_TRUE(is_png(dir / "plots" / "error.png")) << r.err;
}

TEST(YolotagAb, UsageAndMissingRunner) {
  Result r = run({YOLOTAG_AB_BIN, "--help"});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("usage: yolotag-ab"), std::string::npos);
  const fs::path dir = temp_dir("ab");
  std::ofstream(dir / "p.yaml") << "source: {plugin: sim}\nsinks: [{plugin: csv, path: x.csv}]\n";
  r = run({YOLOTAG_AB_BIN, (dir / "p.yaml").string(), "--runner", (dir / "no-such-runner").string(), "--out",
           (dir / "out").string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("yolotag-run not found"), std::string::npos) << r.err;
  r = run({YOLOTAG_AB_BIN, (dir / "p.yaml").string(), "--variant", "broken"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("expected NAME:key=value"), std::string::npos) << r.err;
}

TEST(EvalCli, AnIouThresholdOutsideZeroToOneIsRefused) {
  const fs::path dir = temp_dir("min_iou");
  const Result r = run({YOLOTAG_EVAL_BIN, write_run(dir).string(), "--min-iou", "2"});
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("--min-iou 2.000000 is outside (0, 1]"), std::string::npos) << r.err;
}

TEST(EvalCli, TheRpeLabelNamesTheIntervalUsed) {
  const fs::path dir = temp_dir("rpe_label");
  const Result r = run({YOLOTAG_EVAL_BIN, write_run(dir).string(), "--rpe-delta", "0.5"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("RPE trans RMSE (0.5 s)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("(1 s)"), std::string::npos) << r.out;
}

TEST(EvalCli, AnExportOntoItsOwnInputIsRefusedAndTheInputKept) {
  const fs::path dir = temp_dir("export_self");
  const fs::path csv = write_run(dir);
  std::ifstream before_in(csv);
  const std::string before((std::istreambuf_iterator<char>(before_in)), std::istreambuf_iterator<char>());
  const Result r = run({YOLOTAG_EVAL_BIN, csv.string(), "--export-tum", (dir / "." / "poses.csv").string()});
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.err.find("is an input of this run"), std::string::npos) << r.err;
  std::ifstream after_in(csv);
  const std::string after((std::istreambuf_iterator<char>(after_in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(before, after);
}

// yolotag-paired: the bootstrap of yolotag-ab on per-frame errors from files.
namespace {
fs::path write_errors(const fs::path& dir, const std::string& name, double offset, int n) {
  const fs::path p = dir / name;
  std::ofstream f(p);
  f << "# per-frame error, m\n";
  // A slow wave plus a fixed offset: autocorrelated, as a flight's errors are.
  for (int i = 0; i < n; ++i) f << 0.05 + offset + 0.02 * std::sin(i / 15.0) << "\n";
  return p;
}
}  // namespace

TEST(YolotagPaired, TellsADifferenceFromNoneAndRefusesUnpairedInput) {
  const fs::path dir = temp_dir("paired");
  const fs::path a = write_errors(dir, "a.txt", 0.0, 600), same = write_errors(dir, "same.txt", 0.0, 600),
                 worse = write_errors(dir, "worse.txt", 0.01, 600), short_run = write_errors(dir, "short.txt", 0.0, 599);
  Result r = run({YOLOTAG_PAIRED_BIN, "--a", a.string(), "--b", worse.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"significant\":true"), std::string::npos) << r.out;
  r = run({YOLOTAG_PAIRED_BIN, "--a", a.string(), "--b", same.string()});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"significant\":false"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"diff\":0.0"), std::string::npos) << r.out;
  r = run({YOLOTAG_PAIRED_BIN, "--a", a.string(), "--b", short_run.string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("short.txt has 599"), std::string::npos) << r.err;
  std::ofstream(dir / "bad.txt") << "0.1\nnan\n";
  r = run({YOLOTAG_PAIRED_BIN, "--a", a.string(), "--b", (dir / "bad.txt").string()});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("bad.txt:2"), std::string::npos) << r.err;
}
