#pragma once
// Where the map's markers must appear in the next frame: the one rule behind map-guided
// tracking. From the last good pose (and its velocity), the camera model, the mounting and the
// map, every marker is projected to the frame's time: its four predicted corners and a region
// to search, grown by the pose's uncertainty, which grows with the time since the last good
// pose. A detector that declares kUsesPrediction (plugin.hpp) gets one per frame from the
// runtime (Detector::detect_with_prediction); which pose it is made from is defined in
// docs/architecture.md ("Map-guided tracking").
//
// Where no prediction is good, `full_search` says so and why, and the detector searches the
// whole frame: no pose yet or no velocity yet (start), the last good pose too old (a loss), a
// marker partly behind the camera. A marker at the image border, or outside it but within its
// uncertainty (entering or leaving the view), is predicted with in_view false: its region,
// clipped to the image, is where it can appear.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/types.hpp>

#include "yolotag/camera_model.hpp"
#include "yolotag/landmark_map.hpp"
#include "yolotag/pose_estimate.hpp"

namespace yolotag {

struct PredictedMarker {
  int id = -1;
  std::array<cv::Point2d, 4> corners;  // framework order and pixel convention, distorted pixels
  double radius_px = 0.0;              // uncertainty added around every corner
  cv::Rect region;                     // to search: the marker, its quiet zone and radius_px, clipped to the image
  // All four corners predicted inside the image (not within border_px of its edge). false: at
  // the border or just outside it (entering or leaving the view): search the region, but a
  // detector that needs the whole marker may well not find it there.
  bool in_view = true;
};

struct MarkerPrediction {
  bool full_search = true;  // true: search the whole frame (the regions alone may miss a marker)
  std::string reason;       // why a full search ("no pose yet", "last good pose 0.4 s old", ...)
  double age_s = 0.0;       // frame time minus the time of the pose the prediction started from
  // Markers whose region meets the image, facing the camera, in map order. Empty when there
  // is no usable pose.
  std::vector<PredictedMarker> markers;

  const PredictedMarker* find(int id) const;
};

struct PredictionOptions {
  double max_age_s = 0.3;        // last good pose older than this: no prediction (a loss)
  double sigma_count = 3.0;      // the region holds this many standard deviations
  double position_sigma = 0.02;  // m, the pose's position error when it has no covariance
  double angle_sigma = 0.01;     // rad, its roll, pitch, yaw error when it has no covariance
  // Unknown motion since the pose: the velocity's error (m/s) and the angular rate's (rad/s,
  // roll and pitch are held, not extrapolated), each times the age.
  double velocity_sigma = 0.5;
  double rate_sigma = 0.6;
  double margin_px = 4.0;        // corner localisation and blur, added to every region
  // The quiet zone around the black square a detector needs to see, as a fraction of the
  // marker's edge (tag36h11: one white cell of eight; 0.25 leaves room for the border's blur).
  double quiet_zone = 0.25;
  double border_px = 2.0;        // a corner closer than this to the image edge: "at the border"
};

// The motion the prediction extrapolates: a pose, and the rate of its x, y, z, yaw.
struct MotionState {
  PoseEstimate pose;        // valid
  Eigen::Vector4d rate = Eigen::Vector4d::Zero();  // m/s (x, y, z) and rad/s (yaw), world frame
};

// A decode a detector found while tracking counts only where it agrees with the prediction:
// its id is a predicted marker and all four corners lie in that marker's region. Anything else
// (an id the prediction does not expect there, a marker of the map seen where another one was
// predicted) is dropped by the detector, never relabelled with the predicted id. The one rule
// for every tracking detector.
bool agrees_with_prediction(int id, const std::array<cv::Point2d, 4>& corners, const MarkerPrediction& prediction);

// Projects every marker of `map` to time `t` from `motion` (pure; the rule itself).
MarkerPrediction predict_markers(const MotionState& motion, double t, const CameraModel& camera,
                                 const LandmarkMap& map, const Eigen::Isometry3d& body_from_camera,
                                 const PredictionOptions& options = {});

// The history behind a prediction: the poses of the frames before, in order, valid or not.
// The velocity is the pose's own when it has one (a Kalman filter's state), otherwise the
// difference of the last two valid poses (constant velocity), which must be at most
// options.max_age_s apart.
class MarkerPredictor {
 public:
  MarkerPredictor(std::shared_ptr<const CameraModel> camera, std::shared_ptr<const LandmarkMap> map,
                  const Eigen::Isometry3d& body_from_camera, PredictionOptions options = {});

  void observe(const PoseEstimate& pose);
  MarkerPrediction predict(double t) const;

 private:
  std::shared_ptr<const CameraModel> camera_;
  std::shared_ptr<const LandmarkMap> map_;
  Eigen::Isometry3d body_from_camera_;
  PredictionOptions options_;
  std::optional<PoseEstimate> last_, before_;  // the last two valid poses
};

}  // namespace yolotag
