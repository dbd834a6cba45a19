// The `epnp` solver: the shared PnP machinery (plugins/solvers/pnp_common) with the
// EPNP method. See README.md.

#include <memory>

#include "pnp_solver.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/solver.hpp"

namespace yolotag::pnp {
namespace {

class EpnpSolver final : public Solver {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    add_common_params(s, /*planar=*/false);
    return s;
  }
  void configure(const Params& params, const StageContext& context) override {
    core_ = std::make_unique<PnpSolver>(read_options(params, Method::kEpnp), context);
  }
  PoseEstimate solve(const Frame& frame, const std::vector<Detection>& detections) override {
    return core_->solve(frame.t, detections);
  }

 private:
  std::unique_ptr<PnpSolver> core_;
};

}  // namespace
}  // namespace yolotag::pnp

YOLOTAG_PLUGIN(yolotag::pnp::EpnpSolver, "epnp", yolotag::PluginKind::kSolver, "1.0.0",
               "one EPnP solve over all map markers' corners (+ LM, consensus, gating, covariance)",
               yolotag::kNeedsCamera | yolotag::kNeedsMap)
