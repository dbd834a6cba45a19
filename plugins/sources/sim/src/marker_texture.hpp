#pragma once
// The printed sheet of one marker (tag pattern plus white margin) as an albedo function, with
// exact area sampling: the mean albedo over any axis-aligned box, computed from the integral
// of the piecewise-constant cell pattern. Area sampling of the pixel footprint is what puts
// anti-aliased edges where the geometry says (needed for 0.1 px corner accuracy).
//
// Coordinates: "cell space", x to the right and y down as the tag is seen upright, in units
// of one cell, origin at the top-left corner of the sampling grid. to_cells() maps marker
// coordinates (metres, x right, y up, origin at the centre) into it.

#include <vector>

#include "tag_family.hpp"

namespace yolotag::sim {

class MarkerTexture {
 public:
  // size: edge of the black square (width_at_border cells), metres; margin: white paper
  // beyond that edge, metres (>= 0).
  MarkerTexture(const TagPattern& pattern, double size, double margin, float black_albedo,
                float white_albedo);

  double cell_size() const { return cell_; }           // metres
  double sheet_half_width() const { return sheet_half_; }  // metres, from the centre
  int grid_cells() const { return grid_; }

  // Marker metres -> cell space.
  float to_cell_x(float u) const { return static_cast<float>((u + origin_) * inv_cell_); }
  float to_cell_y(float v) const { return static_cast<float>((origin_ - v) * inv_cell_); }
  float cell_scale() const { return static_cast<float>(inv_cell_); }  // cells per metre

  // Mean albedo of the box [x0, x1] x [y0, y1] (cell space) over the part of it on the sheet;
  // *coverage gets the fraction of the box on the sheet (0 when none, then returns 0).
  float box_mean(double x0, double x1, double y0, double y1, float* coverage) const;
  // Albedo of the cell holding (x, y) (cell space, on the grid).
  float cell_albedo(int x, int y) const { return albedo_[y * grid_ + x]; }
  // Sheet bounds in cell space (square).
  float sheet_lo() const { return sheet_lo_; }
  float sheet_hi() const { return sheet_hi_; }

 private:
  double integral(double x, double y) const;  // of albedo over [0, x] x [0, y], bilinear in F
  int grid_ = 0;        // cells across the sampling grid
  double cell_ = 0.0, inv_cell_ = 0.0;
  double origin_ = 0.0;  // metres from the grid's top-left corner to the marker centre
  double sheet_half_ = 0.0;
  float sheet_lo_ = 0.f, sheet_hi_ = 0.f;
  std::vector<float> albedo_;   // grid_^2
  std::vector<double> F_;       // (grid_+1)^2 summed-area table at the cell corners
};

}  // namespace yolotag::sim
