// Test filter: non-causal by default — holds every estimate until flush() (like zero-phase
// filtering) — or causal with `hold: false`; shifts y by 1 so tests can see it ran.
#include "injected_failure.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/plugin.hpp"

namespace {
using namespace yolotag;

class HoldFilter final : public Filter {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_bool("hold", true).describe("hold every estimate until flush (false: pass each through)");
    test::InjectedFailure::declare(s);
    return s;
  }
  void configure(const Params& p, const StageContext&) override {
    hold_ = p.get_bool("hold");
    failure_.configure(p);
  }
  std::vector<PoseEstimate> push(const PoseEstimate& raw) override {
    failure_.check(pushed_++, "test filter");
    held_.push_back(raw);
    return hold_ ? std::vector<PoseEstimate>{} : flush();
  }
  std::vector<PoseEstimate> flush() override {
    for (auto& p : held_) p.world_from_body.translation().y() += 1.0;
    return std::move(held_);
  }

 private:
  bool hold_ = true;
  std::int64_t pushed_ = 0;
  std::vector<PoseEstimate> held_;
  test::InjectedFailure failure_;
};
}  // namespace

YOLOTAG_PLUGIN(HoldFilter, "test_hold_filter", yolotag::PluginKind::kFilter, "0.1.0",
               "Holds all poses until flush", yolotag::kNeedsNothing)
