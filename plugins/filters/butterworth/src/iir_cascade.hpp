#pragma once
// Running an IIR filter: cascaded sections in direct form II transposed, a steady-state start
// (the filter behaves as if the first input had always been there: no transient from zero),
// and forward-backward (zero-phase) filtering with scipy.signal.sosfiltfilt's edge handling.

#include <vector>

#include "iir_design.hpp"

namespace yolotag::butterworth {

// One section of any order, direct form II transposed.
class IirSection {
 public:
  explicit IirSection(TransferFunction tf);  // normalises by a[0]; throws on a[0] == 0
  double step(double x);
  // State that makes the output stay at dc_gain * x for a constant input x (scipy's
  // lfilter_zi(b, a) * x).
  void set_steady_state(double x);
  double dc_gain() const { return gain_; }
  const TransferFunction& tf() const { return tf_; }

 private:
  TransferFunction tf_;  // b and a padded to the same length, a[0] == 1
  std::vector<double> z_;
  double gain_ = 1.0;
};

class IirCascade {
 public:
  IirCascade() = default;
  explicit IirCascade(const std::vector<TransferFunction>& sections);
  double step(double x);
  // Steady state for a constant input x: each section starts at the steady state of the
  // input it sees (scipy's sosfilt_zi(sos) * x).
  void set_steady_state(double x);
  // Steady state for a constant *output* y: the input whose steady output is y.
  void set_steady_output(double y);
  double dc_gain() const;
  bool empty() const { return sections_.empty(); }
  const std::vector<IirSection>& sections() const { return sections_; }

 private:
  std::vector<IirSection> sections_;
};

// Forward-backward filtering of a whole sequence, like scipy.signal.sosfiltfilt(sos, x) with
// padtype 'odd': odd extension of 3 * (2 * sections + 1 - trailing zero taps) samples at each
// end (shortened to len - 1 for short sequences), steady-state starts in both directions.
std::vector<double> filtfilt(const std::vector<TransferFunction>& sections,
                             const std::vector<double>& x);

// Energy of the impulse response (sum of h[n]^2): the factor by which the filter scales the
// variance of white noise. `zero_phase` for the forward-backward filter.
double white_noise_gain(const std::vector<TransferFunction>& sections, bool zero_phase);

}  // namespace yolotag::butterworth
