// The `bag_record` sink: records a run into a ROS 1 bag that the `bag` source replays and
// every ROS tool reads (rosbag info/play, rqt_bag, Python's rosbag).
#include <filesystem>
#include <memory>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>

#include "detections_msg.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/output_file.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/ros1/convert.hpp"
#include "yolotag/ros1/image_convert.hpp"

namespace yolotag::bag {

class BagRecordSink : public Sink {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_path("path").describe("the .bag file to write (replaced if it exists)");
    s.add_enum("images", {"raw", "png", "off"}, "raw")
        .describe("raw: sensor_msgs/Image (bgr8/mono8); png: sensor_msgs/CompressedImage, "
                  "lossless, smaller on camera images, slower to write; off: no images");
    s.add_string("image_topic", "/camera/image_raw")
        .describe("topic of the images (png: the same name; the bag source reads either)");
    s.add_string("camera_info_topic", "/camera/camera_info")
        .describe("sensor_msgs/CameraInfo with each image when the pipeline has a camera; "
                  "empty: none");
    s.add_string("pose_topic", "/yolotag/pose")
        .describe("geometry_msgs/PoseStamped of each valid pose (after the filter); empty: none");
    s.add_string("raw_pose_topic", "")
        .describe("geometry_msgs/PoseStamped of each valid solver pose before the filter; "
                  "empty: none");
    s.add_string("gt_topic", "/yolotag/ground_truth")
        .describe("geometry_msgs/PoseStamped of each frame's ground truth, when it has one; "
                  "empty: none");
    s.add_string("detections_topic", "/yolotag/detections")
        .describe("sensor_msgs/PointCloud per frame: 4 corners per marker in pixels with "
                  "channels id, confidence, corner (see README); empty: none");
    s.add_string("world_frame", "map").describe("header.frame_id of poses (REP-105)");
    s.add_string("camera_frame", "camera_optical")
        .describe("header.frame_id of images, camera_info and detections");
    s.add_enum("compression", {"none", "lz4", "bz2"}, "lz4")
        .describe("bag chunk compression (lossless; lz4 is fast, bz2 small)");
    return s;
  }

  void configure(const Params& params, const StageContext& context) override {
    stage_ = context.stage;
    path_ = params.get_path("path");
    images_ = params.get_string("images");
    image_topic_ = params.get_string("image_topic");
    pose_topic_ = params.get_string("pose_topic");
    raw_pose_topic_ = params.get_string("raw_pose_topic");
    gt_topic_ = params.get_string("gt_topic");
    detections_topic_ = params.get_string("detections_topic");
    world_frame_ = params.get_string("world_frame");
    camera_frame_ = params.get_string("camera_frame");
    if (images_ != "off" && image_topic_.empty()) {
      throw ConfigError("image_topic", "must name a topic when images is '" + images_ + "'");
    }
    if (context.camera && !params.get_string("camera_info_topic").empty()) {
      camera_info_topic_ = params.get_string("camera_info_topic");
      camera_info_ = ros1::to_camera_info(*context.camera);
      camera_info_.header.frame_id = camera_frame_;
    }
    // Checked, not opened: a configuration error in a later stage keeps the previous bag.
    OutputFile::check_writable("path", path_);
    const std::string c = params.get_string("compression");
    compression_ = c == "lz4"   ? rosbag::compression::LZ4
                   : c == "bz2" ? rosbag::compression::BZ2
                                : rosbag::compression::Uncompressed;
  }

  void on_run_end(const RunStats&) override { open_once(); }  // an empty run leaves an empty bag

  void write(const FrameResult& r) override {
    open_once();
    if (!bag_ || !bag_->isOpen()) throw StageError(stage_, "bag '" + path_.string() + "' is closed");
    try {
      const ros::Time stamp = ros1::to_ros_time(r.frame.t);
      // The bag's receive time must be >= ros::TIME_MIN (1 ns); a run whose clock starts at 0
      // keeps t = 0 in the header stamps, which the bag source reads.
      const ros::Time bag_time = std::max(stamp, ros::TIME_MIN);
      std_msgs::Header header;
      header.seq = static_cast<std::uint32_t>(r.frame.seq);
      header.stamp = stamp;
      header.frame_id = camera_frame_;

      if (images_ != "off" && !r.frame.image.empty()) {
        if (images_ == "raw") {
          sensor_msgs::Image msg = ros1::to_image_msg(r.frame.image);
          msg.header = header;
          bag_->write(image_topic_, bag_time, msg);
        } else {
          sensor_msgs::CompressedImage msg = ros1::to_png_msg(r.frame.image);
          msg.header = header;
          bag_->write(image_topic_, bag_time, msg);
        }
        if (!camera_info_topic_.empty()) {
          camera_info_.header = header;
          bag_->write(camera_info_topic_, bag_time, camera_info_);
        }
      }
      if (!detections_topic_.empty()) {
        sensor_msgs::PointCloud msg = to_detections_msg(r.detections);
        msg.header = header;
        bag_->write(detections_topic_, bag_time, msg);
      }
      header.frame_id = world_frame_;
      auto write_pose = [&](const std::string& topic, const Eigen::Isometry3d& pose) {
        geometry_msgs::PoseStamped msg;
        msg.header = header;
        msg.pose = ros1::to_pose_msg(pose);
        bag_->write(topic, bag_time, msg);
      };
      if (!pose_topic_.empty() && r.pose && r.pose->valid) write_pose(pose_topic_, r.pose->world_from_body);
      if (!raw_pose_topic_.empty() && r.raw_pose && r.raw_pose->valid) {
        write_pose(raw_pose_topic_, r.raw_pose->world_from_body);
      }
      if (!gt_topic_.empty() && r.frame.gt_world_from_body) write_pose(gt_topic_, *r.frame.gt_world_from_body);
    } catch (const std::exception& e) {
      abandon();
      throw StageError(stage_, "bag '" + path_.string() + "', frame " + std::to_string(r.index) +
                                   " (t = " + std::to_string(r.frame.t) + "): " + e.what());
    }
  }

  void close() override {
    // Writes the index: without it the file is an unindexed bag that needs `rosbag reindex`.
    if (!bag_ || !bag_->isOpen()) return;
    try {
      bag_->close();
    } catch (const std::exception& e) {
      abandon();
      throw StageError(stage_, "bag '" + path_.string() + "': closing failed: " + e.what());
    }
  }

  ~BagRecordSink() override { abandon_if_unclosable(); }

 private:
  void open_once() {
    if (opened_) return;
    opened_ = true;
    try {
      bag_ = std::make_unique<rosbag::Bag>(path_.string(), rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
      throw StageError(stage_, "cannot write bag '" + path_.string() + "': " + e.what());
    }
    bag_->setCompression(compression_);
  }
  bool opened_ = false;
  rosbag::compression::CompressionType compression_ = rosbag::compression::Uncompressed;
  std::string stage_;
  std::filesystem::path path_;
  std::string images_, image_topic_, camera_info_topic_, pose_topic_, raw_pose_topic_, gt_topic_,
      detections_topic_, world_frame_, camera_frame_;
  sensor_msgs::CameraInfo camera_info_;
  // rosbag::Bag's destructor closes the bag and throws when that fails (a full disk): an
  // exception from a destructor ends the process. After a failed write or close the bag is
  // therefore abandoned, never destroyed: kept, still reachable, in a list that lives as long as
  // the process (its memory and descriptor go with the process; one bag per failed sink).
  void abandon() {
    static auto* const abandoned = new std::vector<std::unique_ptr<rosbag::Bag>>();
    if (bag_) abandoned->push_back(std::move(bag_));
  }
  void abandon_if_unclosable() {
    if (!bag_ || !bag_->isOpen()) return;
    try {
      bag_->close();
    } catch (...) {
      abandon();
    }
  }
  std::unique_ptr<rosbag::Bag> bag_;
};

}  // namespace yolotag::bag

YOLOTAG_PLUGIN(yolotag::bag::BagRecordSink, "bag_record", yolotag::PluginKind::kSink, "1.0.0",
               "records the run into a ROS 1 bag: images, poses, ground truth, detections",
               yolotag::kNeedsNothing)
