#include "iir_design.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace yolotag::butterworth {
namespace {

using Complex = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;

// Poles of the digital filter: the analog prototype's left-half-plane poles on the unit circle,
// scaled to the pre-warped cutoff, mapped through the bilinear transform (fs = 2, as scipy
// does, so that wn is a fraction of Nyquist). Returned in buttap's order.
struct Zpk {
  std::vector<Complex> poles;
  double gain = 1.0;  // of the digital filter; its zeros are all at z = -1
};

Zpk digital_zpk(int order, double wn) {
  check_design(order, wn);
  const double fs = 2.0;
  const double fs2 = 2.0 * fs;
  // Pre-warping: the analog cutoff that the bilinear transform maps onto wn exactly.
  const double warped = 2.0 * fs * std::tan(kPi * wn / fs);
  Zpk out;
  Complex denominator = 1.0;
  for (int m = -order + 1; m < order; m += 2) {
    // buttap: p = -exp(j pi m / (2N)), m = -N+1, -N+3, ..., N-1
    const Complex analog = -std::exp(Complex(0.0, kPi * m / (2.0 * order))) * warped;
    out.poles.push_back((fs2 + analog) / (fs2 - analog));
    denominator *= (fs2 - analog);
  }
  // lp2lp gain warped^N, then bilinear_zpk's k * real(prod(fs2 - z) / prod(fs2 - p)).
  out.gain = std::pow(warped, order) * std::real(Complex(1.0) / denominator);
  return out;
}

// np.poly: the monic polynomial with the given roots, by successive convolution.
std::vector<Complex> poly(const std::vector<Complex>& roots) {
  std::vector<Complex> c{1.0};
  for (const Complex& r : roots) {
    std::vector<Complex> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= c[i] * r;
    }
    c = std::move(next);
  }
  return c;
}

std::vector<double> real_parts(const std::vector<Complex>& c) {
  std::vector<double> out;
  out.reserve(c.size());
  for (const Complex& v : c) out.push_back(v.real());
  return out;
}

bool is_real(const Complex& p) { return std::abs(p.imag()) < 1e-12 * std::max(1.0, std::abs(p)); }

}  // namespace

void check_design(int order, double wn) {
  if (order < 1 || order > 8) {
    throw std::invalid_argument("order " + std::to_string(order) + " is not in 1..8");
  }
  if (!(wn > 0.0 && wn < 1.0)) {
    throw std::invalid_argument("normalised cutoff " + std::to_string(wn) +
                                " (cutoff / Nyquist) is not in (0, 1)");
  }
}

TransferFunction butterworth_ba(int order, double wn) {
  const Zpk zpk = digital_zpk(order, wn);
  TransferFunction tf;
  // b = k * poly(N zeros at -1), computed the way np.poly would.
  std::vector<Complex> zeros(static_cast<std::size_t>(order), Complex(-1.0, 0.0));
  tf.b = real_parts(poly(zeros));
  for (double& v : tf.b) v *= zpk.gain;
  tf.a = real_parts(poly(zpk.poles));
  return tf;
}

std::vector<TransferFunction> butterworth_sos(int order, double wn) {
  const Zpk zpk = digital_zpk(order, wn);
  // One entry per section: a conjugate pair (upper-half-plane member kept) or the real pole.
  std::vector<Complex> section_poles;
  for (const Complex& p : zpk.poles) {
    if (is_real(p) || p.imag() > 0) section_poles.push_back(is_real(p) ? Complex(p.real(), 0) : p);
  }
  // zpk2sos takes the pole nearest the unit circle first and then reverses the list, so the
  // first section holds the pole farthest from the circle (for odd orders: the real pole).
  std::stable_sort(section_poles.begin(), section_poles.end(), [](const Complex& x, const Complex& y) {
    return std::abs(1.0 - std::abs(x)) > std::abs(1.0 - std::abs(y));
  });
  std::vector<TransferFunction> sections;
  bool first = true;
  for (const Complex& p : section_poles) {
    TransferFunction s;
    const double k = first ? zpk.gain : 1.0;
    first = false;
    if (p.imag() == 0.0) {
      // Real pole, one zero at -1 (zpk2sos pads it with a pole and zero at the origin).
      s.b = {k, k, 0.0};
      s.a = {1.0, -p.real(), 0.0};
    } else {
      s.b = {k, 2.0 * k, k};
      s.a = {1.0, -2.0 * p.real(), std::norm(p)};
    }
    sections.push_back(std::move(s));
  }
  return sections;
}

TransferFunction multiply(const std::vector<TransferFunction>& sections) {
  TransferFunction out{{1.0}, {1.0}};
  auto conv = [](const std::vector<double>& x, const std::vector<double>& y) {
    std::vector<double> r(x.size() + y.size() - 1, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = 0; j < y.size(); ++j) r[i + j] += x[i] * y[j];
    return r;
  };
  for (const TransferFunction& s : sections) {
    out.b = conv(out.b, s.b);
    out.a = conv(out.a, s.a);
  }
  // Drop trailing zero pairs (from first-order sections padded to three taps).
  while (out.b.size() > 1 && out.a.size() > 1 && out.b.back() == 0.0 && out.a.back() == 0.0) {
    out.b.pop_back();
    out.a.pop_back();
  }
  return out;
}

double dc_gain(const TransferFunction& tf) {
  double sb = 0.0, sa = 0.0;
  for (double v : tf.b) sb += v;
  for (double v : tf.a) sa += v;
  return sb / sa;
}

}  // namespace yolotag::butterworth
