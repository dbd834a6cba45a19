// Without a master, a ROS plugin fails at configure with a message naming the URI tried,
// instead of blocking forever in roscpp's "waiting for master".
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>

#include "ros_master.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/testkit.hpp"

using namespace yolotag;

TEST(RosWithoutMaster, ConfigureFailsFastNamingTheMasterUri) {
  // roscpp reads the variable at ros::init, the first thing configure does; this process
  // has no other ROS test, so it is set before that.
  const std::string home = ros1::testing::make_temp_dir("yolotag_ros_home_");
  setenv("ROS_HOME", home.c_str(), 1);
  setenv("ROS_IP", "127.0.0.1", 1);
  setenv("ROS_MASTER_URI", "http://127.0.0.1:9/", 1);  // discard port: nothing answers
  const auto t0 = std::chrono::steady_clock::now();
  for (const char* snippet : {"plugin: ros\n", "plugin: ros_image\n"}) {
    try {
      testkit::PluginHarness h(snippet, std::string(snippet).find("image") != std::string::npos
                                            ? PluginKind::kSource
                                            : PluginKind::kSink);
      FAIL() << snippet << " configured without a master";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("ROS_MASTER_URI"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("http://127.0.0.1:9/"), std::string::npos) << e.what();
    }
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  std::filesystem::remove_all(home);
}
