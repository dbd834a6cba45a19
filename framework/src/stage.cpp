#include "yolotag/detector.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/solver.hpp"
#include "yolotag/source.hpp"

namespace yolotag {

// Out-of-line destructors: the interfaces' type_info lives in libyolotag alone, so
// dynamic_cast works across dlopen()ed plugins.
Stage::~Stage() = default;
Source::~Source() = default;
Detector::~Detector() = default;
Solver::~Solver() = default;
Filter::~Filter() = default;
Sink::~Sink() = default;

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::kSource: return "source";
    case PluginKind::kDetector: return "detector";
    case PluginKind::kSolver: return "solver";
    case PluginKind::kFilter: return "filter";
    case PluginKind::kSink: return "sink";
  }
  return "unknown";
}

}  // namespace yolotag
