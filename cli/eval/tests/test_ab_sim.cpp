// yolotag-ab end to end on the simulated lab: the two Table 1 pipelines (apriltag + epnp,
// with and without the Butterworth filter) on a 3-s flight (90 frames: enough for the filter spectra), two seeds each, with detection
// scoring. Built only when the sim, apriltag, epnp and butterworth plugins are.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "subprocess.hpp"

namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}
}  // namespace

TEST(YolotagAbSim, TwoPipelinesTwoSeedsOnAShortFlight) {
  const fs::path out = fs::path(::testing::TempDir()) / "ab_sim";
  fs::remove_all(out);
  const std::string ab = YOLOTAG_AB_BIN;
  const std::string dir = std::string(YOLOTAG_SOURCE_DIR) + "/pipelines/ab/";
  std::string stdout_text;
  const int rc = yolotag::eval::run_process_capture(
      {ab, dir + "apriltag_none.yaml", dir + "apriltag_butterworth.yaml", "--set", "source.duration_s=3", "--repeat",
       "2", "--detections", "--out", out.string()},
      stdout_text, out.string() + ".log");
  ASSERT_EQ(rc, 0) << slurp(out.string() + ".log");
  // The table: a header, a rule, two rows.
  EXPECT_NE(stdout_text.find("| apriltag_none | 2/2 |"), std::string::npos) << stdout_text;
  EXPECT_NE(stdout_text.find("| apriltag_butterworth | 2/2 |"), std::string::npos) << stdout_text;
  const std::string json = slurp(out / "results.json");
  EXPECT_EQ(count(json, "\"ok\": true"), 4u);
  EXPECT_NE(json.find("\"filter_pairs\": [\n    {\n      \"raw\": \"apriltag_none\",\n      \"filtered\": \"apriltag_butterworth\""),
            std::string::npos);
  EXPECT_NE(json.find("\"status\": \"ok\""), std::string::npos);  // the comparison ran
  // results.csv: header and one row per run.
  const std::string csv = slurp(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  for (const char* png : {"xy.png", "error_time.png", "latency.png", "filter_apriltag_none__apriltag_butterworth.png"})
    EXPECT_TRUE(fs::exists(out / png)) << png << "\n" << slurp(out / "plot.log");
}
