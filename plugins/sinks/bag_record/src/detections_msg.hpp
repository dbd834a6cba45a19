#pragma once
// Detections in a bag. Debian's ROS 1 ships no detection message (no vision_msgs, no
// apriltag_ros), and a custom message would need message generation at build time and on
// every reader's side. sensor_msgs/PointCloud carries typed per-point channels and every
// ROS tool reads it, so one PointCloud per frame holds that frame's detections:
//   header.stamp    the frame's stamp; header.frame_id the camera's optical frame
//   points[4k + c]  corner c (0 TL, 1 TR, 2 BR, 3 BL) of detection k, in PIXELS: x = u,
//                   y = v (OpenCV convention, pixel centres at integers), z = 0
//   channels        "id" (marker id), "confidence" ([0, 1]), "corner" (c), one value per point
// A frame without detections gets an empty cloud, so "looked and saw nothing" stays
// distinguishable from "not recorded".

#include <string>
#include <vector>

#include <sensor_msgs/PointCloud.h>

#include "yolotag/detection.hpp"

namespace yolotag::bag {

sensor_msgs::PointCloud to_detections_msg(const std::vector<Detection>& detections);
// The inverse (the `detector` field is not stored). Throws std::invalid_argument for a cloud
// that does not follow the layout above.
std::vector<Detection> from_detections_msg(const sensor_msgs::PointCloud& msg);

}  // namespace yolotag::bag
