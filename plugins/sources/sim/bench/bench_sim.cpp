// Render speed of the sim source, one thread, at the Bebop2's 856x480.
//   build/bin/bench_sim --benchmark_min_time=2
// FPS counters are frames per CPU second (what one core sustains). OpenCV's own thread pool
// (cv::resize, cv::cvtColor) is switched off so that the process uses one core.
#include <benchmark/benchmark.h>

#include <memory>

#include <opencv2/core/utility.hpp>

#include "frame_generator.hpp"
#include "motion_blur.hpp"
#include "yolotag/geometry.hpp"

namespace ys = yolotag::sim;

namespace {

struct World {
  yolotag::CameraModel camera = yolotag::CameraModel::load_yaml(YOLOTAG_SOURCE_DIR "/pipelines/config/bebop2_camera.yaml");
  yolotag::LandmarkMap map = yolotag::LandmarkMap::load_yaml(YOLOTAG_SOURCE_DIR "/pipelines/config/lab_wall_map.yaml");
  Eigen::Isometry3d body_from_camera = [] {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = yolotag::link_from_optical();
    t.translation() = Eigen::Vector3d(0.09, 0, 0);
    return t;
  }();
};

const World& world() {
  static const World w = [] {
    cv::setNumThreads(1);
    return World{};
  }();
  return w;
}

std::unique_ptr<ys::FrameGenerator> generator(const std::string& preset, bool color = true) {
  ys::SimSettings s;
  s.color = color;
  s.realism = ys::make_preset(preset);
  return std::make_unique<ys::FrameGenerator>(world().camera, world().map, world().body_from_camera,
                                              ys::make_spiral_eight(ys::EightShape{}, 0.4), s);
}

void set_fps(benchmark::State& state) {
  state.counters["FPS"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// A whole frame as the source delivers it (render, blur, sensor, compression, ground truth),
// colour (BGR, the default) or grey (`color: false`),
// cycling through the lap so that every view of the room counts.
void BM_Frame(benchmark::State& state, const std::string& preset, bool color = true) {
  auto gen = generator(preset, color);
  std::size_t k = 0;
  for (auto _ : state) {
    yolotag::Frame f = gen->frame(k);
    benchmark::DoNotOptimize(f.image.data);
    k = (k + 7) % gen->frame_count();
  }
  set_fps(state);
}
BENCHMARK_CAPTURE(BM_Frame, clean, std::string("clean"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Frame, paper, std::string("paper"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Frame, hard, std::string("hard"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Frame, clean_grey, std::string("clean"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Frame, paper_grey, std::string("paper"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Frame, hard_grey, std::string("hard"), false)->Unit(benchmark::kMillisecond);

// The sharp render alone (room, markers, occluders).
void BM_RenderSharp(benchmark::State& state) {
  auto gen = generator("clean");
  cv::Mat img;
  std::vector<float> depth;
  std::size_t k = 0;
  for (auto _ : state) {
    gen->renderer().render(gen->world_from_camera(k / 30.0), &img, &depth);
    benchmark::DoNotOptimize(img.data);
    k = (k + 7) % gen->frame_count();
  }
  set_fps(state);
}
BENCHMARK(BM_RenderSharp)->Unit(benchmark::kMillisecond);

// Motion blur of an 8 ms (paper) or 20 ms (hard) exposure on the same sharp frame: the motion
// field, then every plane (luma for grey, 4:2:0 planes for colour).
void BM_MotionBlur(benchmark::State& state, double exposure_ms, bool color) {
  auto gen = generator("clean");
  cv::Mat img;
  std::vector<float> depth;
  const double t = 7.0, half = 0.5e-3 * exposure_ms;
  ys::ExposurePoses poses{gen->world_from_camera(t - half), gen->world_from_camera(t), gen->world_from_camera(t + half)};
  gen->renderer().render(poses.mid, &img, &depth);
  const ys::PlanarImage sharp = color ? ys::PlanarImage::yuv420_from_bgr(img) : ys::PlanarImage::grey_from_bgr(img);
  for (auto _ : state) {
    ys::PlanarImage planes = sharp.clone();  // a copy of the planes: ~0.05 ms
    ys::apply_motion_blur(ys::exposure_motion_field(gen->renderer(), depth, poses), &planes);
    benchmark::DoNotOptimize(planes.plane(0).data);
  }
  set_fps(state);
}
BENCHMARK_CAPTURE(BM_MotionBlur, paper_grey, 8.0, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MotionBlur, paper_color, 8.0, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MotionBlur, hard_color, 20.0, true)->Unit(benchmark::kMillisecond);

// Sensor stages of the paper preset, each alone, on grey and colour planes.
void BM_Sensor(benchmark::State& state, ys::SensorOptions o, bool color) {
  auto gen = generator("clean");
  cv::Mat sharp;
  std::vector<float> depth;
  gen->renderer().render(gen->world_from_camera(7.0), &sharp, &depth);
  ys::Sensor sensor(sharp.cols, sharp.rows, o);
  std::uint64_t seed = 0;
  for (auto _ : state) {
    ys::PlanarImage img = color ? ys::PlanarImage::yuv420_from_bgr(sharp) : ys::PlanarImage::grey_from_bgr(sharp);
    sensor.apply(&img, 1.02, ++seed);
    benchmark::DoNotOptimize(img.plane(0).data);
  }
  set_fps(state);
}
BENCHMARK_CAPTURE(BM_Sensor, noise_vignetting_grey, ys::SensorOptions{0.25, 1.5, 0.04, 0}, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sensor, noise_vignetting_color, ys::SensorOptions{0.25, 1.5, 0.04, 0}, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sensor, jpeg85_grey, ys::SensorOptions{0.0, 0.0, 0.0, 85}, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sensor, jpeg85_color, ys::SensorOptions{0.0, 0.0, 0.0, 85}, true)->Unit(benchmark::kMillisecond);

// The conversions in and out of the planes (included in the sensor rows above: from BGR only).
void BM_Planes(benchmark::State& state, bool color) {
  auto gen = generator("clean");
  cv::Mat sharp;
  std::vector<float> depth;
  gen->renderer().render(gen->world_from_camera(7.0), &sharp, &depth);
  for (auto _ : state) {
    ys::PlanarImage img = color ? ys::PlanarImage::yuv420_from_bgr(sharp) : ys::PlanarImage::grey_from_bgr(sharp);
    cv::Mat out = color ? img.to_bgr() : img.to_grey();
    benchmark::DoNotOptimize(out.data);
  }
  set_fps(state);
}
BENCHMARK_CAPTURE(BM_Planes, grey, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Planes, color, true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
