#include "iir_cascade.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace yolotag::butterworth {

IirSection::IirSection(TransferFunction tf) : tf_(std::move(tf)) {
  if (tf_.a.empty() || tf_.a[0] == 0.0) throw std::invalid_argument("a[0] must be non-zero");
  if (tf_.b.empty()) throw std::invalid_argument("b must not be empty");
  const double a0 = tf_.a[0];
  for (double& v : tf_.b) v /= a0;
  for (double& v : tf_.a) v /= a0;
  const std::size_t n = std::max(tf_.a.size(), tf_.b.size());
  tf_.a.resize(n, 0.0);
  tf_.b.resize(n, 0.0);
  z_.assign(n - 1, 0.0);
  double sb = 0.0, sa = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sb += tf_.b[i];
    sa += tf_.a[i];
  }
  if (sa == 0.0) throw std::invalid_argument("the filter has a pole at z = 1 (sum(a) == 0)");
  gain_ = sb / sa;
}

double IirSection::step(double x) {
  const std::size_t m = z_.size();
  const double y = tf_.b[0] * x + (m ? z_[0] : 0.0);
  for (std::size_t i = 0; i + 1 < m; ++i) z_[i] = tf_.b[i + 1] * x + z_[i + 1] - tf_.a[i + 1] * y;
  if (m) z_[m - 1] = tf_.b[m] * x - tf_.a[m] * y;
  return y;
}

void IirSection::set_steady_state(double x) {
  // With constant input x and output g x, the DF2T recursion gives, from the last state back,
  // z[i] = sum over j > i of (b[j] - a[j] g) x.
  const std::size_t m = z_.size();
  double acc = 0.0;
  for (std::size_t i = m; i-- > 0;) {
    acc += tf_.b[i + 1] - tf_.a[i + 1] * gain_;
    z_[i] = acc * x;
  }
}

IirCascade::IirCascade(const std::vector<TransferFunction>& sections) {
  for (const TransferFunction& s : sections) sections_.emplace_back(s);
}

double IirCascade::step(double x) {
  for (IirSection& s : sections_) x = s.step(x);
  return x;
}

void IirCascade::set_steady_state(double x) {
  for (IirSection& s : sections_) {
    s.set_steady_state(x);
    x *= s.dc_gain();
  }
}

void IirCascade::set_steady_output(double y) {
  const double g = dc_gain();
  set_steady_state(g != 0.0 ? y / g : 0.0);
}

double IirCascade::dc_gain() const {
  double g = 1.0;
  for (const IirSection& s : sections_) g *= s.dc_gain();
  return g;
}

std::vector<double> filtfilt(const std::vector<TransferFunction>& sections,
                             const std::vector<double>& x) {
  const std::size_t n = x.size();
  if (n == 0) return {};
  // scipy: 2 * sections + 1 taps for biquads, fewer by the sections padded from first order;
  // for one section of any order (explicit b, a) filtfilt's max(len(a), len(b)).
  std::size_t taps = 1;
  std::size_t zero_b = 0, zero_a = 0;
  for (const TransferFunction& s : sections) {
    taps += std::max(s.a.size(), s.b.size()) - 1;
    zero_b += (s.b.size() == 3 && s.b[2] == 0.0) ? 1 : 0;
    zero_a += (s.a.size() == 3 && s.a[2] == 0.0) ? 1 : 0;
  }
  taps -= std::min(zero_b, zero_a);
  const std::size_t edge = std::min(3 * taps, n - 1);

  // Odd extension: 2 x[0] - x[edge..1], x, 2 x[n-1] - x[n-2..n-1-edge].
  std::vector<double> ext;
  ext.reserve(n + 2 * edge);
  for (std::size_t i = edge; i >= 1; --i) ext.push_back(2.0 * x[0] - x[i]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= edge; ++i) ext.push_back(2.0 * x[n - 1] - x[n - 1 - i]);

  IirCascade forward(sections);
  forward.set_steady_state(ext.front());
  for (double& v : ext) v = forward.step(v);
  IirCascade backward(sections);
  backward.set_steady_state(ext.back());
  for (std::size_t i = ext.size(); i-- > 0;) ext[i] = backward.step(ext[i]);
  return std::vector<double>(ext.begin() + static_cast<std::ptrdiff_t>(edge),
                             ext.begin() + static_cast<std::ptrdiff_t>(edge + n));
}

double white_noise_gain(const std::vector<TransferFunction>& sections, bool zero_phase) {
  // The impulse response until it has decayed (ten samples in a row below 1e-13; Butterworth
  // filters at the lowest useful cutoffs decay within a few thousand samples).
  IirCascade cascade(sections);
  std::vector<double> h;
  int quiet = 0;
  for (int i = 0; i < 100000 && quiet < 10; ++i) {
    h.push_back(cascade.step(i == 0 ? 1.0 : 0.0));
    quiet = std::abs(h.back()) < 1e-13 ? quiet + 1 : 0;
  }
  double energy = 0.0;
  if (!zero_phase) {
    for (double v : h) energy += v * v;
    return energy;
  }
  // Forward-backward: the impulse response is the autocorrelation r[k] of h.
  const std::size_t n = h.size();
  for (std::size_t k = 0; k < n; ++k) {
    double r = 0.0;
    for (std::size_t i = 0; i + k < n; ++i) r += h[i] * h[i + k];
    energy += (k == 0 ? 1.0 : 2.0) * r * r;
  }
  return energy;
}

}  // namespace yolotag::butterworth
