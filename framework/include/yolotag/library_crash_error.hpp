#pragma once
// The plugin-load error of a library that kills whoever loads it.
//
// PluginLibrary::open / open_all (and so PluginRegistry::scan) first load a file that is not
// yet loaded in this process in a forked probe process, with the same steps (dlopen, the
// descriptors, every schema()); only when the probe comes back is the file loaded here. So a
// library whose static constructor (or that of a library it pulls in), descriptor function or
// schema() aborts, segfaults, calls exit() or does not return is this error, naming the file
// and how the probe ended, and every other plugin still loads. The probe waits at most
// $YOLOTAG_PLUGIN_LOAD_TIMEOUT_S seconds (default 30). Because it forks, open plugins before
// starting threads: a lock another thread held at the fork could block the probe until that
// limit. A library's static constructors run twice (probe, then here): they must not have
// side effects beyond this process.

#include "yolotag/errors.hpp"

namespace yolotag {

// reason(): "crashed while loading (SIGABRT); its last output: ...", "called exit(3) while
// loading", "hung while loading: no answer within 30 s (killed ...)". The library was never
// loaded into this process.
class LibraryCrashError : public PluginLoadError {
 public:
  ~LibraryCrashError() override;
  using PluginLoadError::PluginLoadError;
};

}  // namespace yolotag
