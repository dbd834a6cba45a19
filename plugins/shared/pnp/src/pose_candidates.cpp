#include "yolotag/pnp/pose_candidates.hpp"

#include "yolotag/pnp/projection.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>

namespace yolotag::pnp {

std::vector<CameraPose> solve_method(Method method, const PointSet& points) {
  std::vector<CameraPose> out;
  if (points.world.size() < 4) return out;
  std::vector<cv::Mat> rvecs, tvecs;
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  try {
    cv::solvePnPGeneric(points.world, points.normalised, identity, cv::noArray(), rvecs, tvecs, false,
                        method == Method::kIppe ? cv::SOLVEPNP_IPPE : cv::SOLVEPNP_EPNP);
  } catch (const cv::Exception&) {
    return out;  // degenerate input: the caller reports "solve failed"
  }
  for (std::size_t i = 0; i < rvecs.size(); ++i) {
    CameraPose p;
    for (int k = 0; k < 3; ++k) {
      p.rvec[k] = rvecs[i].at<double>(k);
      p.tvec[k] = tvecs[i].at<double>(k);
    }
    if (cv::checkRange(p.rvec) && cv::checkRange(p.tvec)) out.push_back(p);
  }
  return out;
}

CameraPose refine_lm(const CameraPose& start, const PointSet& points, const CameraModel& camera) {
  // Our own Levenberg-Marquardt (Marquardt's diagonal scaling, Nielsen-style damping updates)
  // on (rvec, tvec): OpenCV 4.6's solvePnPRefineLM stops after tiny steps in the long, flat
  // valley that frontal views of one plane have (lateral position against yaw), leaving the
  // pose centimetres to decimetres from the minimum.
  const std::size_t n = points.world.size();
  if (n < 3) return start;
  // Residuals by the fast projection; the Jacobian by forward differences (1e-6 rad or m):
  // 7 projections of a few dozen points. LM needs only an approximate Jacobian: where it stops
  // is set by the residuals, which are exact.
  auto evaluate = [&](const CameraPose& p, Eigen::VectorXd* r, Eigen::MatrixXd* j) {
    project_residuals(p, points.world, points.pixels, camera, r);
    if (j) {
      j->resize(static_cast<Eigen::Index>(2 * n), 6);
      Eigen::VectorXd shifted;
      const double h = 1e-6;
      for (int k = 0; k < 6; ++k) {
        CameraPose a = p;
        (k < 3 ? a.rvec[k] : a.tvec[k - 3]) += h;
        project_residuals(a, points.world, points.pixels, camera, &shifted);
        j->col(k) = (shifted - *r) / h;
      }
    }
    return r->squaredNorm();
  };
  CameraPose p = start;
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  double cost = evaluate(p, &r, &j);
  double lambda = 1e-3;
  for (int iter = 0; iter < 100; ++iter) {
    const Eigen::Matrix<double, 6, 6> a = j.transpose() * j;
    const Eigen::Matrix<double, 6, 1> g = j.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> damped = a;
      for (int d = 0; d < 6; ++d) damped(d, d) += lambda * std::max(a(d, d), 1e-12);
      const Eigen::Matrix<double, 6, 1> step = damped.ldlt().solve(-g);
      if (!step.allFinite()) {
        lambda *= 10;
        continue;
      }
      CameraPose q = p;
      for (int d = 0; d < 3; ++d) {
        q.rvec[d] += step(d);
        q.tvec[d] += step(d + 3);
      }
      Eigen::VectorXd rq;
      const double cq = evaluate(q, &rq, nullptr);
      if (cq < cost) {
        // Converged: the cost no longer moves (relative 1e-12) or the step is below 1e-10 (rad,
        // m), far under any pose precision that matters.
        const bool converged = (cost - cq) <= 1e-12 * cost || step.norm() < 1e-10;
        p = q;
        cost = evaluate(p, &r, &j);
        lambda = std::max(lambda / 3, 1e-12);
        improved = true;
        if (converged) return p;
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;  // no step lowers the cost: at the minimum to machine precision
  }
  return p;
}

bool coplanar(const std::vector<cv::Point3d>& world, double tolerance) {
  if (world.size() < 4) return true;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : world) mean += Eigen::Vector3d(p.x, p.y, p.z);
  mean /= static_cast<double>(world.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : world) {
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  const Eigen::Vector3d normal = eig.eigenvectors().col(0);  // smallest eigenvalue
  for (const auto& p : world) {
    if (std::abs(normal.dot(Eigen::Vector3d(p.x, p.y, p.z) - mean)) > tolerance) return false;
  }
  return true;
}

}  // namespace yolotag::pnp
