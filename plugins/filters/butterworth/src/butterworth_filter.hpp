#pragma once
// The `butterworth` filter stage: a low-pass Butterworth on x, y, z and unwrapped yaw of the
// body pose (roll and pitch pass through), causal or zero-phase. See README.md for the rules.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "iir_cascade.hpp"
#include "yolotag/filter.hpp"
#include "yolotag/params.hpp"

namespace yolotag::butterworth {

class ButterworthFilter final : public Filter {
 public:
  static ParamSchema schema();
  void configure(const Params& params, const StageContext& context) override;
  std::vector<PoseEstimate> push(const PoseEstimate& raw) override;
  std::vector<PoseEstimate> flush() override;

 private:
  static constexpr int kChannels = 4;  // x, y, z, unwrapped yaw
  using Channels = std::array<double, kChannels>;

  std::vector<TransferFunction> design(double sample_hz) const;
  double sample_hz();             // the rate in use: configured, or from the intervals so far
  void observe_time(double t);    // collects intervals for the rate estimate
  Channels channels_of(const PoseEstimate& p, const Channels* previous) const;
  PoseEstimate output(const PoseEstimate& raw, const Channels& filtered) const;
  Channels restart(const Channels& v, double t);  // returns the first output
  std::vector<PoseEstimate> flush_zero_phase();

  // configuration
  int order_ = 2;
  double cutoff_hz_ = 2.0;
  double configured_hz_ = 0.0;  // 0: from the timestamps
  bool zero_phase_ = false;
  double max_gap_s_ = 0.5;
  std::optional<TransferFunction> explicit_tf_;
  std::string stage_ = "filter";

  // rate estimate from timestamps
  std::optional<double> last_t_;
  std::vector<double> intervals_;
  double design_hz_ = 0.0;  // rate the running cascades were designed for
  double noise_gain_ = 1.0;

  // causal state
  std::vector<IirCascade> cascades_;  // one per channel
  bool started_ = false;
  double last_valid_t_ = 0.0;
  Channels last_in_{}, last_out_{};

  // zero-phase: everything is held until flush
  std::vector<PoseEstimate> held_;
};

}  // namespace yolotag::butterworth
