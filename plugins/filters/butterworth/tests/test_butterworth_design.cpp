// Coefficients and filtering against scipy.signal, from reference data generated once by
// gen_butter_reference.py (Debian's scipy) and committed beside this file.

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "iir_cascade.hpp"
#include "iir_design.hpp"

namespace yb = yolotag::butterworth;

namespace {

const std::string kDir = std::string(YOLOTAG_SOURCE_DIR) + "/plugins/filters/butterworth/tests/";

std::vector<double> numbers(std::istringstream& in) {
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

struct ButterCase {
  int order;
  double wn;
  std::vector<double> b, a;
};

std::vector<ButterCase> load_butter() {
  std::ifstream f(kDir + "butter_reference.txt");
  std::vector<ButterCase> cases;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "butter") {
      cases.emplace_back();
      in >> cases.back().order >> cases.back().wn;
    } else if (tag == "b") {
      cases.back().b = numbers(in);
    } else if (tag == "a") {
      cases.back().a = numbers(in);
    }
  }
  return cases;
}

// |x - ref| <= 1e-9 relative to the coefficient vector's scale (b of a low cutoff is ~1e-11
// in size, so the tolerance scales with the vector, else the check would be empty).
void expect_close(const std::vector<double>& x, const std::vector<double>& ref, const std::string& what) {
  ASSERT_EQ(x.size(), ref.size()) << what;
  double scale = 0.0;
  for (double v : ref) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(x[i], ref[i], 1e-9 * scale) << what << " [" << i << "]";
  }
}

}  // namespace

TEST(ButterworthDesign, BaMatchesScipyForOrders1To8AtSeveralCutoffs) {
  const auto cases = load_butter();
  ASSERT_EQ(cases.size(), 8u * 7u);
  for (const ButterCase& c : cases) {
    const std::string what = "order " + std::to_string(c.order) + " wn " + std::to_string(c.wn);
    const yb::TransferFunction tf = yb::butterworth_ba(c.order, c.wn);
    expect_close(tf.b, c.b, what + " b");
    expect_close(tf.a, c.a, what + " a");
  }
}

TEST(ButterworthDesign, SecondOrderSectionsMultiplyToScipysBa) {
  for (const ButterCase& c : load_butter()) {
    const std::string what = "order " + std::to_string(c.order) + " wn " + std::to_string(c.wn);
    const auto sections = yb::butterworth_sos(c.order, c.wn);
    EXPECT_EQ(sections.size(), static_cast<std::size_t>((c.order + 1) / 2)) << what;
    for (const auto& s : sections) {
      EXPECT_EQ(s.b.size(), 3u);
      EXPECT_EQ(s.a.size(), 3u);
    }
    const yb::TransferFunction product = yb::multiply(sections);
    expect_close(product.b, c.b, what + " sos b");
    expect_close(product.a, c.a, what + " sos a");
  }
}

TEST(ButterworthDesign, UnitDcGainAndMinus3DbAtCutoff) {
  for (int order = 1; order <= 8; ++order) {
    for (double wn : {0.05, 0.2, 0.6}) {
      const auto sections = yb::butterworth_sos(order, wn);
      // Per section: the expanded polynomial's sum(a) cancels badly at high orders.
      EXPECT_NEAR(yb::IirCascade(sections).dc_gain(), 1.0, 1e-9);
      // |H(e^{j pi wn})| = 1/sqrt(2) for every order: pre-warping puts the cutoff exactly there.
      const std::complex<double> z = std::polar(1.0, M_PI * wn);
      std::complex<double> h = 1.0;
      for (const auto& s : sections) {
        const auto zi = 1.0 / z;
        h *= (s.b[0] + s.b[1] * zi + s.b[2] * zi * zi) / (s.a[0] + s.a[1] * zi + s.a[2] * zi * zi);
      }
      EXPECT_NEAR(std::abs(h), std::sqrt(0.5), 1e-9) << order << " " << wn;
      // And the roll-off: at twice the cutoff the magnitude is 1/sqrt(1 + (w'/wc')^2N), with
      // the warped frequencies.
      if (2 * wn < 1) {
        const std::complex<double> z2 = std::polar(1.0, M_PI * 2 * wn);
        std::complex<double> h2 = 1.0;
        for (const auto& s : sections) {
          const auto zi = 1.0 / z2;
          h2 *= (s.b[0] + s.b[1] * zi + s.b[2] * zi * zi) / (s.a[0] + s.a[1] * zi + s.a[2] * zi * zi);
        }
        const double ratio = std::tan(M_PI * wn) / std::tan(M_PI * wn / 2);
        EXPECT_NEAR(std::abs(h2), 1.0 / std::sqrt(1.0 + std::pow(ratio, 2 * order)), 1e-9);
      }
    }
  }
}

TEST(ButterworthDesign, RejectsOrdersAndCutoffsOutOfRange) {
  EXPECT_THROW(yb::butterworth_sos(0, 0.2), std::invalid_argument);
  EXPECT_THROW(yb::butterworth_sos(9, 0.2), std::invalid_argument);
  EXPECT_THROW(yb::butterworth_sos(2, 0.0), std::invalid_argument);
  EXPECT_THROW(yb::butterworth_sos(2, 1.0), std::invalid_argument);
}

namespace {
struct FilterCase {
  int order;
  double wn;
  std::vector<double> causal, zero_phase;
};
}  // namespace

TEST(IirCascade, MatchesScipySosfiltFromSteadyStateAndSosfiltfilt) {
  std::ifstream f(kDir + "filter_reference.txt");
  ASSERT_TRUE(f) << "missing filter_reference.txt";
  std::vector<double> x;
  std::vector<FilterCase> cases;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "x") x = numbers(in);
    if (tag == "design") {
      cases.emplace_back();
      in >> cases.back().order >> cases.back().wn;
    }
    if (tag == "causal") cases.back().causal = numbers(in);
    if (tag == "zero_phase") cases.back().zero_phase = numbers(in);
  }
  ASSERT_EQ(x.size(), 200u);
  ASSERT_EQ(cases.size(), 5u);
  for (const FilterCase& c : cases) {
    const auto sections = yb::butterworth_sos(c.order, c.wn);
    yb::IirCascade cascade(sections);
    cascade.set_steady_state(x[0]);
    std::vector<double> y;
    for (double v : x) y.push_back(cascade.step(v));
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(y[i], c.causal[i], 1e-9) << c.order << " " << i;
    const auto yy = yb::filtfilt(sections, x);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_NEAR(yy[i], c.zero_phase[i], 1e-9) << c.order << " " << i;
  }
}

TEST(IirCascade, SteadyStateStartHasNoTransient) {
  for (int order = 1; order <= 8; ++order) {
    yb::IirCascade cascade(yb::butterworth_sos(order, 0.1));
    cascade.set_steady_state(3.7);
    for (int i = 0; i < 200; ++i) ASSERT_NEAR(cascade.step(3.7), 3.7, 1e-9) << order;
  }
}

TEST(IirCascade, StepResponseSettlesAndOvershootsLikeAButterworth) {
  // Second order: overshoot of the discrete step response is ~4 % (analog: 4.3 %).
  yb::IirCascade cascade(yb::butterworth_sos(2, 0.1));
  cascade.set_steady_state(0.0);
  double peak = 0.0, last = 0.0;
  for (int i = 0; i < 400; ++i) {
    last = cascade.step(1.0);
    peak = std::max(peak, last);
  }
  EXPECT_NEAR(last, 1.0, 1e-9);
  EXPECT_GT(peak, 1.03);
  EXPECT_LT(peak, 1.05);
}

TEST(IirCascade, ExplicitPrototypeCoefficientsRunAsOneSection) {
  // The prototype's published set: y = b.x + a1 y[n-1] + a2 y[n-2]; as a transfer function the
  // feedback coefficients change sign.
  yb::TransferFunction tf{{2.72133124e-05, 5.44266249e-05, 2.72133124e-05},
                          {1.0, -1.98519079, 0.98529965}};
  yb::IirSection section(tf);
  section.set_steady_state(2.0);
  EXPECT_NEAR(section.step(2.0), 2.0 * section.dc_gain(), 1e-9);
  EXPECT_NEAR(section.dc_gain(), 1.0, 1e-3);  // the published rounding leaves ~1e-4
}

TEST(IirCascade, WhiteNoiseGainMatchesSimulation) {
  const auto sections = yb::butterworth_sos(2, 0.2);
  // Closed form for comparison: simulate unit-variance noise, compare the output variance.
  yb::IirCascade cascade(sections);
  std::uint64_t s = 12345;
  double sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    // Uniform noise with variance 1 (xorshift; deterministic).
    s ^= s << 13; s ^= s >> 7; s ^= s << 17;
    const double u = (static_cast<double>(s >> 11) / 9007199254740992.0 - 0.5) * std::sqrt(12.0);
    const double y = cascade.step(u);
    if (i > 1000) sum2 += y * y;
  }
  EXPECT_NEAR(sum2 / (n - 1001), yb::white_noise_gain(sections, false), 0.01);
  EXPECT_LT(yb::white_noise_gain(sections, true), yb::white_noise_gain(sections, false));
}
