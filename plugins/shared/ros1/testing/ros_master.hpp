#pragma once
// Test support for the ROS plugins: a real rosmaster (python3-rosmaster) on a free loopback
// port, and child processes (Python ROS nodes) that see it. roscpp reads ROS_MASTER_URI once
// per process, so one master serves a whole test binary: register RosMasterEnvironment in
// main() or with ::testing::AddGlobalTestEnvironment.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace yolotag::ros1::testing {

// A child process with its stdout+stderr captured to a file. The child gets SIGTERM when the
// test process dies, so a crashed test leaves no orphan behind.
class ChildProcess {
 public:
  // Throws std::runtime_error when the program cannot be started.
  explicit ChildProcess(const std::vector<std::string>& argv);
  ~ChildProcess();  // terminates the child if it still runs
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Exit code, or -1 when it did not end within `timeout` (it is then killed).
  int wait(std::chrono::milliseconds timeout);
  bool running();
  void terminate();             // SIGTERM, then SIGKILL after 2 s
  std::string output() const;   // what it printed so far
  int pid() const { return pid_; }

 private:
  int pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
  std::string log_path_;
};

class RosMaster {
 public:
  // Starts `rosmaster --core -p PORT` and waits until it accepts connections; sets
  // ROS_MASTER_URI, ROS_IP and ROS_HOME (a temp folder, for the logs) in this process's
  // environment. Throws std::runtime_error when it does not come up within 20 s.
  RosMaster();
  ~RosMaster();
  int port() const { return port_; }
  std::string uri() const;

 private:
  int port_ = 0;
  std::string home_;
  std::unique_ptr<ChildProcess> process_;
};

class RosMasterEnvironment : public ::testing::Environment {
 public:
  void SetUp() override;
  void TearDown() override;
  static RosMaster* master();

 private:
  static std::unique_ptr<RosMaster> master_;
};

// /usr/bin/python3 (Debian's, with the ROS 1 Python packages) running `script` with `args`.
std::vector<std::string> python_command(const std::string& script,
                                        const std::vector<std::string>& args = {});

// A fresh empty folder under the system temp dir, removed by the caller if it wants.
std::string make_temp_dir(const std::string& prefix);

}  // namespace yolotag::ros1::testing
