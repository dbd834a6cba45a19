#pragma once
// The `bag` source: replays a ROS 1 bag (librosbag) as frames, with ground truth from a
// pose topic interpolated to each frame's stamp.

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include "bag_recovery.hpp"
#include "yolotag/source.hpp"
#include "yolotag/ros1/pose_track.hpp"

namespace yolotag::bag {

class BagSource : public Source {
 public:
  static ParamSchema schema();

  void configure(const Params& params, const StageContext& context) override;
  std::optional<Frame> next() override;
  std::optional<std::size_t> frame_count() const override { return frame_count_; }
  void close() override;

  // The calibration read from camera_info_topic, null without one. The runtime has no way
  // yet to hand a source's calibration to the other stages (see README.md).
  std::shared_ptr<const CameraModel> camera_model() const override { return camera_; }

 private:
  std::string where(const std::string& topic) const;  // "bag 'x.bag', topic '/cam'"
  double stamp_of(const rosbag::MessageInstance& m, const ros::Time& header_stamp) const;
  void load_ground_truth(const rosbag::Bag& bag, const StageContext& context);
  void load_camera_info(const rosbag::Bag& bag, const StageContext& context);
  cv::Mat decode_image(const rosbag::MessageInstance& m, ros::Time* header_stamp) const;
  void pace(double bag_t);

  std::string stage_;
  std::string bag_name_;  // as the user gave it
  std::string image_topic_, gt_topic_, camera_info_topic_;
  bool compressed_ = false;
  bool use_header_stamp_ = true;
  double gt_max_gap_ = 0.1;
  double rate_ = 0.0;

  std::unique_ptr<RecoveredBag> recovered_;  // set when the bag had to be reindexed
  std::string damaged_chunk_;  // the check's reason, when the bag is read up to a damaged chunk
  ros::Time read_until_ = ros::TIME_MAX;  // the views' end: before a damaged chunk
  std::unique_ptr<rosbag::Bag> bag_;
  std::unique_ptr<rosbag::View> view_;
  rosbag::View::iterator it_;
  std::size_t frame_count_ = 0;
  std::uint64_t delivered_ = 0;
  double last_t_ = 0.0;
  bool done_ = false;

  ros1::PoseTrack gt_;
  std::shared_ptr<const CameraModel> camera_;

  std::optional<std::chrono::steady_clock::time_point> wall0_;
  double bag_t0_ = 0.0;
};

}  // namespace yolotag::bag
