// The camera source on real files: an image folder, a glob, a video written with FFmpeg
// (MJPEG and, where the FFmpeg build has an H.264 encoder, H.264), and bad paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "yolotag/errors.hpp"
#include "yolotag/testkit.hpp"

using namespace yolotag;
namespace fs = std::filesystem;

namespace {

fs::path fresh(const std::string& name) {
  fs::path d = fs::current_path() / "tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Frame i is a grey level of 10 * i with a bright square, so order and content can be checked.
cv::Mat numbered_frame(int i) {
  cv::Mat m(120, 160, CV_8UC3, cv::Scalar::all(8 * i));
  cv::rectangle(m, cv::Rect(20 + 5 * i, 30, 40, 40), cv::Scalar(255, 255, 255), cv::FILLED);
  return m;
}

double mean_grey(const cv::Mat& m) { return cv::mean(m)[0]; }

// Mean column of the pixels brighter than the frame's background (the square of numbered_frame).
double square_centre_x(const cv::Mat& bgr) {
  cv::Mat grey, mask;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 230, 255, cv::THRESH_BINARY);
  const cv::Moments m = cv::moments(mask, true);
  return m.m00 > 0 ? m.m10 / m.m00 : -1;
}

testkit::PluginHarness camera(const std::string& yaml) {
  return testkit::PluginHarness("plugin: camera\n" + yaml, PluginKind::kSource);
}

}  // namespace

TEST(CameraSource, ImageFolderInNameOrderWithTimestampsFromFps) {
  const fs::path dir = fresh("folder");
  // Written out of order; names decide the order.
  for (int i : {3, 0, 4, 1, 2}) cv::imwrite((dir / ("frame_" + std::to_string(i) + ".png")).string(), numbered_frame(i));
  std::ofstream(dir / "notes.txt") << "not an image";
  auto source = camera("path: " + dir.string() + "\nfps: 10");
  const auto frames = source.pull();
  ASSERT_EQ(frames.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(frames[i].seq, std::uint64_t(i));
    EXPECT_DOUBLE_EQ(frames[i].t, i / 10.0);
    EXPECT_EQ(frames[i].image.size(), cv::Size(160, 120));
    EXPECT_NEAR(mean_grey(frames[i].image), mean_grey(numbered_frame(i)), 0.01);
    EXPECT_FALSE(frames[i].gt_world_from_body.has_value());
  }
}

TEST(CameraSource, GlobStartAndMaxFramesAndGrayscale) {
  const fs::path dir = fresh("glob");
  for (int i = 0; i < 6; ++i) cv::imwrite((dir / ("a" + std::to_string(i) + ".png")).string(), numbered_frame(i));
  cv::imwrite((dir / "b0.png").string(), numbered_frame(9));
  auto source = camera("path: " + (dir / "a*.png").string() + "\nstart_frame: 1\nmax_frames: 3\ngrayscale: true");
  const auto frames = source.pull();
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].seq, 1u);
  EXPECT_EQ(frames[0].image.type(), CV_8UC1);
  EXPECT_NEAR(mean_grey(frames[2].image), mean_grey(numbered_frame(3)), 0.5);
}

class CameraSourceVideo : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(CameraSourceVideo, DecodesAGeneratedVideoInOrder) {
  const auto [fourcc, ext] = GetParam();
  const fs::path dir = fresh("video_" + fourcc);
  const fs::path file = dir / ("clip" + ext);
  cv::VideoWriter writer(file.string(), cv::CAP_FFMPEG,
                         cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), 25.0, cv::Size(160, 120));
  if (!writer.isOpened()) GTEST_SKIP() << "this FFmpeg build cannot encode " << fourcc;
  for (int i = 0; i < 20; ++i) writer.write(numbered_frame(i));
  writer.release();
  auto source = camera("path: " + file.string());
  const auto frames = source.pull();
  ASSERT_EQ(frames.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(frames[i].t, i / 25.0, 1e-3) << "frame " << i;
    // Lossy codecs shift grey levels; the bright square's position survives them.
    EXPECT_NEAR(square_centre_x(frames[i].image), 40.0 + 5 * i, 1.0) << "frame " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Codecs, CameraSourceVideo,
                         ::testing::Values(std::make_pair(std::string("MJPG"), std::string(".avi")),
                                           std::make_pair(std::string("avc1"), std::string(".mp4"))),
                         [](const auto& info) { return info.param.first; });

TEST(CameraSource, BadPathsAreConfigurationErrorsNamingThePath) {
  const fs::path dir = fresh("bad");
  try {
    camera("path: " + (dir / "missing.mp4").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no such device, file or folder: " + (dir / "missing.mp4").string()), std::string::npos) << e.what();
  }
  try {
    camera("path: " + dir.string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no images"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "fake.mp4") << "garbage, not a video";
  EXPECT_THROW(camera("path: " + (dir / "fake.mp4").string()), ConfigError);
}

TEST(CameraSource, CorruptImageIsAStageErrorNamingTheFile) {
  const fs::path dir = fresh("corrupt");
  cv::imwrite((dir / "0.png").string(), numbered_frame(0));
  std::ofstream(dir / "1.png") << "truncated";
  auto source = camera("path: " + dir.string());
  ASSERT_EQ(source.pull(1).size(), 1u);
  try {
    source.pull(1);
    FAIL();
  } catch (const StageError& e) {
    EXPECT_NE(std::string(e.what()).find("1.png"), std::string::npos) << e.what();
  }
}
