// Gains on the simulated Bebop2: flies the control law (with its latency compensation) on the
// flight model along both eights, with the loop's latency in frames and noise on the pose, and
// prints the worst and RMS deviation from the reference for a grid of gains. The controller's
// defaults come from this (docs/control.md); nothing here looks at the test flights.
//   build/bin/tune_controller_gains [--latency-frames N] [--noise-mm S] [--fps F]
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <random>
#include <string>

#include "control_law.hpp"
#include "controller.hpp"
#include "yolotag/trajectory/reference.hpp"
#include "yolotag_eval/curve_distance.hpp"
#include "yolotag/vehicle/quadrotor.hpp"

using namespace yolotag;
namespace yc = yolotag::control;
namespace yt = yolotag::trajectory;
namespace yv = yolotag::vehicle;

struct Result {
  double worst = 0, rms = 0, hausdorff = 0, frechet = 0;
  bool landed_early = false;
};

Result fly(const yc::ControllerSettings& base, bool rect, int latency_frames, double noise_m, double fps,
           unsigned seed) {
  yt::EightShape shape;
  auto ref = yt::make_path_reference(rect ? std::unique_ptr<yt::Path>(yt::make_rect_eight(shape, 0.4))
                                          : std::unique_ptr<yt::Path>(yt::make_spiral_eight(shape, 0.4)),
                                     M_PI / 2);
  const yt::ReferenceSample start = ref->at(0);
  const double lap = ref->duration();
  yc::ControllerSettings cs = base;
  cs.sequence.arm = true;
  cs.sequence.fence_min = {0.3, 0.45, 0.0};
  cs.sequence.fence_max = {5.8, 5.7, 2.14};
  yc::Controller controller(cs, std::move(ref));
  auto check = yt::make_path_reference(rect ? std::unique_ptr<yt::Path>(yt::make_rect_eight(shape, 0.4))
                                            : std::unique_ptr<yt::Path>(yt::make_spiral_eight(shape, 0.4)),
                                       M_PI / 2);
  yv::Quadrotor drone;
  drone.reset({start.position.x(), start.position.y(), 0.06}, start.yaw);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  std::deque<yv::VehicleCommand> pipe(static_cast<std::size_t>(latency_frames + 1));
  Result r;
  std::vector<Eigen::Vector3d> flown, wanted;
  for (double t = 0; t <= lap; t += 0.01) wanted.push_back(check->at(t).position);
  double sum2 = 0;
  int n = 0;
  const double dt = 1.0 / fps;
  for (int k = 0; k < static_cast<int>(90 * fps); ++k) {
    const double t = k * dt;
    Eigen::Isometry3d pose = drone.state().world_from_body();
    // z first: the order gcc gave the draws as one call's arguments (C++ leaves it open), so the
    // documented tuning reproduces with either compiler.
    const double nz = noise(rng), ny = noise(rng), nx = noise(rng);
    pose.translation() += Eigen::Vector3d(nx, ny, nz);
    const yc::ControllerOutput out = controller.on_frame(t, pose);
    if (out.step.following) flown.push_back(drone.state().position);
    if (out.step.phase == yc::Phase::kFlying) {
      const double e = (drone.state().position - out.reference.position).norm();
      r.worst = std::max(r.worst, e);
      sum2 += e * e;
      ++n;
    }
    if (out.step.phase == yc::Phase::kLanding && out.step.transition && controller.sequence().event() != "reference done: land")
      r.landed_early = true;
    pipe.push_back(out.command);
    yv::apply(pipe.front(), &drone);
    pipe.pop_front();
    for (int s = 0; s < 8; ++s) drone.step(dt / 8);
    if (controller.sequence().finished()) break;
  }
  if (!flown.empty()) {
    r.hausdorff = yolotag::eval::hausdorff(flown, wanted);
    r.frechet = yolotag::eval::discrete_frechet(flown, wanted);
  }
  r.rms = n ? std::sqrt(sum2 / n) : 0;
  return r;
}

int main(int argc, char** argv) {
  int latency = 6;
  double noise_mm = 5, fps = 30;
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--latency-frames")) latency = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--noise-mm")) noise_mm = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--fps")) fps = std::atof(argv[++i]);
  }
  std::printf("latency %d frames at %.0f fps, pose noise %.1f mm\n", latency, fps, noise_mm);
  std::printf("%5s %5s %5s %6s %6s %6s | %-27s | %-27s\n", "kp", "ki", "kd", "lat_ms", "lead", "smooth", "spiral Hausdorff/Frechet/max",
              "rect Hausdorff/Frechet/max (cm)");
  for (double kp : {1.0, 1.6, 2.4})
    for (double kd : {1.6, 2.4})
      for (double lat_ms : {1000.0 * latency / fps})
        for (double lead : {0.0, 0.12})
        for (double smooth : {0.0, 0.4, 0.8}) {
          yc::ControllerSettings cs;
          cs.gains.xy.kp = kp;
          cs.gains.xy.kd = kd;
          cs.latency_s = lat_ms / 1000;
          cs.attitude_lead_s = lead;
          cs.smoothing_s = smooth;
          Result s{}, q{};
          for (unsigned seed = 1; seed <= 3; ++seed) {
            const Result a = fly(cs, false, latency, noise_mm / 1000, fps, seed);
            const Result b = fly(cs, true, latency, noise_mm / 1000, fps, seed);
            s.hausdorff = std::max(s.hausdorff, a.hausdorff), s.frechet = std::max(s.frechet, a.frechet);
            s.worst = std::max(s.worst, a.worst), s.landed_early |= a.landed_early;
            q.hausdorff = std::max(q.hausdorff, b.hausdorff), q.frechet = std::max(q.frechet, b.frechet);
            q.worst = std::max(q.worst, b.worst), q.landed_early |= b.landed_early;
          }
          std::printf("%5.2f %5.2f %5.2f %6.0f %6.0f %6.0f | %8.2f %8.2f %8.2f %s | %8.2f %8.2f %8.2f %s\n", kp, cs.gains.xy.ki,
                      kd, lat_ms, lead * 1000, smooth * 1000, 100 * s.hausdorff, 100 * s.frechet, 100 * s.worst,
                      s.landed_early ? "!" : " ", 100 * q.hausdorff, 100 * q.frechet, 100 * q.worst,
                      q.landed_early ? "!" : " ");
        }
}
