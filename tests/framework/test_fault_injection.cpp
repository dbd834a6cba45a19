// Issue 13, point 4: faults injected into real runs. Every file-writing sink on a full disk and
// in a folder nobody may write; a configuration error found while the stages are made; an image
// deleted from a folder mid-run; a sink slower than a live source; SIGINT/SIGTERM (once and twice)
// at random moments of a sim run (50; 20 under a sanitizer), each leaving a byte-exact prefix of
// the uninterrupted CSV that ends on a whole row.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include "test_util.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/runner.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

extern char** environ;

namespace {

// Which sanitizer this test program was built with: gcc defines __SANITIZE_*__, clang (gcc 12 has
// no __has_feature) answers __has_feature.
#if defined(__has_feature)
#define YOLOTAG_HAS_FEATURE(x) __has_feature(x)
#else
#define YOLOTAG_HAS_FEATURE(x) 0
#endif
#if defined(__SANITIZE_ADDRESS__) || YOLOTAG_HAS_FEATURE(address_sanitizer)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
#if defined(__SANITIZE_THREAD__) || YOLOTAG_HAS_FEATURE(thread_sanitizer)
constexpr bool kUnderSanitizer = true;
#else
constexpr bool kUnderSanitizer = kUnderAddressSanitizer;
#endif
#undef YOLOTAG_HAS_FEATURE

std::string run_cmd(const std::string& args) {
  return test::yolotag_run() + " --plugin-path " + TEST_PLUGIN_DIR + " " + args;
}

bool have_plugin(const std::string& name) { return test::shared_registry().find(name) != nullptr; }

// A folder this process may not write to. Permissions do not stop root, so as root a folder of
// sysfs (where nobody may create files) stands in for it.
fs::path unwritable_dir(const std::string& name) {
  if (geteuid() == 0) return fs::path("/sys") / ("yolotag_test_" + name);
  const fs::path d = test::fresh_dir(name);
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec);
  return d;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

long rss_kb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      long kb = 0;
      in >> kb;
      return kb;
    }
    in.ignore(1 << 12, '\n');
  }
  return -1;
}

const char* kSim =
    "camera: {calibration: CONFIG/bebop2_camera.yaml}\n"
    "map: CONFIG/lab_wall_map.yaml\n"
    "source: {plugin: sim, duration_s: 2}\n"
    "detector: {plugin: apriltag}\n"
    "solver: {plugin: epnp}\n";

std::string sim_pipeline(const std::string& sinks) {
  std::string text = kSim;
  for (std::size_t at; (at = text.find("CONFIG")) != std::string::npos;) text.replace(at, 6, test::config_dir());
  return text + "sinks:\n" + sinks;
}

}  // namespace

// A configuration error found while the stages are made (here the sim source: the flight leaves
// the room, which only the source itself can tell) truncated the sinks' files of the previous run.
TEST(FaultInjection, AConfigurationErrorWhileMakingStagesKeepsThePreviousRunsFiles) {
  const fs::path dir = test::fresh_dir("fault_config_late");
  for (const char* f : {"poses.csv", "det.csv", "other.csv"}) test::write_file(dir / f, "previous run\n");
  std::string sinks = "  - {plugin: csv, path: " + (dir / "poses.csv").string() + ", detections_path: " +
                      (dir / "det.csv").string() + "}\n  - {plugin: csv, path: " + (dir / "other.csv").string() + "}\n";
  if (have_plugin("yolo_dataset")) {
    test::write_file(dir / "ds" / "data.yaml", "previous run\n");
    sinks += "  - {plugin: yolo_dataset, path: " + (dir / "ds").string() + "}\n";
  }
  if (have_plugin("bag_record")) {
    test::write_file(dir / "run.bag", "previous run\n");
    sinks += "  - {plugin: bag_record, path: " + (dir / "run.bag").string() + "}\n";
  }
  const PipelineConfig config = load_pipeline_text(sim_pipeline(sinks), "p.yaml", dir,
                                                   {Override::parse("source.center=[30, 30]")}, test::shared_registry());
  EXPECT_THROW(run_pipeline(config, RunOptions{}), ConfigError);
  for (const char* f : {"poses.csv", "det.csv", "other.csv"}) EXPECT_EQ(test::read_file(dir / f), "previous run\n") << f;
  if (have_plugin("yolo_dataset")) {
    EXPECT_EQ(test::read_file(dir / "ds" / "data.yaml"), "previous run\n");
  }
  if (have_plugin("bag_record")) {
    EXPECT_EQ(test::read_file(dir / "run.bag"), "previous run\n");
  }
}

// A full disk: /dev/full for the csv sink's files; for the others, a file size limit (ulimit -f,
// EFBIG) makes any file of the run "full" past a few kB (an image, a bag chunk). Each run
// ends within a second of the failure, exit 1, naming the sink and the file; the other sink
// keeps every frame up to the failure.
TEST(FaultInjection, EveryFileWritingSinkOnAFullDiskExitsOneNamingTheSinkAndTheFile) {
  const fs::path dir = test::fresh_dir("fault_full_disk");
  struct Case {
    std::string name, sink, expect, limit;
  };
  std::vector<Case> cases{
      {"csv path", "{plugin: csv, path: /dev/full}", "sinks.1 (csv): write to /dev/full failed: No space left on device", ""},
      {"csv detections", "{plugin: csv, path: " + (dir / "p.csv").string() + ", detections_path: /dev/full}",
       "sinks.1 (csv): write to /dev/full failed", ""},
      {"csv size limit", "{plugin: csv, path: " + (dir / "big.csv").string() + ", detections_path: " +
                             (dir / "big_det.csv").string() + "}",
       "sinks.1 (csv): write to " + (dir / "big").string(), "ulimit -f 4; "}};
  if (have_plugin("yolo_dataset"))
    cases.push_back({"yolo_dataset", "{plugin: yolo_dataset, path: " + (dir / "ds").string() + ", image_format: png}",
                     "sinks.1 (yolo_dataset)", "ulimit -f 20; "});
  if (have_plugin("bag_record"))
    cases.push_back({"bag_record", "{plugin: bag_record, path: " + (dir / "run.bag").string() + ", images: raw}",
                     "sinks.1 (bag_record)", "ulimit -f 20; "});
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path keep = dir / "keep.csv";
    fs::remove(keep);
    test::write_file(dir / "p.yaml", sim_pipeline("  - {plugin: csv, path: " + keep.string() + "}\n  - " + c.sink + "\n"));
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = test::run_command("bash -c '" + c.limit + run_cmd((dir / "p.yaml").string()) +
                                     " --quiet --set source.duration_s=60'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("error: " + c.expect), std::string::npos) << r.output;
    EXPECT_LT(seconds_since(t0), 30.0) << "60 s of flight: the run did not stop at the failure";
    const std::string kept = test::read_file(keep);
    ASSERT_FALSE(kept.empty());
    EXPECT_EQ(kept.back(), '\n') << "the other sink's last row is whole";
    // Sinks run in order per frame: the one before the failing sink has that frame too.
    const std::size_t marker = r.output.find(" had gone through every sink");
    ASSERT_NE(marker, std::string::npos) << r.output;
    const std::size_t open = r.output.rfind('(', marker);
    const std::size_t frames = std::stoul(r.output.substr(open + 1));
    const std::size_t rows = test::lines_of(kept).size() - 1;
    EXPECT_TRUE(rows == frames || rows == frames + 1) << rows << " rows, " << frames << " frames";
  }
}

// A folder nobody may write to: found while the sinks are configured, before anything runs:
// a configuration error (exit 2) naming the sink's key and the file.
TEST(FaultInjection, EveryFileWritingSinkInAReadOnlyFolderIsRefusedNamingTheFile) {
  const fs::path ro = unwritable_dir("fault_read_only");
  const fs::path dir = test::fresh_dir("fault_read_only_pipeline");
  std::vector<std::pair<std::string, std::string>> cases{
      {"{plugin: csv, path: " + (ro / "p.csv").string() + "}", "sinks.0.path"},
      {"{plugin: csv, path: " + (dir / "ok.csv").string() + ", detections_path: " + (ro / "d.csv").string() + "}",
       "sinks.0.detections_path"}};
  if (have_plugin("yolo_dataset")) cases.push_back({"{plugin: yolo_dataset, path: " + (ro / "ds").string() + "}", "sinks.0.path"});
  if (have_plugin("bag_record")) cases.push_back({"{plugin: bag_record, path: " + (ro / "r.bag").string() + "}", "sinks.0.path"});
  const double startup = test::runner_startup_s();  // the bound is beyond loading the plugins
  for (const auto& [sink, key] : cases) {
    SCOPED_TRACE(sink);
    test::write_file(dir / "p.yaml", sim_pipeline("  - " + sink + "\n"));
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = test::run_command(run_cmd((dir / "p.yaml").string() + " --quiet"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(ro.string()), std::string::npos) << r.output;
    EXPECT_LT(seconds_since(t0), startup + 10.0) << "startup " << startup << " s";
  }
}

// An image deleted from the folder while the run reads it: exit 1 naming the file, the frames
// before it kept.
TEST(FaultInjection, AnImageDeletedMidRunEndsTheRunNamingItAndKeepsTheFramesBefore) {
  const fs::path dir = test::fresh_dir("fault_deleted_image");
  fs::create_directories(dir / "images");
  for (int i = 0; i < 40; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "img_%03d.png", i);
    cv::imwrite((dir / "images" / name).string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(i * 5)));
  }
  test::write_file(dir / "p.yaml", "source: {plugin: camera, path: images}\n"
                                   "sinks: [{plugin: csv, path: out.csv}, {plugin: test_null_sink, sleep_ms: 20}]\n");
  const std::string exe = test::yolotag_run(), plugin_dir = TEST_PLUGIN_DIR, pipeline = (dir / "p.yaml").string();
  std::vector<std::string> args{exe, "--plugin-path", plugin_dir, pipeline, "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string err = (dir / "stderr.txt").string();
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ), 0);
  // The sink takes 20 ms a frame: by the time 5 rows are out, image 30 is still to be read
  // (the queues hold 8 frames each at most).
  for (int i = 0; i < 1000 && test::lines_of(test::read_file(dir / "out.csv")).size() < 6; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  fs::remove(dir / "images" / "img_030.png");
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  posix_spawn_file_actions_destroy(&actions);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string message = test::read_file(err);
  EXPECT_NE(message.find("img_030.png was listed at the start but is gone"), std::string::npos) << message;
  const auto rows = test::lines_of(test::read_file(dir / "out.csv"));
  EXPECT_EQ(rows.size(), 31u) << "the header and frames 0..29";
}

// A sink slower than a live source: the live slot keeps the newest frame, every frame the source
// made is either written or counted as dropped, and memory stays bounded.
TEST(FaultInjection, ASinkSlowerThanALiveSourceDropsCountsAndStaysBounded) {
  const fs::path dir = test::fresh_dir("fault_slow_sink");
  const PipelineConfig config = load_pipeline_text(
      "source: {plugin: test_source, live: true, count: 3000, width: 640, height: 480, sleep_ms: 0.2}\n"
      "sinks: [{plugin: csv, path: " + (dir / "p.csv").string() + "}, {plugin: test_null_sink, sleep_ms: 3}]\n",
      "slow.yaml", dir, {}, test::shared_registry());
  const long before = rss_kb();
  const RunStats stats = run_pipeline(config, RunOptions{});
  const long after = rss_kb();
  EXPECT_EQ(stats.error, "");
  EXPECT_GT(stats.dropped, 0u);
  EXPECT_EQ(stats.frames + stats.dropped, 3000u) << "every frame written or counted as dropped";
  EXPECT_EQ(test::lines_of(test::read_file(dir / "p.csv")).size(), stats.frames + 1);
  // 3000 frames of 300 kB would be 900 MB if they queued up. Under AddressSanitizer freed
  // blocks stay mapped in its quarantine (256 MB by default) before they are reused: that much
  // more is allowed there, still far from what queueing would take.
  const long bound_kb = 100 * 1024 + (kUnderAddressSanitizer ? 256 * 1024 : 0);
  EXPECT_LT(after - before, bound_kb) << before << " kB before, " << after << " kB after";
}

// SIGINT (or SIGTERM), once or twice in quick succession, at random moments of a sim run (the
// renderer alone, 15 frames, so that the runs take seconds, not minutes): the
// CSV is a byte-exact prefix of the uninterrupted run's CSV and ends on a whole row; the first
// signal ends the run cleanly (exit 0), the second at once (exit 130), with every produced row
// on disk (no empty CSV once rows were produced).
// 50 moments; 20 under a sanitizer, where every run is about 3x slower (CI runs both trees), and
// what the sanitizer adds is its checks in the same code paths, not more moments.
constexpr int kSignalRuns = kUnderSanitizer ? 20 : 50;

TEST(FaultInjection, SignalsAtRandomMomentsLeaveAWholeRowPrefixOfTheFullRun) {
  const fs::path dir = test::fresh_dir("fault_signals");
  std::string pipeline_text = sim_pipeline("  - {plugin: csv, path: out.csv}\n");
  pipeline_text.replace(pipeline_text.find("detector:"), std::string::npos, "sinks: [{plugin: csv, path: out.csv}]\n");
  pipeline_text.replace(pipeline_text.find("duration_s: 2"), 13, "duration_s: 0.5");
  test::write_file(dir / "p.yaml", pipeline_text);
  const std::string exe = test::yolotag_run(), pipeline = (dir / "p.yaml").string(), plugin_dir = TEST_PLUGIN_DIR;
  auto spawn = [&](const std::string& out) {
    std::vector<std::string> args{exe, "--plugin-path", plugin_dir, pipeline, "--quiet", "--set", "sinks.0.path=" + out};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t quiet;  // the runs' statistics tables are not the test's output
    posix_spawn_file_actions_init(&quiet);
    posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&quiet, 2, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    EXPECT_EQ(posix_spawn(&pid, exe.c_str(), &quiet, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&quiet);
    return pid;
  };
  auto wait_for = [](pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
  };
  const std::string full_path = (dir / "full.csv").string();
  const auto t0 = std::chrono::steady_clock::now();
  const int full_status = wait_for(spawn(full_path));
  const double full_s = seconds_since(t0);
  ASSERT_TRUE(WIFEXITED(full_status) && WEXITSTATUS(full_status) == 0);
  const std::string full = test::read_file(full_path);
  ASSERT_EQ(test::lines_of(full).size(), 16u) << "0.5 s at 30 FPS";

  std::mt19937 rng(13);
  // Over 1.5 times the full run's wall time: on a machine whose load changes, a later start may be
  // slower than the measured one (a moment after the end meets a finished run: exit 0, full CSV).
  std::uniform_real_distribution<double> when(0.0, 1.5 * full_s);
  int with_rows = 0, twice_with_rows = 0;
  for (int run = 0; run < kSignalRuns; ++run) {
    const int sig = run % 4 < 2 ? SIGINT : SIGTERM;
    const bool twice = run % 2 == 1;
    const double at = when(rng);
    const std::string out = (dir / ("run" + std::to_string(run) + ".csv")).string();
    const pid_t pid = spawn(out);
    std::this_thread::sleep_for(std::chrono::duration<double>(at));
    kill(pid, sig);
    if (twice) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      kill(pid, sig);
    }
    const int status = wait_for(pid);
    SCOPED_TRACE("run " + std::to_string(run) + (sig == SIGINT ? " SIGINT" : " SIGTERM") + (twice ? " twice" : "") +
                 " at " + std::to_string(at) + " s");
    const std::string csv = fs::exists(out) ? test::read_file(out) : std::string();
    // Before the pipeline is validated the signals have their default action: nothing was
    // written then. Afterwards the run ends cleanly (exit 0, also when it had ended anyway) or,
    // at a second signal, at once (130).
    if (WIFSIGNALED(status)) {
      EXPECT_TRUE(csv.empty()) << "killed by the signal after writing";
    } else {
      EXPECT_TRUE(WEXITSTATUS(status) == 0 || (twice && WEXITSTATUS(status) == 130)) << WEXITSTATUS(status);
    }
    // Stopped before the first frame: the csv sink writes the header of an empty run, whose
    // ground-truth columns (fixed by the first frame) it cannot know.
    const bool empty_run = csv == "frame,t,valid,x,y,z,yaw,qw,qx,qy,qz,markers,reproj_px\n";
    if (!empty_run) {
      EXPECT_EQ(full.compare(0, csv.size(), csv), 0) << "not a prefix of the full run:\n" << csv.substr(0, 200);
    }
    if (!csv.empty()) {
      EXPECT_EQ(csv.back(), '\n') << "the last row is cut";
    }
    if (test::lines_of(csv).size() > 1) {
      ++with_rows;
      if (twice) ++twice_with_rows;
    }
  }
  // The moments are spread over the whole run (process start included, which a loaded machine
  // stretches): some of them must come after the first rows, twice-signalled ones too.
  EXPECT_GT(with_rows, 2);
  EXPECT_GT(twice_with_rows, 0) << "a second signal must not lose the rows already produced";
}
