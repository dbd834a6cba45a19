#pragma once
// Base of the five stage interfaces. Each kind has the same small lifecycle:
//   configure(params, context)  once, before the run; throw ConfigError for bad parameters
//   the per-item call           once per frame, from one thread, in frame order
//   close()                     once at the end (end of input, error or SIGINT): flush here
// A stage never sees two threads at once, so it needs no locking of its own.

#include "yolotag/params.hpp"
#include "yolotag/stage_context.hpp"

namespace yolotag {

enum class PluginKind : unsigned { kSource = 0, kDetector = 1, kSolver = 2, kFilter = 3, kSink = 4 };
const char* to_string(PluginKind kind);

class Stage {
 public:
  virtual ~Stage();
  virtual void configure(const Params& params, const StageContext& context) = 0;
  virtual void close() {}
};

}  // namespace yolotag
