// Test filter: non-causal, holds every estimate until flush() (like zero-phase filtering), and
// shifts y by 1 so tests can see it ran.
#include "yolotag/filter.hpp"
#include "yolotag/plugin.hpp"

namespace {
using namespace yolotag;

class HoldFilter final : public Filter {
 public:
  static ParamSchema schema() { return {}; }
  void configure(const Params&, const StageContext&) override {}
  std::vector<PoseEstimate> push(const PoseEstimate& raw) override {
    held_.push_back(raw);
    return {};
  }
  std::vector<PoseEstimate> flush() override {
    for (auto& p : held_) p.world_from_body.translation().y() += 1.0;
    return std::move(held_);
  }

 private:
  std::vector<PoseEstimate> held_;
};
}  // namespace

YOLOTAG_PLUGIN(HoldFilter, "test_hold_filter", yolotag::PluginKind::kFilter, "0.1.0",
               "Holds all poses until flush", yolotag::kNeedsNothing)
