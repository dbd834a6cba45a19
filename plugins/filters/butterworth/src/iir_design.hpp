#pragma once
// Digital IIR design in code: the Butterworth analog prototype, pre-warped bilinear transform,
// and the second-order-section form the filter runs. Numerically this follows the same steps
// as scipy.signal.butter (buttap -> lp2lp_zpk -> bilinear_zpk -> zpk2tf / zpk2sos), so its
// coefficients agree with scipy's to rounding (the tests check 1e-9).

#include <vector>

namespace yolotag::butterworth {

// One rational section H(z) = (b0 + b1 z^-1 + ...) / (1 + a1 z^-1 + ...); a[0] == 1.
struct TransferFunction {
  std::vector<double> b;
  std::vector<double> a;
};

// Low-pass Butterworth of `order` (1..8) with cutoff `wn` as a fraction of Nyquist, (0, 1).
// The whole filter as one polynomial pair (what scipy.signal.butter(order, wn) returns).
TransferFunction butterworth_ba(int order, double wn);

// The same filter as cascaded sections of order <= 2: conjugate pole pairs (and one real pole
// for odd orders), sections ordered as scipy's zpk2sos orders them (the pole pair nearest the
// unit circle last), the overall gain in the first section.
std::vector<TransferFunction> butterworth_sos(int order, double wn);

// Product of the sections (for tests and for reporting).
TransferFunction multiply(const std::vector<TransferFunction>& sections);

// Gain at DC, sum(b) / sum(a).
double dc_gain(const TransferFunction& tf);

// Throws std::invalid_argument naming the broken rule for orders outside 1..8 or wn outside
// (0, 1).
void check_design(int order, double wn);

}  // namespace yolotag::butterworth
