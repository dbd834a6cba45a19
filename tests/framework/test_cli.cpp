// yolotag-run as users run it: exit codes, --validate, --describe, --list-plugins,
// --stats-json, and SIGINT in the middle of a run.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <sys/stat.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "test_util.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

extern char** environ;

namespace {
std::string run_cmd(const std::string& args) {
  return test::yolotag_run() + " --plugin-path " + TEST_PLUGIN_DIR + " " + args;
}
}  // namespace

TEST(Cli, BadPipelineExitsTwoAndPrintsEveryProblem) {
  const auto r = test::run_command(run_cmd(std::string(BAD_PIPELINE_DIR) + "/many_errors.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("4 problems"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("many_errors.yaml:9:13: detector.decimate"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("many_errors.yaml:13:5: sinks.0.pat"), std::string::npos) << r.output;
}

TEST(Cli, MissingPipelineFileIsAConfigurationError) {
  const auto r = test::run_command(run_cmd("/nonexistent/pipeline.yaml"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("/nonexistent/pipeline.yaml: no such file"), std::string::npos) << r.output;
}

TEST(Cli, ValidatePrintsTheResolvedPipelineAndRunsNothing) {
  const fs::path dir = test::fresh_dir("cli_validate");
  test::write_file(dir / "p.yaml", "source: {plugin: test_source}\nsinks: [{plugin: csv, path: out.csv}]\n");
  const auto r = test::run_command(run_cmd((dir / "p.yaml").string() + " --validate --set source.count=3"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("count: 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fps: 30"), std::string::npos) << "defaults filled in: " << r.output;
  EXPECT_NE(r.output.find((dir / "out.csv").string()), std::string::npos) << "paths resolved: " << r.output;
  EXPECT_FALSE(fs::exists(dir / "out.csv")) << "--validate must not run the pipeline";
}

TEST(Cli, DescribeAndListPlugins) {
  auto r = test::run_command(run_cmd("--describe csv"));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("detections_path: path, optional"), std::string::npos) << r.output;
  r = test::run_command(run_cmd("--describe test_detector"));
  EXPECT_NE(r.output.find("decimate: int in [1, 8], default 2"), std::string::npos) << r.output;
  r = test::run_command(run_cmd("--list-plugins"));
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"camera", "csv", "none", "test_source"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name << " missing from\n" << r.output;
  r = test::run_command(run_cmd("--describe nosuchplugin"));
  EXPECT_EQ(r.exit_code, 2);
}

// Issue 13: a plugin library whose constructor aborts took down even --validate. The libraries
// that abort, segfault, call exit() or hang while loading are named; everything else works.
TEST(Cli, APluginLibraryThatDiesWhileLoadingStopsNeitherValidateNorListNorARun) {
  const fs::path dir = test::fresh_dir("cli_dies_on_load");
  test::write_file(dir / "p.yaml", "source: {plugin: test_source, count: 5}\nsinks: [{plugin: csv, path: out.csv}]\n");
  const std::string dying = std::string(FIXTURE_DIR) + "/dies_on_load";
  // In the ASan tree the sanitizer's SEGV handler is installed here too: the probe resets the
  // fault signals, so the loader sees the signal a user's build sees.
  const std::string env = "YOLOTAG_PLUGIN_LOAD_TIMEOUT_S=1 ";
  auto r = test::run_command(env + run_cmd("--plugin-path " + dying + " --list-plugins"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(dying + "/dies_on_load_abort.so: crashed while loading (SIGABRT)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dying + "/dies_on_load_segfault.so: crashed while loading (SIGSEGV)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dying + "/dies_on_load_exit.so: called exit(3) while loading"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(dying + "/dies_on_load_hang.so: hung while loading"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("yolotag_sink_csv.so"), std::string::npos) << "the good plugins are listed: " << r.output;
  r = test::run_command(env + run_cmd("--plugin-path " + dying + " " + (dir / "p.yaml").string() + " --validate"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("count: 5"), std::string::npos) << r.output;
  r = test::run_command(env + run_cmd("--plugin-path " + dying + " " + (dir / "p.yaml").string() + " --quiet"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::lines_of(test::read_file(dir / "out.csv")).size(), 6u) << r.output;

  // One that would replace a plugin the pipeline needs stays an error, naming it and how it died.
  const fs::path shadow = dir / "shadow";
  fs::create_directories(shadow);
  fs::copy_file(dying + "/dies_on_load_abort.so", shadow / "yolotag_sink_csv.so");
  r = test::run_command(run_cmd("--plugin-path " + shadow.string() + " " + (dir / "p.yaml").string() + " --validate"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("plugin 'csv': " + (shadow / "yolotag_sink_csv.so").string() + " failed to load"),
            std::string::npos) << r.output;
  EXPECT_NE(r.output.find("crashed while loading (SIGABRT)"), std::string::npos) << r.output;
}

TEST(Cli, RuntimeErrorExitsOneAndKeepsRows) {
  const fs::path dir = test::fresh_dir("cli_runtime_error");
  test::write_file(dir / "p.yaml", "source: {plugin: test_source, count: 100, fail_at: 40}\nsinks: [{plugin: csv, path: out.csv}]\n");
  const auto r = test::run_command(run_cmd((dir / "p.yaml").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("simulated damage at frame 40"), std::string::npos) << r.output;
  EXPECT_EQ(test::lines_of(test::read_file(dir / "out.csv")).size(), 41u);
}

TEST(Cli, SigintMidRunLeavesEveryCsvRowWhole) {
  const fs::path dir = test::fresh_dir("cli_sigint");
  const fs::path ready = dir / "ready";
  test::write_file(dir / "p.yaml",
                   "source: {plugin: test_source, count: 1000000, sleep_ms: 0.05, ready_after: 200, ready_file: " +
                       ready.string() + "}\n"
                   "detector: {plugin: test_detector}\n"
                   "sinks: [{plugin: csv, path: out.csv, detections_path: det.csv}]\n");
  const std::string exe = test::yolotag_run(), plugin_dir = TEST_PLUGIN_DIR, pipeline = (dir / "p.yaml").string(),
                    stats = (dir / "stats.json").string();
  std::vector<std::string> args{exe, "--plugin-path", plugin_dir, pipeline, "--quiet", "--stats-json", stats};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  for (int i = 0; i < 6000 && !fs::exists(ready); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(ready)) << "the run never got going";
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of ending cleanly";
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string json = test::read_file(stats);
  EXPECT_NE(json.find("\"interrupted\": true"), std::string::npos) << json;
  const std::string frames_field = "\"frames\": ";
  const std::size_t frames = std::stoul(json.substr(json.find(frames_field) + frames_field.size()));
  EXPECT_GE(frames, 200u);
  EXPECT_LT(frames, 1000000u) << "the run must stop at the signal, not at the end of input";
  const std::string csv = test::read_file(dir / "out.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  const auto rows = test::lines_of(csv);
  EXPECT_EQ(rows.size(), frames + 1);
  for (const auto& row : rows) ASSERT_EQ(test::field_count(row), 17u) << row;
  const auto det_rows = test::lines_of(test::read_file(dir / "det.csv"));
  EXPECT_EQ(det_rows.size(), frames + 1) << "one detection per frame";
  for (const auto& row : det_rows) ASSERT_EQ(test::field_count(row), 12u) << row;
}

TEST(Cli, ProgressLineOnATerminalOnlyAndQuietHidesIt) {
  const fs::path dir = test::fresh_dir("cli_progress");
  test::write_file(dir / "p.yaml",
                   "source: {plugin: test_source, count: 400, sleep_ms: 2}\nsinks: [{plugin: csv, path: out.csv}]\n");
  const std::string run = run_cmd((dir / "p.yaml").string());
  // `script` gives the command a pseudo-terminal, as a user's shell would.
  auto tty = test::run_command("script -qec '" + run + "' /dev/null");
  EXPECT_EQ(tty.exit_code, 0) << tty.output;
  EXPECT_NE(tty.output.find("/400 frames"), std::string::npos) << tty.output;
  EXPECT_NE(tty.output.find("ETA"), std::string::npos) << tty.output;
  auto quiet = test::run_command("script -qec '" + run + " --quiet' /dev/null");
  EXPECT_EQ(quiet.output.find("ETA"), std::string::npos) << quiet.output;
  auto piped = test::run_command(run);  // not a terminal
  EXPECT_EQ(piped.output.find("ETA"), std::string::npos) << piped.output;
  EXPECT_NE(piped.output.find("400 frames in"), std::string::npos) << "the summary is always printed: " << piped.output;
}

TEST(Cli, ACsvSinkOnAFullDiskExitsOneAtOnceNamingTheSink) {
  const fs::path dir = test::fresh_dir("cli_full_disk");
  // 10^8 frames would take minutes: the run must end as soon as the sink fails.
  test::write_file(dir / "p.yaml", "source: {plugin: test_source, count: 100000000}\n"
                                   "sinks: [{plugin: csv, path: out.csv}]\n");
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = test::run_command(run_cmd((dir / "p.yaml").string() + " --quiet --set sinks.0.path=/dev/full"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // Process start and the plugin scan (every plugin library, ROS ones included) take most of
  // it; the runner's own one-second bound is tested in test_stage_failures.cpp.
  EXPECT_LT(seconds, 5.0) << "10^8 frames take minutes: the run did not stop at the failure";
  EXPECT_NE(r.output.find("error: sinks.0 (csv): write to /dev/full failed"), std::string::npos) << r.output;
}

TEST(Cli, StatsJsonOnAFullDiskIsAnError) {
  const fs::path dir = test::fresh_dir("cli_stats_full");
  test::write_file(dir / "p.yaml", "source: {plugin: test_source, count: 5}\n"
                                   "sinks: [{plugin: csv, path: out.csv}]\n");
  const auto r = test::run_command(run_cmd((dir / "p.yaml").string() + " --quiet --stats-json /dev/full"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("error: cannot write /dev/full"), std::string::npos) << r.output;
  EXPECT_EQ(test::lines_of(test::read_file(dir / "out.csv")).size(), 6u) << "the run's own output is kept";
}

// Issue 15 point 7: a live frame's latency counts from its arrival (Frame::received, the bebop
// source's last RTP packet), not from when the source handed it out, and --stats-json says so.
TEST(Cli, StatsJsonLatencyCountsFromTheFramesArrivalWhenTheSourceKnowsIt) {
  const fs::path dir = test::fresh_dir("cli_latency_received");
  auto latency_median = [&](const std::string& source_params) {
    test::write_file(dir / "p.yaml", "source: {plugin: test_source, count: 60, live: true, sleep_ms: 1" +
                                         source_params + "}\nsinks: [{plugin: csv, path: out.csv}]\n");
    const auto r = test::run_command(run_cmd((dir / "p.yaml").string() + " --quiet --stats-json " +
                                             (dir / "stats.json").string()));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string json = test::read_file(dir / "stats.json");
    const std::string key = "\"latency_median_ms\": ";
    const std::size_t at = json.find(key);
    EXPECT_NE(at, std::string::npos) << json;
    EXPECT_NE(json.find("\"latency_p95_ms\": "), std::string::npos) << json;
    return at == std::string::npos ? -1.0 : std::stod(json.substr(at + key.size()));
  };
  const double from_output = latency_median("");
  const double from_arrival = latency_median(", received_ago_ms: 40");
  EXPECT_GE(from_output, 0.0);
  EXPECT_LT(from_output, 30.0) << "an empty chain takes far less than 30 ms";
  EXPECT_GE(from_arrival, 40.0) << "latency must include the 40 ms since the frame's last byte arrived";
  EXPECT_LT(from_arrival, 40.0 + 30.0);
}

// Issue 13 findings: what is not a pipeline file is named as such, at once.
TEST(Cli, ADirectoryAFifoAndAHugeFileAreRefusedWithWhatTheyAre) {
  const fs::path dir = test::fresh_dir("cli_not_a_file");
  // Time bounds are set beyond the time the runner takes to start at all (loading the plugins).
  const double startup = test::runner_startup_s();
  auto r = test::run_command(run_cmd(dir.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir.string() + ": is a directory, not a YAML file"), std::string::npos) << r.output;
  const fs::path fifo = dir / "fifo.yaml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // Opening a FIFO would block.
  r = test::run_command("timeout " + std::to_string(static_cast<int>(startup + 10)) + " " + run_cmd(fifo.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is not a regular file (a FIFO"), std::string::npos) << r.output;
  // 50 MB took 65 s and 5 GB before; now the size is checked before reading.
  {
    std::ofstream big(dir / "big.yaml", std::ios::binary);
    const std::string line = "- {plugin: csv, path: out.csv}\n";
    for (std::size_t written = 0; written < 50u << 20; written += line.size()) big << line;
  }
  const auto t0 = std::chrono::steady_clock::now();
  r = test::run_command(run_cmd((dir / "big.yaml").string() + " --validate"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a pipeline, calibration or map file is at most 1048576 bytes"), std::string::npos) << r.output;
  EXPECT_LT(seconds, startup + 5.0) << "startup " << startup << " s";
  // Nested aliases ("billion laughs"): a small file that expands to 10^9 nodes.
  std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i)
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + [&] {
      std::string l;
      for (int k = 0; k < 10; ++k) l += (k ? ", *a" : "*a") + std::to_string(i - 1);
      return l;
    }() + "]\n";
  test::write_file(dir / "laughs.yaml", laughs + "source: {plugin: test_source}\nsinks: [{plugin: csv, path: o.csv}]\n");
  const auto t1 = std::chrono::steady_clock::now();
  r = test::run_command("timeout 60 " + run_cmd((dir / "laughs.yaml").string() + " --validate"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("more than 1000000 YAML nodes"), std::string::npos) << r.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), startup + 10.0);
}

// Issue 13 finding: --stats-json onto the pipeline (or the map, or a sink's file) destroyed it.
TEST(Cli, StatsJsonOntoAnInputOrAnOutputIsRefusedBeforeTheRun) {
  const fs::path dir = test::fresh_dir("cli_stats_collision");
  const std::string pipeline = "source: {plugin: test_source, count: 5}\nsinks: [{plugin: csv, path: out.csv}]\n";
  test::write_file(dir / "p.yaml", pipeline);
  test::write_file(dir / "out.csv", "previous run\n");
  auto r = test::run_command(run_cmd((dir / "p.yaml").string() + " --quiet --stats-json " + (dir / "p.yaml").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--stats-json: is this pipeline file"), std::string::npos) << r.output;
  EXPECT_EQ(test::read_file(dir / "p.yaml"), pipeline);
  EXPECT_EQ(test::read_file(dir / "out.csv"), "previous run\n") << "nothing ran";
  r = test::run_command(run_cmd((dir / "p.yaml").string() + " --quiet --stats-json " + (dir / "out.csv").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--stats-json: is also sinks.0.path"), std::string::npos) << r.output;
}

// Issue 13 finding: a sink on /dev/stdout piped to `head` died of SIGPIPE with no statistics.
TEST(Cli, ASinkOnAClosedPipeEndsTheRunWithAnErrorAndTheStatistics) {
  const fs::path dir = test::fresh_dir("cli_sigpipe");
  test::write_file(dir / "p.yaml", "source: {plugin: test_source, count: 100000000}\n"
                                   "sinks: [{plugin: csv, path: /dev/stdout}]\n");
  const std::string err = (dir / "stderr.txt").string();
  const auto r = test::run_command("bash -c 'set -o pipefail; " + run_cmd((dir / "p.yaml").string()) + " --quiet 2>" +
                                   err + " | head -3 > /dev/null; echo \"rc ${PIPESTATUS[0]}\"'");
  EXPECT_NE(r.output.find("rc 1"), std::string::npos) << "exit 1, not death by SIGPIPE (141): " << r.output;
  const std::string stderr_text = test::read_file(err);
  EXPECT_NE(stderr_text.find("sinks.0 (csv): write to /dev/stdout failed"), std::string::npos) << stderr_text;
  EXPECT_NE(stderr_text.find("frames in"), std::string::npos) << "the statistics are printed: " << stderr_text;
}
