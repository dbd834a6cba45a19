#include "yolotag_eval/alignment.hpp"

#include <cmath>

#include <Eigen/SVD>

#include "yolotag_eval/errors.hpp"
#include "yolotag_eval/trajectory.hpp"

namespace yolotag::eval {

AlignMode parse_align_mode(const std::string& text) {
  if (text == "none") return AlignMode::kNone;
  if (text == "se2") return AlignMode::kSe2;
  if (text == "se3") return AlignMode::kSe3;
  if (text == "sim3") return AlignMode::kSim3;
  throw EvalError("--align must be one of none, se2, se3, sim3, not '" + text + "'");
}

const char* to_string(AlignMode mode) {
  switch (mode) {
    case AlignMode::kNone: return "none";
    case AlignMode::kSe2: return "se2";
    case AlignMode::kSe3: return "se3";
    case AlignMode::kSim3: return "sim3";
  }
  return "?";
}

double Alignment::apply_yaw(double yaw) const {
  if (std::isnan(yaw)) return yaw;
  const Eigen::Matrix3d r = rotation * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

double Alignment::yaw() const { return std::atan2(rotation(1, 0), rotation(0, 0)); }

namespace {

// Umeyama in D dimensions on the given points (columns). Returns R, t, s with
// dst ~ s R src + t; `with_scale` false keeps s = 1.
template <int D>
void umeyama(const Eigen::Matrix<double, D, Eigen::Dynamic>& src,
             const Eigen::Matrix<double, D, Eigen::Dynamic>& dst, bool with_scale,
             Eigen::Matrix<double, D, D>& r, Eigen::Matrix<double, D, 1>& t, double& s) {
  const double n = static_cast<double>(src.cols());
  const Eigen::Matrix<double, D, 1> mu_s = src.rowwise().mean();
  const Eigen::Matrix<double, D, 1> mu_d = dst.rowwise().mean();
  const Eigen::Matrix<double, D, Eigen::Dynamic> xs = src.colwise() - mu_s;
  const Eigen::Matrix<double, D, Eigen::Dynamic> xd = dst.colwise() - mu_d;
  const Eigen::Matrix<double, D, D> sigma = xd * xs.transpose() / n;
  Eigen::JacobiSVD<Eigen::Matrix<double, D, D>> svd(sigma, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, D, 1> sdiag = Eigen::Matrix<double, D, 1>::Ones();
  // No reflections: flip the weakest axis when det(U V^T) < 0.
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) sdiag(D - 1) = -1;
  r = svd.matrixU() * sdiag.asDiagonal() * svd.matrixV().transpose();
  s = 1.0;
  if (with_scale) {
    const double var_s = xs.squaredNorm() / n;
    if (!(var_s > 1e-18)) throw EvalError("sim3 alignment: the estimate has no spread (all points equal)");
    s = svd.singularValues().dot(sdiag) / var_s;
  }
  t = mu_d - s * r * mu_s;
}

}  // namespace

Alignment fit_alignment(const std::vector<Eigen::Vector3d>& est,
                        const std::vector<Eigen::Vector3d>& gt, AlignMode mode) {
  if (est.size() != gt.size())
    throw EvalError("alignment: " + std::to_string(est.size()) + " estimate points but " +
                    std::to_string(gt.size()) + " ground-truth points (they must be paired)");
  Alignment a;
  a.mode = mode;
  if (mode == AlignMode::kNone) return a;
  const std::size_t need = mode == AlignMode::kSe2 ? 2 : 3;
  if (est.size() < need)
    throw EvalError(std::string("alignment ") + to_string(mode) + " needs at least " +
                    std::to_string(need) + " paired samples, got " + std::to_string(est.size()));
  const Eigen::Index n = static_cast<Eigen::Index>(est.size());
  if (mode == AlignMode::kSe2) {
    Eigen::Matrix<double, 2, Eigen::Dynamic> s(2, n), d(2, n);
    double dz = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      s.col(i) = est[i].head<2>();
      d.col(i) = gt[i].head<2>();
      dz += gt[i].z() - est[i].z();
    }
    Eigen::Matrix2d r;
    Eigen::Vector2d t;
    double scale;
    umeyama<2>(s, d, false, r, t, scale);
    a.rotation.setIdentity();
    a.rotation.topLeftCorner<2, 2>() = r;
    a.translation << t, dz / static_cast<double>(n);
    return a;
  }
  Eigen::Matrix<double, 3, Eigen::Dynamic> s(3, n), d(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    s.col(i) = est[i];
    d.col(i) = gt[i];
  }
  umeyama<3>(s, d, mode == AlignMode::kSim3, a.rotation, a.translation, a.scale);
  return a;
}

}  // namespace yolotag::eval
