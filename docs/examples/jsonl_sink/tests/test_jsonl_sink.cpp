#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <yolotag/testkit.hpp>

TEST(JsonlSink, WritesOneObjectPerFrame) {
  const std::string out = "frames.jsonl";
  yolotag::testkit::HarnessOptions options;
  options.plugin_path = {YOLOTAG_BINARY_DIR "/plugins"};  // where yolotag_add_plugin puts it
  {
    yolotag::testkit::PluginHarness sink("plugin: jsonl\npath: " + out, yolotag::PluginKind::kSink, options);
    yolotag::FrameResult r;
    r.index = 3;
    r.frame.t = 0.1;
    yolotag::PoseEstimate p;
    p.valid = true;
    p.world_from_body.translation() = Eigen::Vector3d(1, 2, 3);
    r.pose = p;
    sink.write(r);
    r.index = 4;
    r.pose->valid = false;
    sink.write(r);
    sink.close();
  }
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(),
            "{\"frame\": 3, \"t\": 0.100000, \"valid\": true, \"x\": 1.000000, \"y\": 2.000000, \"z\": 3.000000, \"yaw\": 0.000000}\n"
            "{\"frame\": 4, \"t\": 0.100000, \"valid\": false}\n");
}
