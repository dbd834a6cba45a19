#pragma once
// Synthetic trajectories for the evaluation tests: the lab's figure eight (about 3.6 m by
// 3.0 m at 0.95 m altitude, as in paper-facts.md), sampled at 30 Hz.

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "yolotag_eval/trajectory.hpp"

namespace yolotag::eval::synth {

inline Eigen::Vector3d eight_at(double s) {
  return {2.8 + 1.8 * std::sin(s), 3.0 + 1.5 * std::sin(s) * std::cos(s), 0.95 + 0.05 * std::sin(3 * s)};
}

// n samples over one loop of the eight, 30 Hz from t0; yaw near constant (facing +y).
inline Trajectory eight(std::size_t n, double t0 = 0.0, double noise = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise > 0 ? noise : 1.0);
  std::vector<double> t, yaw;
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(n - 1);
    Eigen::Vector3d q = eight_at(s);
    if (noise > 0) {
      const double dx = g(rng), dy = g(rng), dz = g(rng);  // in this order: reproducible
      q += Eigen::Vector3d(dx, dy, dz);
    }
    t.push_back(t0 + static_cast<double>(i) / 30.0);
    p.push_back(q);
    yaw.push_back(M_PI / 2 + 0.1 * std::sin(s));
  }
  return make_trajectory("eight", t, p, yaw);
}

}  // namespace yolotag::eval::synth
