// Test detector: one detection per frame whose id is the image's first pixel value; a schema
// with every parameter type, for validation tests.
#include <chrono>
#include <ctime>
#include <thread>

#include "yolotag/detector.hpp"
#include "injected_failure.hpp"
#include "yolotag/plugin.hpp"

namespace {
using namespace yolotag;

class TestDetector final : public Detector {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_int("decimate", 2).range(1, 8).describe("an int with a range");
    s.add_double("threshold", 0.5).range(0.0, 1.0).describe("a double with a range");
    s.add_enum("family", {"tag36h11", "tag25h9"}, "tag36h11").describe("an enum");
    s.add_bool("refine", true).describe("a bool");
    s.add_double_list("offset", {0.0, 0.0}).size(2).describe("a list of exactly 2 numbers");
    s.add("model", ParamType::kPath).optional().existing().describe("a path that must exist");
    s.add_string("label", "x").describe("a string");
    s.add_double("sleep_ms", 0.0).range(0, 10000).describe("simulated work per frame");
    s.add_double("busy_ms", 0.0).range(0, 10000).describe("CPU work per frame: spins until its thread used this much");
    test::InjectedFailure::declare(s);
    s.add_bool("confidence_is_camera_width", false).describe("report the camera model's width / 1000 as confidence");
    return s;
  }
  void configure(const Params& p, const StageContext& c) override {
    threshold_ = p.get_double("threshold");
    sleep_ms_ = p.get_double("sleep_ms");
    busy_ms_ = p.get_double("busy_ms");
    failure_.configure(p);
    if (p.get_bool("confidence_is_camera_width")) threshold_ = c.camera ? c.camera->width() / 1000.0 : 0.0;
  }
  std::vector<Detection> detect(const Frame& f) override {
    failure_.check(std::int64_t(f.seq), "test detector");
    if (sleep_ms_ > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(sleep_ms_));
    if (busy_ms_ > 0) {
      // The thread's own CPU clock: the same work whatever the machine's load.
      const double until = thread_ms() + busy_ms_;
      volatile double x = 0;
      while (thread_ms() < until) x = x + 1;
    }
    Detection d;
    d.id = f.image.empty() ? -1 : int(f.image.at<unsigned char>(0, 0));
    d.confidence = threshold_;
    for (int i = 0; i < 4; ++i) d.corners[i] = cv::Point2d(i, 2 * i);
    d.detector = "test_detector";
    return {d};
  }

 private:
  static double thread_ms() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }
  double threshold_ = 0.5, sleep_ms_ = 0, busy_ms_ = 0;
  test::InjectedFailure failure_;
};
}  // namespace

YOLOTAG_PLUGIN(TestDetector, "test_detector", yolotag::PluginKind::kDetector, "0.1.0",
               "Fake detections for runner tests", yolotag::kNeedsNothing)
