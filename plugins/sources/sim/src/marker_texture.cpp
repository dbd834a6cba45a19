#include "marker_texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace yolotag::sim {

MarkerTexture::MarkerTexture(const TagPattern& pattern, double size, double margin, float black_albedo,
                             float white_albedo) {
  if (!(size > 0.0)) throw std::invalid_argument("marker size must be > 0");
  if (margin < 0.0) throw std::invalid_argument("marker margin must be >= 0");
  cell_ = size / pattern.width_at_border;
  inv_cell_ = 1.0 / cell_;
  sheet_half_ = 0.5 * size + margin;
  // Grid: the family image plus enough white cells on every side to hold the sheet, plus one
  // so that a box never reads outside the table.
  const double half_image = 0.5 * pattern.total_width;
  const int pad = std::max(0, static_cast<int>(std::ceil(sheet_half_ / cell_ - half_image))) + 1;
  grid_ = pattern.total_width + 2 * pad;
  origin_ = 0.5 * grid_ * cell_;
  sheet_lo_ = static_cast<float>((origin_ - sheet_half_) * inv_cell_);
  sheet_hi_ = static_cast<float>((origin_ + sheet_half_) * inv_cell_);

  albedo_.assign(static_cast<std::size_t>(grid_) * grid_, white_albedo);
  for (int r = 0; r < pattern.total_width; ++r)
    for (int c = 0; c < pattern.total_width; ++c)
      albedo_[(r + pad) * grid_ + (c + pad)] = pattern.cell(r, c) ? white_albedo : black_albedo;

  const int n = grid_ + 1;
  F_.assign(static_cast<std::size_t>(n) * n, 0.0);
  for (int y = 1; y < n; ++y)
    for (int x = 1; x < n; ++x)
      F_[y * n + x] = albedo_[(y - 1) * grid_ + (x - 1)] + F_[(y - 1) * n + x] + F_[y * n + x - 1] -
                      F_[(y - 1) * n + x - 1];
}

// Inlined into box_mean (its only caller, four times per pixel on a sheet edge).
__attribute__((always_inline)) inline double MarkerTexture::integral(double x, double y) const {
  // The integral of a piecewise-constant function is bilinear inside each cell, so bilinear
  // interpolation of the corner table is exact.
  const int n = grid_ + 1;
  x = std::clamp(x, 0.0, static_cast<double>(grid_));
  y = std::clamp(y, 0.0, static_cast<double>(grid_));
  const int ix = std::min(static_cast<int>(x), grid_ - 1);
  const int iy = std::min(static_cast<int>(y), grid_ - 1);
  const double fx = x - ix, fy = y - iy;
  const double* row0 = &F_[iy * n + ix];
  const double* row1 = row0 + n;
  return row0[0] * (1 - fx) * (1 - fy) + row0[1] * fx * (1 - fy) + row1[0] * (1 - fx) * fy + row1[1] * fx * fy;
}

float MarkerTexture::box_mean(double x0, double x1, double y0, double y1, float* coverage) const {
  const double area = (x1 - x0) * (y1 - y0);
  const double cx0 = std::max(x0, static_cast<double>(sheet_lo_));
  const double cx1 = std::min(x1, static_cast<double>(sheet_hi_));
  const double cy0 = std::max(y0, static_cast<double>(sheet_lo_));
  const double cy1 = std::min(y1, static_cast<double>(sheet_hi_));
  if (cx1 <= cx0 || cy1 <= cy0 || area <= 0.0) {
    *coverage = 0.f;
    return 0.f;
  }
  const double inside = (cx1 - cx0) * (cy1 - cy0);
  *coverage = static_cast<float>(inside / area);
  const double sum = integral(cx1, cy1) - integral(cx0, cy1) - integral(cx1, cy0) + integral(cx0, cy0);
  return static_cast<float>(sum / inside);
}

}  // namespace yolotag::sim
