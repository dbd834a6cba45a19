// sim_snapshot: one frame of the simulated lab as a PNG, and the flight paths as CSV, for the
// docs and for looking at what the sim renders.
//   sim_snapshot --preset paper --trajectory spiral_eight --time 3.0 --out frame.png
//   sim_snapshot --paths-csv paths.csv       (both eights, one lap, 20 samples a second)
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "frame_generator.hpp"
#include "yolotag/geometry.hpp"

namespace ys = yolotag::sim;

namespace {

int usage() {
  std::cerr << "usage: sim_snapshot [--preset clean|paper|hard] [--trajectory spiral_eight|rect_eight]\n"
               "                    [--time SECONDS] [--seed N] [--camera FILE] [--map FILE] --out FILE.png\n"
               "       sim_snapshot --paths-csv FILE.csv\n";
  return 2;
}

std::unique_ptr<ys::Path> path_of(const std::string& name) {
  if (name == "spiral_eight") return ys::make_spiral_eight(ys::EightShape{}, 0.4);
  if (name == "rect_eight") return ys::make_rect_eight(ys::EightShape{}, 0.4);
  throw std::invalid_argument("unknown trajectory " + name);
}

}  // namespace

int main(int argc, char** argv) {
  std::string preset = "paper", trajectory = "spiral_eight", out, paths_csv;
  std::string camera = YOLOTAG_SOURCE_DIR "/pipelines/config/bebop2_camera.yaml";
  std::string map = YOLOTAG_SOURCE_DIR "/pipelines/config/lab_wall_map.yaml";
  double time = 3.0;
  long seed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--preset") preset = value();
    else if (a == "--trajectory") trajectory = value();
    else if (a == "--time") time = std::atof(value().c_str());
    else if (a == "--seed") seed = std::atol(value().c_str());
    else if (a == "--camera") camera = value();
    else if (a == "--map") map = value();
    else if (a == "--out") out = value();
    else if (a == "--paths-csv") paths_csv = value();
    else return usage();
  }
  try {
    if (!paths_csv.empty()) {
      std::ofstream csv(paths_csv);
      csv << "trajectory,t,x,y,z,speed\n";
      for (const std::string name : {"spiral_eight", "rect_eight"}) {
        const auto p = path_of(name);
        for (double t = 0; t <= p->lap_duration(); t += 0.05) {
          const Eigen::Vector3d x = p->derivative(t, 0);
          csv << name << "," << t << "," << x.x() << "," << x.y() << "," << x.z() << "," << p->derivative(t, 1).norm()
              << "\n";
        }
      }
      return 0;
    }
    if (out.empty()) return usage();
    Eigen::Isometry3d body_from_camera = Eigen::Isometry3d::Identity();
    body_from_camera.linear() = yolotag::link_from_optical();
    body_from_camera.translation() = Eigen::Vector3d(0.09, 0, 0);
    ys::SimSettings s;
    s.realism = ys::make_preset(preset);
    s.seed = static_cast<std::uint64_t>(seed);
    s.duration_s = time + 1.0;
    ys::FrameGenerator gen(yolotag::CameraModel::load_yaml(camera), yolotag::LandmarkMap::load_yaml(map), body_from_camera,
                           path_of(trajectory), s);
    // The delivered frame nearest to `time`.
    std::size_t best = 0;
    for (std::size_t k = 0; k < gen.frame_count(); ++k)
      if (std::abs(gen.nominal_index(k) / s.fps - time) < std::abs(gen.nominal_index(best) / s.fps - time)) best = k;
    const yolotag::Frame f = gen.frame(best);
    if (!cv::imwrite(out, f.image)) throw std::runtime_error("cannot write " + out);
    std::cout << out << ": frame " << f.seq << " at t = " << f.t << " s, " << f.gt_markers.size() << " markers in view\n";
  } catch (const std::exception& e) {
    std::cerr << "sim_snapshot: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
