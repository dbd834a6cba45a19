// The safety sequence, every transition: disarmed never takes off; arm -> take-off -> settle
// -> fly -> land -> landed; pose timeout -> hover (the reference waits) -> pose back resumes;
// land timeout -> land; geofence -> land; settle timeout -> land; abort when airborne; a link
// outage -> the reference waits.
#include <gtest/gtest.h>

#include "flight_sequence.hpp"

using namespace yolotag::control;
using yolotag::vehicle::VehicleAction;

namespace {

SequenceSettings armed() {
  SequenceSettings s;
  s.arm = true;
  s.takeoff_s = 2.0;
  s.settle_tolerance_m = 0.05;
  s.settle_hold_s = 0.5;
  s.settle_timeout_s = 5.0;
  s.pose_timeout_s = 0.3;
  s.land_timeout_s = 1.0;
  s.landing_s = 1.0;
  s.start = {1, 1, 1};
  s.fence_min = {0, 0, 0};
  s.fence_max = {3, 3, 2};
  return s;
}

constexpr double kDt = 0.1;
const Eigen::Vector3d kAtStart(1.0, 1.0, 1.0);

// Steps from t until the phase is `want` (or a bound); returns the time reached.
double until(FlightSequence& s, double t, Phase want, const std::optional<Eigen::Vector3d>& pose, double bound = 30) {
  for (; t < bound && s.phase() != want; t += kDt) s.step(t, pose);
  return t;
}

}  // namespace

TEST(FlightSequence, DisarmedSendsOnlyHoverAndNeverTakesOff) {
  SequenceSettings set = armed();
  set.arm = false;
  FlightSequence s(set, 10.0);
  for (double t = 0; t < 20; t += kDt) {
    const SequenceStep st = s.step(t, kAtStart);
    EXPECT_EQ(st.phase, Phase::kDisarmed);
    EXPECT_EQ(st.action, VehicleAction::kNone);
    EXPECT_FALSE(st.control);
    EXPECT_FALSE(st.hold);
  }
}

TEST(FlightSequence, TakeOffSettleFlyLandInOrder) {
  FlightSequence s(armed(), 3.0);
  SequenceStep st = s.step(0.0, std::nullopt);
  EXPECT_EQ(st.phase, Phase::kTakingOff);
  EXPECT_EQ(st.action, VehicleAction::kTakeOff);
  double t = until(s, kDt, Phase::kSettling, std::nullopt);
  EXPECT_NEAR(t, 2.0 + kDt, 1e-9);
  // Away from the start: stays settling; at the start for settle_hold_s: flies.
  for (int i = 0; i < 10; ++i, t += kDt) EXPECT_EQ(s.step(t, Eigen::Vector3d(1.2, 1, 1)).phase, Phase::kSettling);
  const double arrived = t;
  t = until(s, t, Phase::kFlying, kAtStart);
  EXPECT_NEAR(t - arrived, 0.5 + kDt, 1e-9);
  st = s.step(t, kAtStart);
  EXPECT_TRUE(st.control);
  EXPECT_EQ(st.action, VehicleAction::kNone);
  EXPECT_NEAR(st.reference_time, kDt, 1e-9);
  // One lap of 3 s, then land, then landed.
  const double fly = t - kDt;  // the step that entered flying
  t = until(s, t + kDt, Phase::kLanding, kAtStart);
  EXPECT_NEAR(t - fly, 3.0 + 2 * kDt, 1e-6);  // the step at 3 s lands; until() returns the next
  EXPECT_EQ(s.step(t, kAtStart).action, VehicleAction::kLand);
  t = until(s, t, Phase::kLanded, kAtStart);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(s.step(t, kAtStart).action, VehicleAction::kLand);
}

TEST(FlightSequence, PoseTimeoutHoversTheReferenceWaitsAndPoseBackResumes) {
  FlightSequence s(armed(), 10.0);
  double t = until(s, 0, Phase::kFlying, kAtStart);
  t = until(s, t, Phase::kHover, kAtStart, t + 2.0);  // pose all along: no hover within 2 s
  EXPECT_EQ(s.phase(), Phase::kFlying);
  const SequenceStep before = s.step(t, kAtStart);
  t += kDt;
  // Gap: the first frames without a pose hold the last input; after 0.3 s: hover.
  SequenceStep st = s.step(t, std::nullopt);
  EXPECT_TRUE(st.hold);
  EXPECT_EQ(st.phase, Phase::kFlying);
  const double gap_start = t - kDt;
  t = until(s, t, Phase::kHover, std::nullopt);
  EXPECT_GT(t - gap_start, 0.3 - 1e-9);
  EXPECT_LT(t - gap_start, 0.3 + 2 * kDt);
  st = s.step(t, std::nullopt);
  EXPECT_FALSE(st.control);
  EXPECT_FALSE(st.hold);
  EXPECT_EQ(st.action, VehicleAction::kNone);
  // Pose back: flying again, the reference time where it stopped (within a frame or two).
  t += kDt;
  st = s.step(t, kAtStart);
  EXPECT_EQ(st.phase, Phase::kFlying);
  EXPECT_TRUE(st.control);
  EXPECT_NEAR(st.reference_time, before.reference_time + 0.4, 0.25);
}

// The link was down for 3 s (a live source's link_losses went up) and is back with a pose: the
// vehicle hovered meanwhile, so the reference waited for the outage instead of running on, and
// the log row says both. The same gap with the link up (a stalled pipeline: the link kept
// sending the last input) lets the reference run on.
TEST(FlightSequence, ALinkOutageMakesTheReferenceWait) {
  FlightSequence s(armed(), 20.0);
  double t = until(s, 0, Phase::kFlying, kAtStart);
  for (int i = 0; i < 10; ++i, t += kDt) s.step(t, kAtStart);
  const SequenceStep before = s.step(t, kAtStart);
  t += 3.0;
  const SequenceStep st = s.step(t, kAtStart, /*link_restored=*/true);
  EXPECT_EQ(st.phase, Phase::kFlying);
  EXPECT_TRUE(st.control);
  EXPECT_TRUE(st.transition);
  EXPECT_NEAR(st.reference_time, before.reference_time, 1e-9);  // not 3 s further on
  EXPECT_NE(s.event().find("link lost for 3000 ms: hovered; pose back: flying"), std::string::npos) << s.event();
  t += kDt;
  EXPECT_NEAR(s.step(t, kAtStart).reference_time, before.reference_time + kDt, 1e-9);
  // A gap with the link up: the reference ran on.
  const double ref = s.step(t += kDt, kAtStart).reference_time;
  t += 0.25;
  EXPECT_NEAR(s.step(t, kAtStart).reference_time, ref + 0.25, 1e-9);
}

TEST(FlightSequence, LandTimeoutLands) {
  FlightSequence s(armed(), 10.0);
  double t = until(s, 0, Phase::kFlying, kAtStart);
  const double lost = t;
  t = until(s, t, Phase::kLanding, std::nullopt);
  EXPECT_NEAR(t - lost, 1.0 + kDt, 2 * kDt);
  EXPECT_NE(s.event().find("no valid pose"), std::string::npos);
  EXPECT_EQ(s.step(t, kAtStart).action, VehicleAction::kLand);  // a pose now does not take it back
  EXPECT_EQ(s.phase(), Phase::kLanding);
}

TEST(FlightSequence, GeofenceLandsFromEveryAirbornePhase) {
  for (Phase where : {Phase::kTakingOff, Phase::kSettling, Phase::kFlying}) {
    FlightSequence s(armed(), 10.0);
    double t = 0;
    if (where != Phase::kTakingOff) t = until(s, 0, where, kAtStart);
    else s.step(t, kAtStart), t += kDt;
    const SequenceStep st = s.step(t, Eigen::Vector3d(3.2, 1, 1));
    EXPECT_EQ(st.phase, Phase::kLanding) << to_string(where);
    EXPECT_EQ(st.action, VehicleAction::kLand);
    EXPECT_NE(s.event().find("geofence"), std::string::npos);
  }
}

TEST(FlightSequence, SettleTimeoutLandsAndAbortLandsWhenAirborne) {
  FlightSequence s(armed(), 10.0);
  double t = until(s, 0, Phase::kSettling, std::nullopt);
  t = until(s, t, Phase::kLanding, Eigen::Vector3d(1.5, 1, 1));
  EXPECT_NE(s.event().find("settle timeout"), std::string::npos);
  FlightSequence a(armed(), 10.0);
  until(a, 0, Phase::kFlying, kAtStart);
  a.abort(20, "run ended");
  EXPECT_EQ(a.phase(), Phase::kLanding);
  SequenceSettings off = armed();
  off.arm = false;
  FlightSequence d(off, 10.0);
  d.step(0, kAtStart);
  d.abort(1, "run ended");
  EXPECT_EQ(d.phase(), Phase::kDisarmed);
}

TEST(FlightSequence, FollowingWhileFlyingAndWhileHoveringOutOfIt) {
  FlightSequence s(armed(), 10.0);
  double t = until(s, 0, Phase::kSettling, std::nullopt);
  EXPECT_FALSE(s.step(t, kAtStart).following);
  t = until(s, t, Phase::kFlying, kAtStart);
  EXPECT_TRUE(s.step(t, kAtStart).following);
  t = until(s, t + kDt, Phase::kHover, std::nullopt);
  const SequenceStep st = s.step(t, std::nullopt);
  EXPECT_EQ(st.phase, Phase::kHover);
  EXPECT_TRUE(st.following);
  t = until(s, t, Phase::kLanding, std::nullopt);
  EXPECT_FALSE(s.step(t, std::nullopt).following);
}
