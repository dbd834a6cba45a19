// The `butterworth` plugin loaded as users load it (test kit), checked for the filter contract,
// steady-state start, gap rules, yaw unwrapping, explicit coefficients and zero-phase mode.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "yolotag/errors.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"

using yolotag::PluginKind;
using yolotag::PoseEstimate;
using yolotag::testkit::PluginHarness;

namespace {

PoseEstimate pose(double t, double x, double y = 0.0, double z = 1.0, double yaw = 0.0,
                  double roll = 0.0, double pitch = 0.0) {
  PoseEstimate p;
  p.t = t;
  p.valid = true;
  p.world_from_body = Eigen::Isometry3d::Identity();
  p.world_from_body.linear() = yolotag::rotation_from_rpy(roll, pitch, yaw);
  p.world_from_body.translation() = Eigen::Vector3d(x, y, z);
  p.marker_ids = {1};
  return p;
}

std::vector<PoseEstimate> run(const std::string& yaml, const std::vector<PoseEstimate>& in) {
  PluginHarness h(yaml, PluginKind::kFilter);
  return h.filter_all(in);
}

// Pushes one by one; the test kit checks the causal contract (one out per push, same time).
std::vector<PoseEstimate> run_causal(const std::string& yaml, const std::vector<PoseEstimate>& in) {
  PluginHarness h(yaml, PluginKind::kFilter);
  std::vector<PoseEstimate> out = h.filter_causal(in);
  h.close();
  return out;
}

std::vector<double> reference_line(const std::string& tag, int order_index) {
  std::ifstream f(std::string(YOLOTAG_SOURCE_DIR) +
                  "/plugins/filters/butterworth/tests/filter_reference.txt");
  std::string line;
  int seen = -1;
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string t;
    in >> t;
    if (t == "design") ++seen;
    if (t == tag && (tag == "x" || seen == order_index)) {
      std::vector<double> v;
      double d;
      while (in >> d) v.push_back(d);
      return v;
    }
  }
  return {};
}

const char* kSecondOrder5Hz = "plugin: butterworth\norder: 2\ncutoff_hz: 5\nsample_hz: 30\n";

}  // namespace

TEST(ButterworthFilter, CausalMatchesScipySosfiltFromSteadyState) {
  // Reference design 1 is order 2 at wn 1/3: 5 Hz at 30 Hz.
  const auto x = reference_line("x", 0);
  const auto y = reference_line("causal", 1);
  ASSERT_EQ(x.size(), 200u);
  std::vector<PoseEstimate> in;
  for (std::size_t i = 0; i < x.size(); ++i) in.push_back(pose(i / 30.0, x[i], -x[i], 1.0 + x[i]));
  const auto out = run_causal(kSecondOrder5Hz, in);
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto v = out[i].xyz_yaw();
    ASSERT_NEAR(v.x, y[i], 1e-9) << i;
    ASSERT_NEAR(v.y, -y[i], 1e-9) << i;
    ASSERT_NEAR(v.z, 1.0 + y[i], 1e-9) << i;
  }
}

TEST(ButterworthFilter, ZeroPhaseHoldsEverythingAndMatchesScipySosfiltfilt) {
  const auto x = reference_line("x", 0);
  const auto yy = reference_line("zero_phase", 4);  // order 8, wn 0.3: 4.5 Hz at 30 Hz
  std::vector<PoseEstimate> in;
  for (std::size_t i = 0; i < x.size(); ++i) in.push_back(pose(i / 30.0, x[i]));
  PluginHarness h("plugin: butterworth\norder: 8\ncutoff_hz: 4.5\nmode: zero_phase\n",
                  PluginKind::kFilter);
  auto& f = dynamic_cast<yolotag::Filter&>(h.stage());
  for (const auto& p : in) EXPECT_TRUE(f.push(p).empty());
  const auto out = f.flush();
  ASSERT_EQ(out.size(), in.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(out[i].t, in[i].t);
    ASSERT_NEAR(out[i].xyz_yaw().x, yy[i], 1e-9) << i;
  }
}

TEST(ButterworthFilter, FirstSampleStartsAtSteadyState) {
  for (const char* mode : {"causal", "zero_phase"}) {
    std::vector<PoseEstimate> in;
    for (int i = 0; i < 60; ++i) in.push_back(pose(i / 30.0, 2.5, -1.25, 0.9, 0.4));
    const auto out = run(std::string("plugin: butterworth\norder: 4\ncutoff_hz: 2\nmode: ") + mode, in);
    ASSERT_EQ(out.size(), in.size());
    for (const auto& p : out) {
      const auto v = p.xyz_yaw();
      ASSERT_NEAR(v.x, 2.5, 1e-9) << mode;
      ASSERT_NEAR(v.y, -1.25, 1e-9) << mode;
      ASSERT_NEAR(v.z, 0.9, 1e-9) << mode;
      ASSERT_NEAR(v.yaw, 0.4, 1e-9) << mode;
    }
  }
}

TEST(ButterworthFilter, StepAndFrequencyResponse) {
  // Step: settles to the new value; a second-order Butterworth overshoots by a few percent.
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 150; ++i) in.push_back(pose(i / 30.0, i < 30 ? 0.0 : 1.0));
  auto out = run_causal(kSecondOrder5Hz, in);
  double peak = 0.0;
  for (const auto& p : out) peak = std::max(peak, p.xyz_yaw().x);
  EXPECT_NEAR(out.back().xyz_yaw().x, 1.0, 1e-6);
  EXPECT_GT(peak, 1.01);
  EXPECT_LT(peak, 1.08);
  EXPECT_NEAR(out[29].xyz_yaw().x, 0.0, 1e-12) << "causal: no response before the step";

  // Sines: amplitude 1/sqrt(2) at the cutoff, ~1 well below, strongly attenuated above.
  auto amplitude = [](double hz) {
    std::vector<PoseEstimate> s;
    for (int i = 0; i < 900; ++i) s.push_back(pose(i / 30.0, std::sin(2 * M_PI * hz * i / 30.0)));
    const auto o = run("plugin: butterworth\norder: 2\ncutoff_hz: 3\n", s);
    double a = 0.0;
    for (std::size_t i = 600; i < o.size(); ++i) a = std::max(a, std::abs(o[i].xyz_yaw().x));
    return a;
  };
  EXPECT_NEAR(amplitude(3.0), std::sqrt(0.5), 0.01);
  EXPECT_NEAR(amplitude(0.3), 1.0, 0.01);
  EXPECT_LT(amplitude(12.0), 0.05);
}

TEST(ButterworthFilter, SampleRateFromTimestampsEqualsConfiguredRate) {
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 100; ++i) in.push_back(pose(10.0 + i / 30.0, std::sin(i * 0.1)));
  const auto a = run("plugin: butterworth\ncutoff_hz: 5\n", in);
  const auto b = run(kSecondOrder5Hz, in);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i].xyz_yaw().x, b[i].xyz_yaw().x, 1e-9);
}

TEST(ButterworthFilter, InvalidPosesPassThroughInOrderAndShortGapsAreBridged) {
  // A ramp: linear interpolation across the gap is exact, so outputs after a short gap equal
  // those of the uninterrupted run.
  std::vector<PoseEstimate> full, gappy;
  for (int i = 0; i < 90; ++i) {
    full.push_back(pose(i / 30.0, 0.5 * i / 30.0));
    gappy.push_back(i >= 40 && i < 46 ? PoseEstimate::invalid(i / 30.0, "no markers in map")
                                      : full.back());
  }
  for (const char* mode : {"causal", "zero_phase"}) {
    const std::string yaml = std::string(kSecondOrder5Hz) + "mode: " + mode + "\n";
    const auto a = run(yaml, full);
    const auto b = run(yaml, gappy);
    ASSERT_EQ(b.size(), gappy.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      EXPECT_EQ(b[i].t, gappy[i].t) << mode;
      EXPECT_EQ(b[i].valid, gappy[i].valid) << mode << " " << i;
      if (!b[i].valid) {
        EXPECT_EQ(b[i].reason, "no markers in map");
        continue;
      }
      EXPECT_NEAR(b[i].xyz_yaw().x, a[i].xyz_yaw().x, 1e-9) << mode << " " << i;
    }
  }
  // Frames missing from the stream altogether (a live source's drops) count the same way.
  std::vector<PoseEstimate> dropped;
  for (int i = 0; i < 90; ++i) {
    if (i < 40 || i >= 46) dropped.push_back(full[i]);
  }
  const auto a = run(kSecondOrder5Hz, full);
  const auto c = run(kSecondOrder5Hz, dropped);
  EXPECT_NEAR(c.back().xyz_yaw().x, a.back().xyz_yaw().x, 1e-9);
}

TEST(ButterworthFilter, LongGapRestartsAtSteadyState) {
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 30; ++i) in.push_back(pose(i / 30.0, 0.0));
  for (int i = 30; i < 60; ++i) in.push_back(PoseEstimate::invalid(i / 30.0, "lost"));  // 1 s
  for (int i = 60; i < 90; ++i) in.push_back(pose(i / 30.0, 3.0));
  for (const char* mode : {"causal", "zero_phase"}) {
    const auto out = run(std::string(kSecondOrder5Hz) + "max_gap_s: 0.5\nmode: " + mode + "\n", in);
    // No transient from the old value: the new segment starts where its poses are.
    for (int i = 60; i < 90; ++i) ASSERT_NEAR(out[i].xyz_yaw().x, 3.0, 1e-9) << mode << " " << i;
  }
  // With a larger max_gap_s the same gap is bridged instead, and the output ramps up.
  const auto bridged = run(std::string(kSecondOrder5Hz) + "max_gap_s: 2\n", in);
  EXPECT_LT(bridged[60].xyz_yaw().x, 2.9);
}

TEST(ButterworthFilter, YawIsUnwrappedAcrossPi) {
  // Constant turn rate through +-pi: the filtered yaw tracks it (a 2 pi step in the raw yaw
  // would otherwise ring through the filter).
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 120; ++i) in.push_back(pose(i / 30.0, 0, 0, 1, yolotag::wrap_angle(2.5 + 0.03 * i)));
  const auto out = run_causal(kSecondOrder5Hz, in);
  for (int i = 0; i < 120; ++i) {
    const double err = yolotag::wrap_angle(out[i].xyz_yaw().yaw - in[i].xyz_yaw().yaw);
    ASSERT_LT(std::abs(err), 0.05) << i;  // the filter's lag at 0.9 rad/s is ~0.03 rad
  }
}

TEST(ButterworthFilter, RollAndPitchPassThrough) {
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 20; ++i) in.push_back(pose(i / 30.0, 0.1 * i, 0, 1, 0.2, 0.05 * (i % 3), -0.02 * i));
  const auto out = run(kSecondOrder5Hz, in);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Matrix3d r = out[i].world_from_body.linear();
    const Eigen::Vector3d xb = r.col(0), ref = in[i].world_from_body.linear().col(0);
    EXPECT_NEAR(xb.z(), ref.z(), 1e-9);  // pitch unchanged (yaw unchanged too: constant)
    EXPECT_NEAR(r(2, 1), in[i].world_from_body.linear()(2, 1), 1e-9);  // roll unchanged
  }
}

TEST(ButterworthFilter, ExplicitCoefficientsInBothForms) {
  // The prototype's published set, in its difference form and as a transfer function.
  const std::string diff = "plugin: butterworth\nb: [2.72133124e-05, 5.44266249e-05, 2.72133124e-05]\n"
                           "a: [1.98519079, -0.98529965]\nsample_hz: 30\n";
  const std::string tf = "plugin: butterworth\nb: [2.72133124e-05, 5.44266249e-05, 2.72133124e-05]\n"
                         "a: [1.0, -1.98519079, 0.98529965]\nsample_hz: 30\n";
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 200; ++i) in.push_back(pose(i / 30.0, i < 10 ? 0.0 : 1.0));
  const auto a = run(diff, in);
  const auto b = run(tf, in);
  // Run by hand: y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] + a1 y[n-1] + a2 y[n-2], from rest.
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  for (int i = 0; i < 200; ++i) {
    const double x = in[i].xyz_yaw().x;
    const double y = 2.72133124e-05 * x + 5.44266249e-05 * x1 + 2.72133124e-05 * x2 +
                     1.98519079 * y1 - 0.98529965 * y2;
    x2 = x1; x1 = x; y2 = y1; y1 = y;
    ASSERT_NEAR(a[i].xyz_yaw().x, y, 1e-9) << i;
    ASSERT_NEAR(b[i].xyz_yaw().x, y, 1e-9) << i;
  }
}

TEST(ButterworthFilter, BadParametersAreConfigErrors) {
  auto fails = [](const std::string& yaml, const std::string& needle) {
    try {
      PluginHarness h(yaml, PluginKind::kFilter);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const yolotag::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails("plugin: butterworth\norder: 9\n", "order");
  fails("plugin: butterworth\ncutoff_hz: 20\nsample_hz: 30\n", "Nyquist");
  fails("plugin: butterworth\nb: [1, 2]\n", "`b` is given without `a`");
  fails("plugin: butterworth\nb: [1, 2, 1]\na: [1]\n", "needs 3");
  fails("plugin: butterworth\nmode: backwards\n", "mode");
}

TEST(ButterworthFilter, CutoffAboveNyquistOfTheTimestampsIsAStageError) {
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 10; ++i) in.push_back(pose(i / 10.0, 0.0));  // 10 Hz
  PluginHarness h("plugin: butterworth\ncutoff_hz: 6\n", PluginKind::kFilter);
  EXPECT_THROW(h.filter_all(in), yolotag::StageError);
}

TEST(ButterworthFilter, CovarianceScaledByTheWhiteNoiseGain) {
  std::vector<PoseEstimate> in;
  for (int i = 0; i < 10; ++i) {
    in.push_back(pose(i / 30.0, 0.0));
    in.back().covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  }
  const auto out = run(kSecondOrder5Hz, in);
  ASSERT_TRUE(out.back().covariance.has_value());
  const auto& c = *out.back().covariance;
  EXPECT_LT(c(0, 0), 1e-4);
  EXPECT_GT(c(0, 0), 1e-5);
  EXPECT_NEAR(c(3, 3), 1e-4, 1e-15);  // roll: not filtered
}
