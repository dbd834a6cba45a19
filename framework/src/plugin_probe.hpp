#pragma once
// Loading a plugin library runs code nobody has checked: its static constructors (and those of
// the libraries it pulls in), its descriptor function, its schema(). If that code aborts,
// segfaults, calls exit() or never returns, it does so inside the caller, so one broken library
// in a plugin folder would take down every command that scans the folder (--validate and
// --list-plugins included). probe_each() runs the loads first in a forked child and says how
// the child ended; only a library whose probe came back is loaded into the caller.

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace yolotag::detail {

// Runs load(0), load(1), ... load(count - 1) in order in a forked child (one child for all: the
// libraries they share are loaded once), with the child's stdout discarded and its stderr kept
// (the tail goes into the message). Returns, for each item, "" when `load` came back (returned
// or threw: an ordinary load error, which the caller meets again when it loads the file
// itself), else why the child died at it, e.g. "crashed while loading (SIGABRT); its last
// output: ...", "called exit(3) while loading", "hung while loading: no answer within 30 s
// (killed ...)"; after such an item a fresh child goes on with the next. `timeout` is per item.
// Fork-based: call it while the process has one thread (the CLI and the tests scan before any
// stage starts); with other threads running, the child may block on a lock one of them held
// at the fork, which ends as a "hung" report after `timeout`, never as a hang of the caller.
std::vector<std::string> probe_each(std::size_t count, const std::function<void(std::size_t)>& load,
                                    std::chrono::milliseconds timeout);

// While one lives on this thread, PluginLibrary::open / open_all load without a probe (the
// caller probed the file already, or this is the probe process).
class SkipProbe {
 public:
  SkipProbe();
  ~SkipProbe();
  SkipProbe(const SkipProbe&) = delete;
  SkipProbe& operator=(const SkipProbe&) = delete;
  static bool active();
};

// The probe's time limit: $YOLOTAG_PLUGIN_LOAD_TIMEOUT_S seconds if set (> 0), else 30 s.
std::chrono::milliseconds probe_timeout();

// True when `file` is already loaded in this process (its constructors ran here already, so
// a probe would learn nothing and is skipped).
bool already_loaded(const std::filesystem::path& file);

}  // namespace yolotag::detail
