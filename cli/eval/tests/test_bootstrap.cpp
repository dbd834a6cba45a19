// The paired block bootstrap: no difference is not significant, a clear one is, and it
// stays honest about autocorrelated errors.

#include <gtest/gtest.h>

#include <random>

#include "yolotag_eval/bootstrap.hpp"
#include "yolotag_eval/errors.hpp"

using namespace yolotag::eval;

namespace {
// An AR(1) error series (autocorrelated like filtered pose errors), |.|, with a level.
std::vector<double> ar1(std::size_t n, double level, double rho, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> out;
  double x = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x = rho * x + std::sqrt(1 - rho * rho) * g(rng);
    out.push_back(level * (1.0 + 0.3 * x));
  }
  return out;
}
}  // namespace

TEST(Bootstrap, IdenticalConfigurationsAreNotDifferent) {
  const auto a = ar1(900, 0.1, 0.9, 1);
  const BootstrapResult r = paired_block_bootstrap({{a, a}});
  EXPECT_EQ(r.n, 900u);
  EXPECT_DOUBLE_EQ(r.diff, 0.0);
  EXPECT_FALSE(r.significant);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0);
}

TEST(Bootstrap, AClearImprovementIsSignificant) {
  const auto a = ar1(900, 0.10, 0.9, 2);
  std::vector<double> b;
  for (double e : a) b.push_back(e * 0.8);  // 20 % less error on every frame
  const BootstrapResult r = paired_block_bootstrap({{a, b}});
  EXPECT_NEAR(r.diff, -0.2 * r.rmse_a, 1e-12);
  EXPECT_TRUE(r.significant);
  EXPECT_LT(r.ci_high, 0.0);
  EXPECT_LT(r.p_value, 0.01);
}

TEST(Bootstrap, FalsePositiveRateStaysNearNominalOnAutocorrelatedErrors) {
  // Same process, independent noise (rho = 0.9: correlation time ~ 19 frames, like
  // filtered pose errors at 30 FPS): 100 pairs of seeds, each judged at 95 %. About 5 should
  // come out "significant" by chance. Frame-wise resampling (block 1) calls far more.
  int significant_auto = 0, significant_frames = 0;
  double block_sum = 0;
  for (unsigned s = 0; s < 100; ++s) {
    const auto a = ar1(900, 0.1, 0.9, 1000 + s), b = ar1(900, 0.1, 0.9, 5000 + s);
    BootstrapOptions o;
    o.resamples = 400;
    const BootstrapResult r = paired_block_bootstrap({{a, b}}, o);
    significant_auto += r.significant ? 1 : 0;
    block_sum += r.block;
    o.block = 1;
    significant_frames += paired_block_bootstrap({{a, b}}, o).significant ? 1 : 0;
  }
  std::printf("automatic blocks: mean %.1f; significant: automatic %d/100, frame-wise %d/100\n",
              block_sum / 100, significant_auto, significant_frames);
  EXPECT_LE(significant_auto, 10);
  EXPECT_GE(significant_frames, 25);
}

TEST(Bootstrap, StudentT) {
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228138852, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.959964, 1e-4);
  EXPECT_NEAR(student_t_cdf(2.228138852, 10), 0.975, 1e-9);
  EXPECT_NEAR(student_t_cdf(0, 3), 0.5, 1e-15);
  EXPECT_NEAR(student_t_cdf(-1, 1), 0.25, 1e-12);  // Cauchy
}

TEST(Bootstrap, SeveralSeriesAndDeterminism) {
  const auto a1 = ar1(300, 0.1, 0.5, 3), a2 = ar1(200, 0.1, 0.5, 4);
  std::vector<double> b1, b2;
  for (double e : a1) b1.push_back(e + 0.05);
  for (double e : a2) b2.push_back(e + 0.05);
  const auto r1 = paired_block_bootstrap({{a1, b1}, {a2, b2}});
  const auto r2 = paired_block_bootstrap({{a1, b1}, {a2, b2}});
  EXPECT_EQ(r1.n, 500u);
  EXPECT_TRUE(r1.significant);
  EXPECT_DOUBLE_EQ(r1.ci_low, r2.ci_low);  // fixed seed: same data, same verdict
}

TEST(Bootstrap, AutomaticBlockLengthFollowsTheCorrelation) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> white(2000);
  for (double& v : white) v = g(rng);
  const std::size_t b_white = automatic_block_length(white);
  const std::size_t b_ar = automatic_block_length(ar1(2000, 1.0, 0.95, 6));
  EXPECT_LE(b_white, 5u);
  EXPECT_GT(b_ar, 4 * b_white);
  EXPECT_LE(b_ar, 1000u);
  EXPECT_EQ(automatic_block_length(std::vector<double>(100, 1.0)), 1u);
}

TEST(Bootstrap, BadInput) {
  EXPECT_THROW(paired_block_bootstrap({{{1, 2}, {1}}}), EvalError);
  EXPECT_THROW(paired_block_bootstrap({}), EvalError);
  EXPECT_THROW(paired_block_bootstrap({{{}, {}}}), EvalError);
}
