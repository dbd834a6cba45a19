// Speed of the whole classic pipeline against bare libapriltag, in one run.
//
//   build/bin/bench_apriltag_pipeline [--frames N] [--dir FOLDER] [--threads T] [--decimate D]
//                                     [--repeats R] [--format png|pgm]
//
// 1. Renders N frames of the lab wall (the supersampling test renderer, Bebop2 camera, a
//    figure-eight path facing the wall, mild sensor noise) into FOLDER as PNG (or PGM, which
//    costs nothing to decode and so isolates the pipeline's own overhead), once (an existing
//    folder with N frames of that format is reused).
// 2. Bare loop: the frames preloaded into memory (grey), libapriltag with the same settings as
//    the pipeline's detector, one apriltag_detector_detect per frame, nothing else.
// 3. Pipeline: yolotag's runner on `camera (image folder) -> apriltag -> epnp -> csv`, from the
//    files, as `yolotag-run` would run it.
// Both are repeated R times, alternating; the medians and their ratio are printed.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "yolotag/apriltag/families.hpp"
#include "yolotag/apriltag/tag_renderer.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/runner.hpp"
#include "yolotag/testkit.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

struct Options {
  int frames = 300;
  fs::path dir;
  int threads = 1;
  double decimate = 2.0;
  int repeats = 3;
  std::string format = "png";
};

constexpr const char* kUsage =
    "usage: bench_apriltag_pipeline [--frames N] [--dir FOLDER] [--threads T] [--decimate D] [--repeats R]\n"
    "                               [--format png|pgm]\n";

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n%s", k.c_str(), kUsage);
      std::exit(2);
    }
    const std::string v = argv[i + 1];
    try {
      if (k == "--frames") o.frames = std::stoi(v);
      else if (k == "--dir") o.dir = v;
      else if (k == "--threads") o.threads = std::stoi(v);
      else if (k == "--decimate") o.decimate = std::stod(v);
      else if (k == "--repeats") o.repeats = std::stoi(v);
      else if (k == "--format") o.format = v;
      else {
        std::fprintf(stderr, "unknown option %s\n%s", k.c_str(), kUsage);
        std::exit(2);
      }
    } catch (const std::logic_error&) {  // std::stoi / std::stod: not a number, out of range
      std::fprintf(stderr, "option %s: '%s' is not a number\n", k.c_str(), v.c_str());
      std::exit(2);
    }
  }
  if (o.format != "png" && o.format != "pgm") {
    std::fprintf(stderr, "--format must be png or pgm\n");
    std::exit(2);
  }
  if (o.dir.empty()) o.dir = fs::path(YOLOTAG_BINARY_DIR) / "bench" / ("apriltag_frames_" + o.format);
  return o;
}

fs::path source_file(const std::string& rel) { return fs::path(YOLOTAG_SOURCE_DIR) / rel; }

void render_frames(const Options& o) {
  std::size_t have = 0;
  if (fs::is_directory(o.dir)) {
    for (const auto& e : fs::directory_iterator(o.dir)) have += e.path().extension() == "." + o.format;
  }
  if (have == static_cast<std::size_t>(o.frames)) return;
  fs::remove_all(o.dir);
  fs::create_directories(o.dir);
  const auto camera = yolotag::CameraModel::load_yaml(source_file("pipelines/config/bebop2_camera.yaml"));
  const auto map = yolotag::LandmarkMap::load_yaml(source_file("pipelines/config/lab_wall_map.yaml"));
  yolotag::CameraMount mount;
  mount.xyz = Eigen::Vector3d(0.09, 0, 0);
  const yolotag::apriltag::TagRenderer renderer(camera, {3, 110.0, 1.5});
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::printf("rendering %d frames into %s ...\n", o.frames, o.dir.c_str());
  for (int i = 0; i < o.frames; ++i) {
    // A figure eight 3.6 m x 3.0 m around (2.84, 3.0), 0.95 m high, facing the wall.
    const double s = 2 * M_PI * i / o.frames;
    Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
    body.linear() = yolotag::rotation_from_rpy(0, 0, M_PI / 2 + 0.1 * std::sin(s));
    body.translation() = Eigen::Vector3d(2.84 + 1.8 * std::sin(s), 3.0 + 1.5 * std::sin(2 * s), 0.95);
    cv::Mat img = renderer.render(map, "tag36h11", body * mount.body_from_camera());
    cv::Mat n(img.size(), CV_16SC1);
    cv::randn(n, 0, 2.0);
    cv::Mat noisy;
    img.convertTo(noisy, CV_16SC1);
    noisy += n;
    noisy.convertTo(img, CV_8UC1);
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05d.%s", i, o.format.c_str());
    cv::imwrite((o.dir / name).string(), img);
  }
}

// Frames per second of bare libapriltag over preloaded frames; `detections` counts markers.
double bare_loop(const std::vector<cv::Mat>& frames, const Options& o, std::size_t* detections) {
  auto family = yolotag::apriltag::create_family("tag36h11");
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family_bits(td, family.get(), 2);
  td->quad_decimate = static_cast<float>(o.decimate);
  td->quad_sigma = 0.0f;
  td->refine_edges = true;
  td->nthreads = o.threads;
  td->decode_sharpening = 0.25;
  *detections = 0;
  const auto t0 = Clock::now();
  for (const cv::Mat& f : frames) {
    image_u8_t im{f.cols, f.rows, static_cast<int32_t>(f.step[0]), const_cast<uint8_t*>(f.ptr<uint8_t>(0))};
    zarray_t* found = apriltag_detector_detect(td, &im);
    *detections += static_cast<std::size_t>(zarray_size(found));
    apriltag_detections_destroy(found);
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  apriltag_detector_destroy(td);
  return static_cast<double>(frames.size()) / s;
}

yolotag::RunStats pipeline(const Options& o, const yolotag::PluginRegistry& registry, const fs::path& out_dir) {
  const std::string yaml =
      "camera: {calibration: " + source_file("pipelines/config/bebop2_camera.yaml").string() +
      ", mount: {xyz: [0.09, 0, 0], rpy_deg: [0, 0, 0]}}\n"
      "map: " + source_file("pipelines/config/lab_wall_map.yaml").string() + "\n"
      "source: {plugin: camera, path: " + o.dir.string() + ", grayscale: true}\n"
      "detector: {plugin: apriltag, decimate: " + std::to_string(o.decimate) +
      ", threads: " + std::to_string(o.threads) + "}\n"
      "solver: {plugin: epnp}\n"
      "sinks: [{plugin: csv, path: " + (out_dir / "poses.csv").string() + "}]\n";
  const auto config = yolotag::load_pipeline_text(yaml, "bench pipeline", out_dir, {}, registry);
  yolotag::RunOptions run;
  return yolotag::run_pipeline(config, run);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  render_frames(o);

  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.dir)) {
    if (e.path().extension() == "." + o.format) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<cv::Mat> frames;
  for (const auto& f : files) frames.push_back(cv::imread(f.string(), cv::IMREAD_GRAYSCALE));

  const auto registry = yolotag::testkit::PluginHarness::make_registry({});
  const fs::path out_dir = fs::path(YOLOTAG_BINARY_DIR) / "bench" / "apriltag_pipeline_out";
  fs::create_directories(out_dir);

  std::vector<double> bare, pipe;
  std::size_t detections = 0;
  yolotag::RunStats last;
  for (int r = 0; r < o.repeats; ++r) {
    bare.push_back(bare_loop(frames, o, &detections));
    last = pipeline(o, registry, out_dir);
    if (!last.error.empty()) {
      std::fprintf(stderr, "pipeline failed: %s\n", last.error.c_str());
      return 1;
    }
    pipe.push_back(last.fps);
    std::printf("repeat %d: bare %.1f FPS, pipeline %.1f FPS (%llu frames, %llu valid poses)\n", r + 1, bare.back(),
                pipe.back(), static_cast<unsigned long long>(last.frames),
                static_cast<unsigned long long>(last.valid_poses));
  }
  std::printf("\n%zu frames 856x480, decimate %.1f, %d detector thread(s), %zu markers per pass\n", frames.size(),
              o.decimate, o.threads, detections);
  std::printf("bare libapriltag loop (preloaded frames): %.1f FPS (median of %d)\n", median(bare), o.repeats);
  std::printf("whole pipeline (%s folder -> apriltag -> epnp -> csv): %.1f FPS (median of %d)\n", o.format.c_str(),
              median(pipe), o.repeats);
  std::printf("ratio pipeline / bare: %.2f\n\n", median(pipe) / median(bare));
  std::printf("%s\n", last.to_table().c_str());
  return 0;
}
