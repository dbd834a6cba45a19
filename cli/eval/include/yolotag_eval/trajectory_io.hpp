#pragma once
// Reading and writing trajectory files.
//
// Two input formats, told apart by content:
//  * CSV with a header row naming at least x, y, z; optional columns: t (or timestamp),
//    frame, valid, yaw (radians), qw, qx, qy, qz (all four), and gt_x, gt_y, gt_z (all
//    three) with optional gt_yaw. This is the csv sink's format:
//      frame,t,valid,x,y,z,yaw,qw,qx,qy,qz,markers,reproj_px[,gt_x,gt_y,gt_z,gt_yaw]
//    Rows with valid=0 may leave the pose fields empty; other columns are ignored.
//  * TUM: whitespace-separated `t x y z qx qy qz qw`, lines starting with '#' are comments.
// Any problem (missing column, NaN, wrong field count, time going backwards, empty file)
// throws InputError naming file:line.

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "yolotag_eval/trajectory.hpp"

namespace yolotag::eval {

struct LoadedTrajectory {
  Trajectory estimate;
  // From gt_x, gt_y, gt_z[, gt_yaw] columns; rows with empty gt fields are left out.
  std::optional<Trajectory> ground_truth;
};

LoadedTrajectory read_trajectory_file(const std::filesystem::path& path);
// Same, for text already in memory; `name` stands in for the file name in messages.
LoadedTrajectory parse_trajectory(const std::string& text, const std::string& name);

// TUM export of the valid samples: `t x y z qx qy qz qw`. The orientation is the sample's
// quaternion, else the rotation about z by its yaw, else identity. Throws EvalError when
// the trajectory has no timestamps (TUM requires them).
void write_tum(const Trajectory& trajectory, std::ostream& out);

}  // namespace yolotag::eval
