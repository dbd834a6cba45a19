#include "plugin_probe.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace yolotag::detail {

namespace {

const char* signal_name(int sig) {
  switch (sig) {
    case SIGABRT: return "SIGABRT";
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGTRAP: return "SIGTRAP";
    case SIGSYS: return "SIGSYS";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGPIPE: return "SIGPIPE";
    case SIGALRM: return "SIGALRM";
    case SIGXCPU: return "SIGXCPU";
    case SIGXFSZ: return "SIGXFSZ";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    default: return nullptr;
  }
}

// The last lines of what the child wrote to stderr, on one line, at most ~300 characters.
std::string output_tail(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '\r')) text.pop_back();
  if (text.empty()) return "";
  constexpr std::size_t kMax = 300;
  if (text.size() > kMax) text = "..." + text.substr(text.size() - kMax);
  for (char& c : text)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  return "; its last output: " + text;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// In the child: never returns. Loads items first..count-1 in order and writes one byte on
// `report` after each that came back (returned or threw: either way the library's own code ran
// to its end without killing the process).
[[noreturn]] void child(std::size_t first, std::size_t count, const std::function<void(std::size_t)>& load,
                        int report, int err) {
  // A crashing library must not leave a core file or keep systemd-coredump busy.
  struct rlimit no_core {0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  // The parent loads the library again: what it prints at load would appear twice.
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null >= 0) ::dup2(null, STDOUT_FILENO);
  ::dup2(err, STDERR_FILENO);
  // Signals the parent ignores would stay ignored here; a dying library must die visibly.
  std::signal(SIGPIPE, SIG_DFL);
  // The host may have its own handlers for the fault signals (a crash reporter; a sanitizer,
  // which turns a SIGSEGV into exit(86)): the probe must report how the library dies, not how
  // the host's handler ends the process.
  for (const int fault : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(fault, SIG_DFL);
  for (std::size_t i = first; i < count; ++i) {
    try {
      load(i);
    } catch (...) {
    }
    const char ok = 'k';
    while (::write(report, &ok, 1) < 0 && errno == EINTR) {
    }
  }
  // _exit: no atexit handlers, no static destructors, no stdio flush of the parent's copies.
  std::_Exit(0);
}

// How one probe process ended: `done` items came back; if fewer than asked, `failure` says how
// the item after them killed it.
struct ChildEnd {
  std::size_t done = 0;
  std::string failure;
};

ChildEnd run_child(std::size_t first, std::size_t count, const std::function<void(std::size_t)>& load,
                   std::chrono::milliseconds timeout) {
  const std::size_t asked = count - first;
  int report[2] = {-1, -1}, err[2] = {-1, -1};
  if (::pipe2(report, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) {
    close_fd(report[0]), close_fd(report[1]);
    // No pipes (fd limit): loading without the probe is what the runtime did before it.
    return {asked, ""};
  }
  // The child inherits unwritten stdio buffers; it never flushes them (_Exit), but a library
  // that calls exit() would: flush here so nothing is printed twice.
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    close_fd(report[0]), close_fd(report[1]), close_fd(err[0]), close_fd(err[1]);
    return {asked, ""};  // as above: cannot probe, load as before
  }
  if (pid == 0) {
    ::close(report[0]);
    ::close(err[0]);
    child(first, count, load, report[1], err[1]);
  }
  close_fd(report[1]);
  close_fd(err[1]);

  // Count the child's words until its report pipe ends, while reading its stderr (so a chatty
  // library cannot block on a full pipe). The time limit is per item.
  std::size_t done = 0;
  bool timed_out = false;
  std::string errors;  // since the last item that came back
  auto deadline = std::chrono::steady_clock::now() + timeout;
  while (report[0] >= 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd fds[2] = {{report[0], POLLIN, 0}, {err[0], POLLIN, 0}};
    const int n = ::poll(fds, err[0] >= 0 ? 2 : 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (n < 0 && errno != EINTR) break;
    if (n <= 0) continue;
    char buf[4096];
    if (err[0] >= 0 && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t got = ::read(err[0], buf, sizeof buf);
      if (got > 0) {
        errors.append(buf, static_cast<std::size_t>(got));
        if (errors.size() > 16384) errors.erase(0, errors.size() - 8192);
      } else if (got == 0 || errno != EINTR) {
        close_fd(err[0]);
      }
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t got = ::read(report[0], buf, sizeof buf);
      if (got > 0) {
        done += static_cast<std::size_t>(got);
        errors.clear();
        deadline = std::chrono::steady_clock::now() + timeout;
      } else if (got == 0 || errno != EINTR) {
        close_fd(report[0]);  // the child is gone
      }
    }
  }
  if (timed_out) ::kill(pid, SIGKILL);
  // Whatever the child printed before it died is in the pipe already.
  if (err[0] >= 0 && !timed_out) {
    const int flags = ::fcntl(err[0], F_GETFL);
    ::fcntl(err[0], F_SETFL, flags | O_NONBLOCK);
    char buf[4096];
    ssize_t got;
    while ((got = ::read(err[0], buf, sizeof buf)) > 0) errors.append(buf, static_cast<std::size_t>(got));
  }
  close_fd(report[0]);
  close_fd(err[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }

  if (done >= asked) return {asked, ""};
  if (timed_out) {
    char limit[64];
    std::snprintf(limit, sizeof limit, "%g s", static_cast<double>(timeout.count()) / 1000.0);
    return {done, std::string("hung while loading: no answer within ") + limit +
                      " (killed; the limit is $YOLOTAG_PLUGIN_LOAD_TIMEOUT_S)" + output_tail(errors)};
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = signal_name(sig);
    const std::string what = name ? name : "signal " + std::to_string(sig);
    return {done, "crashed while loading (" + what + ")" + output_tail(errors)};
  }
  if (WIFEXITED(status))
    return {done, "called exit(" + std::to_string(WEXITSTATUS(status)) + ") while loading" + output_tail(errors)};
  return {done, "ended abnormally while loading" + output_tail(errors)};
}

}  // namespace

std::chrono::milliseconds probe_timeout() {
  if (const char* env = std::getenv("YOLOTAG_PLUGIN_LOAD_TIMEOUT_S")) {
    char* end = nullptr;
    const double s = std::strtod(env, &end);
    if (end != env && *end == '\0' && s > 0 && s < 86400) return std::chrono::milliseconds(static_cast<long long>(s * 1000));
  }
  return std::chrono::seconds(30);
}

bool already_loaded(const std::filesystem::path& file) {
  void* h = dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_LOCAL);
  if (h == nullptr) return false;
  dlclose(h);  // RTLD_NOLOAD took a reference: give it back
  return true;
}

std::vector<std::string> probe_each(std::size_t count, const std::function<void(std::size_t)>& load,
                                    std::chrono::milliseconds timeout) {
  std::vector<std::string> failures(count);
  std::size_t next = 0;
  while (next < count) {
    const ChildEnd end = run_child(next, count, load, timeout);
    next += end.done;
    if (next >= count) break;
    failures[next] = end.failure;  // this one killed the probe: go on after it in a fresh one
    ++next;
  }
  return failures;
}

}  // namespace yolotag::detail
