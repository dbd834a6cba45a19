#include "yolotag/apriltag/tag_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "yolotag/apriltag/families.hpp"

namespace yolotag::apriltag {

TagRenderer::TagRenderer(const CameraModel& camera, RenderOptions options)
    : camera_(camera), options_(options) {
  if (options_.supersample < 1) throw std::invalid_argument("supersample must be >= 1");
  const int s = options_.supersample;
  const int w = camera_.width() * s, h = camera_.height() * s;
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(w) * h);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      // Pixel u covers [u - 0.5, u + 0.5]. Sub-sample (i, j) stays in its own cell of the S x S
      // grid, shifted within it so that all S^2 samples of a pixel have distinct x and distinct
      // y offsets (an n-rooks pattern): an edge parallel to an image axis is then resolved to
      // 1/S^2 of a pixel instead of 1/S.
      const int i = r % s, j = c % s;
      const float x = (static_cast<float>(j) + (static_cast<float>(i) + 0.5f) / s) / s;
      const float y = (static_cast<float>(i) + (static_cast<float>(j) + 0.5f) / s) / s;
      pixels.emplace_back(static_cast<float>(c / s) + x - 0.5f, static_cast<float>(r / s) + y - 0.5f);
    }
  }
  if (camera_.has_distortion()) {
    cv::undistortPoints(pixels, rays_, cv::Mat(camera_.K()), camera_.distortion_mat(), cv::noArray(),
                            cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 1e-12));
  } else {
    rays_.resize(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      rays_[i] = cv::Point2f(static_cast<float>((pixels[i].x - camera_.cx()) / camera_.fx()),
                             static_cast<float>((pixels[i].y - camera_.cy()) / camera_.fy()));
    }
  }
}

cv::Mat TagRenderer::render(const LandmarkMap& map, const std::string& family,
                            const Eigen::Isometry3d& world_from_camera) const {
  const int s = options_.supersample;
  const int w = camera_.width() * s, h = camera_.height() * s;
  cv::Mat samples(h, w, CV_32FC1, cv::Scalar(options_.background));
  cv::Mat depth(h, w, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  const Eigen::Isometry3d camera_from_world = world_from_camera.inverse();

  for (const Landmark& lm : map.landmarks()) {
    auto key = std::make_pair(family, lm.id);
    auto it = cache_.find(key);
    if (it == cache_.end()) it = cache_.emplace(key, family_tag_image(family, lm.id)).first;
    const TagImage& tag = it->second;
    const double cell = lm.size / tag.width_at_border;
    const int total = tag.cells.cols;
    // Paper extent in marker coordinates (cells measured from the black square's corner).
    const double lo = -(tag.border_start + options_.margin_cells);
    const double hi = total - tag.border_start + options_.margin_cells;

    const Eigen::Isometry3d cam_from_marker = camera_from_world * lm.world_from_marker;
    const Eigen::Matrix3d rot = cam_from_marker.linear();
    const Eigen::Vector3d origin = cam_from_marker.translation();
    const Eigen::Vector3d normal = rot.col(2);

    // Bounding box of the paper in the image, from its projected corners.
    double umin = 1e18, umax = -1e18, vmin = 1e18, vmax = -1e18;
    bool any_behind = false;
    for (double cx : {lo, hi}) {
      for (double cy : {lo, hi}) {
        const Eigen::Vector3d local(-lm.size / 2 + cx * cell, lm.size / 2 - cy * cell, 0.0);
        cv::Point2d px;
        if (!camera_.project(cam_from_marker * local, &px)) {
          any_behind = true;
          continue;
        }
        umin = std::min(umin, px.x); umax = std::max(umax, px.x);
        vmin = std::min(vmin, px.y); vmax = std::max(vmax, px.y);
      }
    }
    if (any_behind) {
      umin = vmin = -1; umax = camera_.width(); vmax = camera_.height();
    }
    const int pad = 3;  // distorted edges bow slightly outside the corners' box
    const int c0 = std::max(0, static_cast<int>(std::floor((umin - pad + 0.5) * s)));
    const int c1 = std::min(w - 1, static_cast<int>(std::ceil((umax + pad + 0.5) * s)));
    const int r0 = std::max(0, static_cast<int>(std::floor((vmin - pad + 0.5) * s)));
    const int r1 = std::min(h - 1, static_cast<int>(std::ceil((vmax + pad + 0.5) * s)));
    const double n_dot_o = normal.dot(origin);

    for (int r = r0; r <= r1; ++r) {
      float* out = samples.ptr<float>(r);
      float* dep = depth.ptr<float>(r);
      const cv::Point2f* ray = &rays_[static_cast<std::size_t>(r) * w];
      for (int c = c0; c <= c1; ++c) {
        const Eigen::Vector3d d(ray[c].x, ray[c].y, 1.0);
        const double denom = normal.dot(d);
        if (std::abs(denom) < 1e-12) continue;
        const double t = n_dot_o / denom;
        if (t <= 0 || t >= dep[c]) continue;
        const Eigen::Vector3d local = rot.transpose() * (t * d - origin);
        // Cell coordinates from the black square's top-left corner: column right, row down.
        const double cu = (local.x() + lm.size / 2) / cell + tag.border_start;
        const double cv_ = (lm.size / 2 - local.y()) / cell + tag.border_start;
        const double ku = cu - tag.border_start, kv = cv_ - tag.border_start;
        if (ku < lo || ku >= hi || kv < lo || kv >= hi) continue;
        const int col = static_cast<int>(std::floor(cu));
        const int row = static_cast<int>(std::floor(cv_));
        const bool inside = col >= 0 && col < total && row >= 0 && row < total;
        out[c] = inside ? tag.cells.at<uint8_t>(row, col) : 255.0f;
        dep[c] = static_cast<float>(t);
      }
    }
  }
  cv::Mat pixels;
  cv::resize(samples, pixels, cv::Size(camera_.width(), camera_.height()), 0, 0, cv::INTER_AREA);
  cv::Mat gray;
  pixels.convertTo(gray, CV_8UC1);
  return gray;
}

}  // namespace yolotag::apriltag
