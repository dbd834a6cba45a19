// The `ros_image` source against a real rosmaster, fed by a rospy publisher in another
// process.
#include <gtest/gtest.h>

#include <cmath>

#include "ros_master.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/testkit.hpp"

using namespace yolotag;
using yolotag::ros1::testing::ChildProcess;
using yolotag::ros1::testing::python_command;
using yolotag::testkit::PluginHarness;

namespace {

const std::string kScript =
    std::string(YOLOTAG_SOURCE_DIR) + "/plugins/sources/ros_image/tests/pub_images.py";

// The publisher's pattern, BGR (or gray).
cv::Mat pattern(int k, int channels) {
  cv::Mat m(30, 40, channels == 1 ? CV_8UC1 : CV_8UC3);
  for (int r = 0; r < 30; ++r)
    for (int c = 0; c < 40; ++c)
      for (int ch = 0; ch < channels; ++ch)
        m.ptr<uint8_t>(r)[c * channels + ch] = static_cast<uint8_t>((7 * k + 3 * r + 5 * c + 11 * ch) % 256);
  return m;
}

// Frames until the stream ends (idle_timeout).
std::vector<Frame> receive(PluginHarness& h) { return h.pull(); }

}  // namespace

TEST(RosImage, LiveImagesOfEveryEncodingArrivePixelExact) {
  for (const std::string enc : {"bgr8", "rgb8", "mono8", "png"}) {
    const std::string topic = "/test_" + enc + "/image_raw";
    PluginHarness h("plugin: ros_image\ntopic: " + topic + "\ntype: " +
                        (enc == "png" ? "compressed" : "image") + "\nidle_timeout: 1.5\n",
                    PluginKind::kSource);
    EXPECT_TRUE(dynamic_cast<Source&>(h.stage()).is_live());
    ChildProcess pub(python_command(kScript, {topic, enc, "20"}));
    const auto frames = receive(h);
    EXPECT_EQ(pub.wait(std::chrono::seconds(30)), 0) << pub.output();
    // A busy machine may replace an image before it is taken (live: newest wins), but most
    // arrive, in order, each exactly as sent.
    EXPECT_GE(frames.size(), 10u) << enc;
    double last_t = 0;
    for (const Frame& f : frames) {
      const int k = static_cast<int>(std::lround((f.t - 1700000000.0) / 0.05));
      ASSERT_GE(k, 0);
      ASSERT_LT(k, 20);
      EXPECT_GT(f.t, last_t);
      last_t = f.t;
      const cv::Mat want = pattern(k, enc == "mono8" ? 1 : 3);
      ASSERT_EQ(f.image.type(), want.type()) << enc;
      EXPECT_EQ(cv::norm(f.image, want, cv::NORM_INF), 0.0) << enc << " frame " << k;
    }
  }
}

TEST(RosImage, UnsupportedEncodingIsAStageErrorNamingTopicAndEncoding) {
  PluginHarness h("plugin: ros_image\ntopic: /depth/image_raw\nidle_timeout: 1.5\n", PluginKind::kSource);
  ChildProcess pub(python_command(kScript, {"/depth/image_raw", "16UC1", "5"}));
  try {
    h.pull();
    FAIL() << "16UC1 accepted";
  } catch (const StageError& e) {
    EXPECT_NE(std::string(e.what()).find("/depth/image_raw"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'16UC1'"), std::string::npos) << e.what();
  }
}

TEST(RosImage, SilentTopicIsAStageErrorAfterTheFirstImageTimeout) {
  PluginHarness h("plugin: ros_image\ntopic: /nobody/publishes\nfirst_image_timeout: 0.5\n",
                  PluginKind::kSource);
  try {
    h.pull();
    FAIL();
  } catch (const StageError& e) {
    EXPECT_NE(std::string(e.what()).find("/nobody/publishes"), std::string::npos) << e.what();
  }
}

static ::testing::Environment* const kMaster =
    ::testing::AddGlobalTestEnvironment(new yolotag::ros1::testing::RosMasterEnvironment);
