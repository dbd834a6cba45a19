// Test sink that only counts; for the runner-overhead benchmark, so file I/O does not hide
// the runtime's own cost.
#include "yolotag/plugin.hpp"
#include "yolotag/sink.hpp"

namespace {
using namespace yolotag;

class NullSink final : public Sink {
 public:
  static ParamSchema schema() { return {}; }
  void configure(const Params&, const StageContext&) override {}
  void write(const FrameResult& r) override { last_ = r.index; }

 private:
  std::uint64_t last_ = 0;
};
}  // namespace

YOLOTAG_PLUGIN(NullSink, "test_null_sink", yolotag::PluginKind::kSink, "0.1.0",
               "Discards results", yolotag::kNeedsNothing)
