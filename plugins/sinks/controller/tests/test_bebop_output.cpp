// output: bebop through a CommandLink (a recording fake in place of the bebop source's link):
// nothing but hover and land reaches it unless armed; armed, take-off once, then PCMD inputs,
// then land; without a link in the run the first frame is a clear error.
#include <gtest/gtest.h>

#include <mutex>
#include <vector>

#include "yolotag/errors.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/make_stage.hpp"
#include "yolotag/testkit.hpp"
#include "yolotag/vehicle/command_link.hpp"

using namespace yolotag;
using yolotag::testkit::PluginHarness;
namespace yv = yolotag::vehicle;

namespace {

class FakeLink final : public yv::CommandLink {
 public:
  void pilot(const yv::PilotInput& in) override {
    std::lock_guard<std::mutex> l(m);
    inputs.push_back(in);
  }
  void take_off() override {
    std::lock_guard<std::mutex> l(m);
    calls.push_back("take_off");
  }
  void land() override {
    std::lock_guard<std::mutex> l(m);
    calls.push_back("land");
  }
  void emergency() override {
    std::lock_guard<std::mutex> l(m);
    calls.push_back("emergency");
  }
  yv::LinkStatus status() const override { return {}; }
  std::mutex m;
  std::vector<yv::PilotInput> inputs;
  std::vector<std::string> calls;
};

FrameResult at(int k, const Eigen::Vector3d& position) {
  FrameResult r;
  r.index = static_cast<std::uint64_t>(k);
  r.frame.t = k / 30.0;
  PoseEstimate p;
  p.t = r.frame.t;
  p.valid = true;
  p.world_from_body.linear() = rotation_from_rpy(0, 0, M_PI / 2);
  p.world_from_body.translation() = position;
  r.pose = p;
  return r;
}

std::shared_ptr<FakeLink> attach(PluginHarness& h) {
  return h.shared().view_for("source", nullptr)->get_or_create<FakeLink>(
      yv::command_link_name("127.0.0.1"), [] { return std::make_unique<FakeLink>(); });
}

const Eigen::Vector3d kStart(2.84, 3.0, 0.95);

}  // namespace

TEST(ControllerBebopOutput, DisarmedSendsOnlyHover) {
  PluginHarness h("plugin: controller\noutput: bebop\nvehicle_address: 127.0.0.1\n", PluginKind::kSink);
  auto link = attach(h);
  for (int k = 0; k < 60; ++k) h.write(at(k, kStart));
  h.close();
  EXPECT_TRUE(link->calls.empty());
  ASSERT_EQ(link->inputs.size(), 61u);  // one per frame, then hover at close
  for (const auto& in : link->inputs) {
    EXPECT_FALSE(in.flag);
    EXPECT_EQ(in.gaz, 0.0);
    EXPECT_EQ(in.yaw, 0.0);
  }
}

TEST(ControllerBebopOutput, ArmedTakesOffPilotsAndLands) {
  PluginHarness h(
      "plugin: controller\noutput: bebop\nvehicle_address: 127.0.0.1\narm: true\ntakeoff_s: 0.3\n"
      "settle_hold_s: 0.2\nlanding_s: 0.3\nlaps: 0.02\nramp_s: 0.1\n",
      PluginKind::kSink);
  auto link = attach(h);
  int k = 0;
  for (; k < 15; ++k) h.write(at(k, kStart));
  for (; k < 30; ++k) h.write(at(k, kStart - Eigen::Vector3d(0.2, 0, 0)));  // settling, 20 cm short in x
  for (; k < 120; ++k) h.write(at(k, kStart));
  h.close();
  ASSERT_GE(link->calls.size(), 2u);
  EXPECT_EQ(link->calls.front(), "take_off");
  EXPECT_EQ(link->calls.back(), "land");
  int right = 0;
  for (const auto& in : link->inputs)
    if (in.flag && in.roll > 0.05 && std::abs(in.pitch) < 0.01) ++right;  // +x facing +y: roll right
  EXPECT_GT(right, 3);
}

TEST(ControllerBebopOutput, NoLinkInTheRunIsAnErrorAtTheFirstFrame) {
  PluginHarness h("plugin: controller\noutput: bebop\nvehicle_address: 127.0.0.1\n", PluginKind::kSink);
  try {
    h.write(at(0, kStart));
    FAIL() << "no error";
  } catch (const StageError& e) {
    EXPECT_NE(std::string(e.what()).find("no vehicle link to 127.0.0.1"), std::string::npos) << e.what();
  }
}

// A drone standing on the floor has estimates a few millimetres either side of it: arming it
// there must take off, not trip the geofence (whose margin lies below the floor at the bottom);
// an estimate a margin under the floor (a wrong pose) still lands it.
TEST(ControllerBebopOutput, EstimatesJustBelowTheFloorDoNotTripTheGeofence) {
  PluginHarness h("plugin: controller\noutput: bebop\nvehicle_address: 127.0.0.1\narm: true\n", PluginKind::kSink);
  auto link = attach(h);
  const Eigen::Vector3d floor(kStart.x(), kStart.y(), -0.004);
  int k = 0;
  for (; k < 30; ++k) h.write(at(k, floor));
  {
    std::lock_guard<std::mutex> l(link->m);
    ASSERT_EQ(link->calls.size(), 1u);
    EXPECT_EQ(link->calls.front(), "take_off");
  }
  h.write(at(k++, Eigen::Vector3d(kStart.x(), kStart.y(), -0.35)));  // 0.35 m under the floor
  h.close();
  std::lock_guard<std::mutex> l(link->m);
  ASSERT_GE(link->calls.size(), 2u);
  EXPECT_EQ(link->calls[1], "land");
}
