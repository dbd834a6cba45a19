#pragma once
// Runs yolotag-bebop-sim as a child process for the loopback tests: waits for its `listening`
// line, and ends it (SIGTERM, or SIGKILL to simulate a crash) when asked or when destroyed.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <poll.h>

#include <chrono>
#include <stdexcept>
#include <string>
#include <vector>

namespace bebop::testing {

// A base port for this test process, so that tests running in parallel (ctest -j) and other
// checkouts on the machine do not collide: 20000..59999 in steps of 20.
inline int port_base(int slot) { return 20000 + static_cast<int>((getpid() * 37 + slot * 20) % 40000 / 20 * 20); }

class SimProcess {
 public:
  SimProcess(const std::vector<std::string>& args) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], STDOUT_FILENO);
      ::close(out[0]);
      std::vector<char*> argv;
      static std::string bin = YOLOTAG_BINARY_DIR "/bin/yolotag-bebop-sim";
      argv.push_back(bin.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(bin.c_str(), argv.data());
      _exit(127);
    }
    ::close(out[1]);
    out_ = out[0];
    // Wait for "listening" (rendering setup takes a moment).
    std::string text;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (text.find("listening") == std::string::npos) {
      if (std::chrono::steady_clock::now() > deadline) throw std::runtime_error("yolotag-bebop-sim never said listening");
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, 100) > 0) {
        char buf[512];
        const ssize_t n = read(out_, buf, sizeof buf);
        if (n <= 0) throw std::runtime_error("yolotag-bebop-sim exited before listening: " + text);
        text.append(buf, static_cast<std::size_t>(n));
      }
    }
  }
  ~SimProcess() { stop(SIGTERM); }
  // Returns the exit status (or -1 when already stopped).
  int stop(int sig) {
    if (pid_ <= 0) return -1;
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    ::close(out_);
    return status;
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
};

}  // namespace bebop::testing
