#include "butterworth_filter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "yolotag/errors.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/plugin.hpp"

namespace yolotag::butterworth {
namespace {

// The rate estimate from timestamps settles after this many intervals; later intervals only
// count frames missing in gaps.
constexpr std::size_t kRateWindow = 15;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

ParamSchema ButterworthFilter::schema() {
  ParamSchema s;
  s.add_int("order", 2).range(1, 8).describe("filter order (poles of the analog prototype)");
  s.add_double("cutoff_hz", 2.0)
      .range(1e-6, 1e6)
      .describe("-3 dB cutoff frequency, Hz; must be below half the sample rate");
  s.add_double("sample_hz", 0.0)
      .range(0.0, 1e6)
      .describe("sample rate, Hz; 0 estimates it from the timestamps (median frame interval)");
  s.add_enum("mode", {"causal", "zero_phase"}, "causal")
      .describe("causal: one output per input, with the filter's delay; zero_phase: "
                "forward-backward over the whole run (offline), all output at the end, no delay");
  s.add_double("max_gap_s", 0.5)
      .range(0.0, 1e6)
      .describe("gaps without a pose up to this long are bridged by linear interpolation of the "
                "input; longer ones restart the filter at steady state");
  s.add_double_list("b", {})
      .describe("explicit numerator coefficients (replaces order/cutoff_hz); needs `a`");
  s.add_double_list("a", {})
      .describe("explicit denominator: len(b) values a0..an (transfer-function form, as "
                "scipy), or len(b)-1 values a1..an of the difference equation "
                "y[n] = sum b_k x[n-k] + sum a_k y[n-k] (the prototype's published form)");
  return s;
}

void ButterworthFilter::configure(const Params& params, const StageContext& context) {
  stage_ = context.stage.empty() ? "filter" : context.stage;
  order_ = static_cast<int>(params.get_int("order"));
  cutoff_hz_ = params.get_double("cutoff_hz");
  configured_hz_ = params.get_double("sample_hz");
  zero_phase_ = params.get_string("mode") == "zero_phase";
  max_gap_s_ = params.get_double("max_gap_s");

  const std::vector<double> b = params.get_double_list("b");
  const std::vector<double> a = params.get_double_list("a");
  if (!b.empty() || !a.empty()) {
    if (b.empty()) throw ConfigError("b", "`a` is given without `b`");
    if (a.empty()) throw ConfigError("a", "`b` is given without `a`");
    TransferFunction tf;
    tf.b = b;
    if (a.size() == b.size()) {
      if (a[0] == 0.0) throw ConfigError("a", "a[0] must be non-zero");
      tf.a = a;
    } else if (a.size() + 1 == b.size()) {
      // Difference-equation feedback y[n] = ... + a1 y[n-1] + ...: the transfer function's
      // denominator is 1 - a1 z^-1 - a2 z^-2 ...
      tf.a = {1.0};
      for (double v : a) tf.a.push_back(-v);
    } else {
      throw ConfigError("a", "has " + std::to_string(a.size()) + " values; with " +
                                 std::to_string(b.size()) + " in `b` it needs " +
                                 std::to_string(b.size()) + " (a0..an) or " +
                                 std::to_string(b.size() - 1) + " (a1..an, difference form)");
    }
    try {
      IirSection check(tf);
      if (!std::isfinite(check.dc_gain())) throw std::invalid_argument("DC gain is not finite");
    } catch (const std::invalid_argument& e) {
      throw ConfigError("a", e.what());
    }
    explicit_tf_ = tf;
  } else if (configured_hz_ > 0.0 && !(cutoff_hz_ < configured_hz_ / 2.0)) {
    throw ConfigError("cutoff_hz", "cutoff " + text(cutoff_hz_) + " Hz is not below the Nyquist "
                                   "frequency " + text(configured_hz_ / 2.0) + " Hz of sample_hz " +
                                   text(configured_hz_));
  }
}

std::vector<TransferFunction> ButterworthFilter::design(double hz) const {
  if (explicit_tf_) return {*explicit_tf_};
  if (!(cutoff_hz_ < hz / 2.0)) {
    throw StageError(stage_, "cutoff " + text(cutoff_hz_) + " Hz is not below the Nyquist "
                             "frequency " + text(hz / 2.0) + " Hz of the " + text(hz) +
                             " Hz sample rate (estimated from the timestamps; set sample_hz "
                             "or lower cutoff_hz)");
  }
  return butterworth_sos(order_, cutoff_hz_ / (hz / 2.0));
}

void ButterworthFilter::observe_time(double t) {
  if (last_t_ && intervals_.size() < kRateWindow && t > *last_t_) intervals_.push_back(t - *last_t_);
  last_t_ = t;
}

double ButterworthFilter::sample_hz() {
  if (configured_hz_ > 0.0) return configured_hz_;
  if (intervals_.empty()) return 0.0;
  return 1.0 / median(intervals_);
}

ButterworthFilter::Channels ButterworthFilter::channels_of(const PoseEstimate& p,
                                                           const Channels* previous) const {
  const PoseXyzYaw v = p.xyz_yaw();
  double yaw = v.yaw;
  // Unwrap against the previous input so that crossing +-pi is not a 2 pi step.
  if (previous) yaw = (*previous)[3] + wrap_angle(v.yaw - (*previous)[3]);
  return {v.x, v.y, v.z, yaw};
}

PoseEstimate ButterworthFilter::output(const PoseEstimate& raw, const Channels& f) const {
  PoseEstimate out = raw;
  out.world_from_body = with_xyz_yaw(raw.world_from_body, {f[0], f[1], f[2], wrap_angle(f[3])});
  if (raw.covariance) {
    // White-noise approximation: the filter scales the variance of x, y, z and yaw by the
    // energy of its impulse response; roll and pitch are not filtered.
    Eigen::Matrix<double, 6, 1> d;
    const double s = std::sqrt(noise_gain_);
    d << s, s, s, 1.0, 1.0, s;
    out.covariance = d.asDiagonal() * (*raw.covariance) * d.asDiagonal();
  }
  return out;
}

ButterworthFilter::Channels ButterworthFilter::restart(const Channels& v, double t) {
  // Steady state on the first input: the output is the filter's steady response to it, which
  // is the input itself for a designed filter (DC gain 1) and g * input for explicit b, a.
  const double gain = explicit_tf_ ? IirSection(*explicit_tf_).dc_gain() : 1.0;
  started_ = true;
  last_valid_t_ = t;
  last_in_ = v;
  for (int c = 0; c < kChannels; ++c) last_out_[c] = gain * v[c];
  for (int c = 0; c < kChannels && c < static_cast<int>(cascades_.size()); ++c) {
    cascades_[c].set_steady_state(v[c]);
  }
  return last_out_;
}

std::vector<PoseEstimate> ButterworthFilter::push(const PoseEstimate& raw) {
  observe_time(raw.t);
  if (zero_phase_) {
    held_.push_back(raw);
    return {};
  }
  if (!raw.valid) return {raw};  // a gap: passed on as it is, the state waits

  if (!started_ || raw.t - last_valid_t_ > max_gap_s_) {
    return {output(raw, restart(channels_of(raw, nullptr), raw.t))};
  }
  const Channels v = channels_of(raw, &last_in_);

  // (Re)design while the rate estimate settles; a new design starts at steady state on the
  // current output, so the output does not jump.
  const double hz = sample_hz();
  if (cascades_.empty() || (configured_hz_ == 0.0 && std::abs(hz - design_hz_) > 0.01 * design_hz_)) {
    const auto sections = design(hz);
    noise_gain_ = white_noise_gain(sections, false);
    cascades_.assign(kChannels, IirCascade(sections));
    for (int c = 0; c < kChannels; ++c) cascades_[c].set_steady_output(last_out_[c]);
    design_hz_ = hz;
  }

  // Frames missing since the last pose (invalid or dropped) are filled with the straight line
  // between the last input and this one, one sample per nominal interval.
  const double dt = 1.0 / design_hz_;
  const long steps = std::max(1L, std::lround((raw.t - last_valid_t_) / dt));
  Channels out{};
  for (long i = 1; i <= steps; ++i) {
    const double f = static_cast<double>(i) / static_cast<double>(steps);
    for (int c = 0; c < kChannels; ++c) out[c] = cascades_[c].step(last_in_[c] + f * (v[c] - last_in_[c]));
  }
  last_in_ = v;
  last_out_ = out;
  last_valid_t_ = raw.t;
  return {output(raw, out)};
}

std::vector<PoseEstimate> ButterworthFilter::flush() {
  if (!zero_phase_) return {};
  return flush_zero_phase();
}

std::vector<PoseEstimate> ButterworthFilter::flush_zero_phase() {
  std::vector<PoseEstimate> out = std::move(held_);
  held_.clear();
  // Rate: configured, or the median interval of the whole run.
  double hz = configured_hz_;
  if (hz <= 0.0) {
    std::vector<double> all;
    for (std::size_t i = 1; i < out.size(); ++i) {
      if (out[i].t > out[i - 1].t) all.push_back(out[i].t - out[i - 1].t);
    }
    if (all.empty()) return out;  // fewer than two timestamps: nothing to filter
    hz = 1.0 / median(all);
  }
  const auto sections = design(hz);
  noise_gain_ = white_noise_gain(sections, true);
  const double dt = 1.0 / hz;

  // Segments of valid poses separated by gaps longer than max_gap_s; inside a segment, missing
  // samples are interpolated onto the nominal grid as in causal mode.
  std::size_t i = 0;
  while (i < out.size()) {
    if (!out[i].valid) {
      ++i;
      continue;
    }
    std::vector<std::size_t> members{i};
    std::vector<std::size_t> grid_index{0};
    std::array<std::vector<double>, kChannels> series;
    Channels prev = channels_of(out[i], nullptr);
    for (int c = 0; c < kChannels; ++c) series[c].push_back(prev[c]);
    std::size_t j = i + 1;
    for (; j < out.size(); ++j) {
      if (!out[j].valid) continue;
      const double gap = out[j].t - out[members.back()].t;
      if (gap > max_gap_s_) break;
      const Channels v = channels_of(out[j], &prev);
      const long steps = std::max(1L, std::lround(gap / dt));
      for (long k = 1; k <= steps; ++k) {
        const double f = static_cast<double>(k) / static_cast<double>(steps);
        for (int c = 0; c < kChannels; ++c) series[c].push_back(prev[c] + f * (v[c] - prev[c]));
      }
      members.push_back(j);
      grid_index.push_back(series[0].size() - 1);
      prev = v;
    }
    std::array<std::vector<double>, kChannels> filtered;
    for (int c = 0; c < kChannels; ++c) filtered[c] = filtfilt(sections, series[c]);
    for (std::size_t m = 0; m < members.size(); ++m) {
      Channels f;
      for (int c = 0; c < kChannels; ++c) f[c] = filtered[c][grid_index[m]];
      out[members[m]] = output(out[members[m]], f);
    }
    i = j;
  }
  return out;
}

}  // namespace yolotag::butterworth

YOLOTAG_PLUGIN(yolotag::butterworth::ButterworthFilter, "butterworth", yolotag::PluginKind::kFilter,
               "1.0.0", "low-pass Butterworth on x, y, z, yaw (causal or zero-phase)",
               yolotag::kNeedsNothing)
