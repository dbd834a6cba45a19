// The `none` filter: raw poses pass through unchanged. The A/B baseline against which every
// smoothing filter is measured, and the explicit way to say "no filtering" in a pipeline.
#include "yolotag/filter.hpp"
#include "yolotag/plugin.hpp"

namespace {

class NoneFilter final : public yolotag::Filter {
 public:
  static yolotag::ParamSchema schema() { return {}; }
  void configure(const yolotag::Params&, const yolotag::StageContext&) override {}
  std::vector<yolotag::PoseEstimate> push(const yolotag::PoseEstimate& raw) override { return {raw}; }
};

}  // namespace

YOLOTAG_PLUGIN(NoneFilter, "none", yolotag::PluginKind::kFilter, "1.0.0",
               "Passes poses through unchanged", yolotag::kNeedsNothing)
