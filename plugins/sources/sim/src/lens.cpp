#include "lens.hpp"

#include <cmath>
#include <stdexcept>

namespace yolotag::sim {

CameraModel rendering_lens(const CameraModel& calibrated, double distortion_scale) {
  std::array<double, 5> d = calibrated.distortion();
  for (double& k : d) k *= distortion_scale;
  return CameraModel(calibrated.width(), calibrated.height(), calibrated.K(), d, calibrated.name());
}

Eigen::Vector2d undistort_pixel(const CameraModel& lens, const Eigen::Vector2d& pixel) {
  const cv::Matx33d& K = lens.K();
  const auto& k = lens.distortion();  // k1 k2 p1 p2 k3
  const double yd = (pixel.y() - K(1, 2)) / K(1, 1);
  const double xd = (pixel.x() - K(0, 2) - K(0, 1) * yd) / K(0, 0);
  double x = xd, y = yd;
  for (int it = 0; it < 30; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
    const double dradial = k[0] + r2 * (2 * k[1] + 3 * r2 * k[4]);  // d radial / d r2
    const double fx = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x) - xd;
    const double fy = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y - yd;
    const double j00 = radial + 2 * x * x * dradial + 2 * k[2] * y + 6 * k[3] * x;
    const double j01 = 2 * x * y * dradial + 2 * k[2] * x + 2 * k[3] * y;
    const double j10 = 2 * x * y * dradial + 2 * k[2] * x + 2 * k[3] * y;
    const double j11 = radial + 2 * y * y * dradial + 6 * k[2] * y + 2 * k[3] * x;
    const double det = j00 * j11 - j01 * j10;
    if (std::abs(det) < 1e-12) break;
    const double dx = (fx * j11 - fy * j01) / det, dy = (fy * j00 - fx * j10) / det;
    x -= dx;
    y -= dy;
    if (std::abs(dx) + std::abs(dy) < 1e-14) return {x, y};
  }
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  const double ex = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x) - xd;
  const double ey = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y - yd;
  if (std::abs(ex) + std::abs(ey) > 1e-10)
    throw std::invalid_argument("lens distortion cannot be inverted at pixel (" + std::to_string(pixel.x()) + ", " +
                                std::to_string(pixel.y()) + "): distortion too strong for the image size");
  return {x, y};
}

RayTable::RayTable(const CameraModel& lens) : width_(lens.width()), height_(lens.height()) {
  const std::size_t n = static_cast<std::size_t>(width_) * height_;
  x_.resize(n);
  y_.resize(n);
  z_.resize(n);
  for (int r = 0; r < height_; ++r)
    for (int c = 0; c < width_; ++c) {
      const Eigen::Vector2d u = undistort_pixel(lens, Eigen::Vector2d(c, r));
      const Eigen::Vector3d d = Eigen::Vector3d(u.x(), u.y(), 1.0).normalized();
      const std::size_t i = static_cast<std::size_t>(r) * width_ + c;
      x_[i] = static_cast<float>(d.x());
      y_[i] = static_cast<float>(d.y());
      z_[i] = static_cast<float>(d.z());
    }
}

}  // namespace yolotag::sim
