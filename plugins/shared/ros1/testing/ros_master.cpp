#include "ros_master.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <ros/ros.h>

namespace yolotag::ros1::testing {

namespace fs = std::filesystem;

std::string make_temp_dir(const std::string& prefix) {
  std::string templ = (fs::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + templ);
  return templ;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv) {
  static int counter = 0;
  log_path_ = (fs::temp_directory_path() /
               ("yolotag_child_" + std::to_string(getpid()) + "_" + std::to_string(counter++) + ".log"))
                  .string();
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // Child: die with the parent, own process group, output to the log file.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    setpgid(0, 0);
    int fd = open(log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    _exit(127);
  }
}

ChildProcess::~ChildProcess() {
  if (running()) terminate();
  std::error_code ec;
  fs::remove(log_path_, ec);
}

bool ChildProcess::running() {
  if (reaped_ || pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return false;
  }
  return r == 0;
}

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() > deadline) {
      terminate();
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status_;
}

void ChildProcess::terminate() {
  if (!running()) return;
  kill(pid_, SIGTERM);
  for (int i = 0; i < 100 && running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (running()) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    status_ = 137;
  }
}

std::string ChildProcess::output() const {
  std::ifstream in(log_path_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

int free_port() {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    if (fd >= 0) close(fd);
    throw std::runtime_error("cannot bind a loopback socket to find a free port");
  }
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  close(fd);
  return ntohs(addr.sin_port);
}

bool port_open(int port) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  close(fd);
  return ok;
}

}  // namespace

RosMaster::RosMaster() {
  port_ = free_port();
  home_ = make_temp_dir("yolotag_ros_home_");
  setenv("ROS_MASTER_URI", uri().c_str(), 1);
  setenv("ROS_IP", "127.0.0.1", 1);  // nodes advertise loopback, whatever the hostname is
  unsetenv("ROS_HOSTNAME");
  setenv("ROS_HOME", home_.c_str(), 1);
  process_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{"rosmaster", "--core", "-p", std::to_string(port_)});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!port_open(port_)) {
    if (!process_->running()) {
      throw std::runtime_error("rosmaster exited before listening on port " +
                               std::to_string(port_) + ": " + process_->output());
    }
    if (std::chrono::steady_clock::now() > deadline) {
      throw std::runtime_error("rosmaster did not listen on port " + std::to_string(port_) +
                               " within 20 s: " + process_->output());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

RosMaster::~RosMaster() {
  process_.reset();  // SIGTERM, SIGKILL if it lingers
  std::error_code ec;
  fs::remove_all(home_, ec);
}

std::string RosMaster::uri() const { return "http://127.0.0.1:" + std::to_string(port_) + "/"; }

std::unique_ptr<RosMaster> RosMasterEnvironment::master_;

void RosMasterEnvironment::SetUp() { master_ = std::make_unique<RosMaster>(); }
void RosMasterEnvironment::TearDown() {
  // Unregister this process's publishers and subscribers while the master still answers.
  if (ros::isStarted()) ros::shutdown();
  master_.reset();
}
RosMaster* RosMasterEnvironment::master() { return master_.get(); }

std::vector<std::string> python_command(const std::string& script,
                                        const std::vector<std::string>& args) {
  std::vector<std::string> cmd{"/usr/bin/python3", "-u", script};
  cmd.insert(cmd.end(), args.begin(), args.end());
  return cmd;
}

}  // namespace yolotag::ros1::testing
