// The `ros` sink: publishes each frame's pose to a live ROS 1 graph.
//   geometry_msgs/PoseStamped  in the world frame ("map", REP-105)
//   nav_msgs/Odometry          the same pose with its covariance, child frame base_link
//   TF                         map -> base_link on /tf
//   sensor_msgs/Image          optionally, the frame with the detections drawn
// Poses are REP-103 (x forward, y left, z up) already, so nothing is rotated on the way out.
#include <chrono>
#include <memory>
#include <string>
#include <thread>

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include "annotate.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/ros1/convert.hpp"
#include "yolotag/ros1/image_convert.hpp"
#include "yolotag/ros1/node.hpp"

namespace yolotag::ros1 {

class RosSink : public Sink {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_string("node_name", "yolotag")
        .describe("ROS node name (made unique with a suffix); the first ROS plugin's wins");
    s.add_string("pose_topic", "/yolotag/pose")
        .describe("geometry_msgs/PoseStamped of each valid pose; empty: not published");
    s.add_string("odom_topic", "/yolotag/odom")
        .describe("nav_msgs/Odometry of each valid pose, with covariance; empty: not published");
    s.add_bool("publish_tf", true).describe("broadcast world_frame -> body_frame on /tf");
    s.add_string("world_frame", "map")
        .describe("fixed frame the poses are in (REP-105 map; the landmark map's frame)");
    s.add_string("body_frame", "base_link").describe("the drone's body frame (REP-105)");
    s.add_string("image_topic", "")
        .describe("sensor_msgs/Image (bgr8) of each frame with its detections drawn, only "
                  "while someone subscribes; empty: not published");
    s.add_string("camera_frame", "camera_optical").describe("header.frame_id of the image");
    s.add_enum("stamp", {"frame", "now"}, "frame")
        .describe("header stamps: the frame's time (live sources: capture time) or the "
                  "publishing time (replays whose clock is not ROS time)");
    s.add_double_list("fallback_covariance", {})
        .describe("6 variances (x, y, z m^2; roll, pitch, yaw rad^2) for odometry when the "
                  "solver gives no covariance; empty: zeros (unknown)");
    s.add_int("wait_for_subscribers", 0)
        .range(0, 1000)
        .describe("before the first publish, wait until every published topic has this many "
                  "subscribers (offline replays into a graph, tests); 0: do not wait");
    s.add_double("wait_timeout", 10.0)
        .range(0.0, 3600.0)
        .describe("seconds to wait for subscribers before failing");
    s.add_int("queue_size", 10).range(1, 10000).describe("publisher queue length");
    return s;
  }

  void configure(const Params& params, const StageContext& context) override {
    stage_ = context.stage;
    world_frame_ = params.get_string("world_frame");
    body_frame_ = params.get_string("body_frame");
    camera_frame_ = params.get_string("camera_frame");
    use_now_ = params.get_string("stamp") == "now";
    wait_for_ = static_cast<int>(params.get_int("wait_for_subscribers"));
    wait_timeout_ = params.get_double("wait_timeout");
    if (world_frame_.empty()) throw ConfigError("world_frame", "must name a frame");
    if (body_frame_.empty()) throw ConfigError("body_frame", "must name a frame");
    const auto fallback = params.get_double_list("fallback_covariance");
    if (!fallback.empty() && fallback.size() != 6) {
      throw ConfigError("fallback_covariance",
                        "needs 6 variances (x, y, z, roll, pitch, yaw) or none, got " +
                            std::to_string(fallback.size()));
    }
    fallback_ = Eigen::Matrix<double, 6, 6>::Zero();
    for (std::size_t i = 0; i < fallback.size(); ++i) {
      if (fallback[i] < 0) throw ConfigError("fallback_covariance", "variances must be >= 0");
      fallback_(static_cast<int>(i), static_cast<int>(i)) = fallback[i];
    }

    ensure_node(params.get_string("node_name"));
    nh_ = std::make_unique<ros::NodeHandle>();
    const auto q = static_cast<std::uint32_t>(params.get_int("queue_size"));
    if (!params.get_string("pose_topic").empty()) {
      pose_pub_ = nh_->advertise<geometry_msgs::PoseStamped>(params.get_string("pose_topic"), q);
    }
    if (!params.get_string("odom_topic").empty()) {
      odom_pub_ = nh_->advertise<nav_msgs::Odometry>(params.get_string("odom_topic"), q);
    }
    if (params.get_bool("publish_tf")) {
      // What tf2_ros::TransformBroadcaster does, without its dependency on the rest of tf2.
      tf_pub_ = nh_->advertise<tf2_msgs::TFMessage>("/tf", 100);
    }
    if (!params.get_string("image_topic").empty()) {
      image_pub_ = nh_->advertise<sensor_msgs::Image>(params.get_string("image_topic"), 2);
    }
  }

  void write(const FrameResult& r) override {
    if (!waited_) wait_for_subscribers();
    if (!ros::ok()) throw StageError(stage_, "roscpp has shut down");
    ros::Time stamp;
    try {
      stamp = use_now_ ? ros::Time::now() : to_ros_time(r.frame.t);
    } catch (const std::exception& e) {
      throw StageError(stage_, "frame " + std::to_string(r.index) + ": " + e.what());
    }
    std_msgs::Header header;
    header.seq = static_cast<std::uint32_t>(r.frame.seq);
    header.stamp = stamp;

    if (r.pose && r.pose->valid) {
      header.frame_id = world_frame_;
      const geometry_msgs::Pose pose = to_pose_msg(r.pose->world_from_body);
      if (pose_pub_) {
        geometry_msgs::PoseStamped msg;
        msg.header = header;
        msg.pose = pose;
        pose_pub_.publish(msg);
      }
      if (odom_pub_) {
        nav_msgs::Odometry msg;
        msg.header = header;
        msg.child_frame_id = body_frame_;
        msg.pose.pose = pose;
        msg.pose.covariance = to_covariance_msg(r.pose->covariance.value_or(fallback_));
        // No velocity is estimated: the twist and its covariance stay zero (docs/ros.md).
        odom_pub_.publish(msg);
      }
      if (tf_pub_) {
        tf2_msgs::TFMessage msg;
        geometry_msgs::TransformStamped t;
        t.header = header;
        t.child_frame_id = body_frame_;
        t.transform = to_transform_msg(r.pose->world_from_body);
        msg.transforms.push_back(t);
        tf_pub_.publish(msg);
      }
    }
    if (image_pub_ && image_pub_.getNumSubscribers() > 0 && !r.frame.image.empty()) {
      const PoseEstimate* pose = r.pose ? &*r.pose : nullptr;
      sensor_msgs::Image msg = to_image_msg(annotate(r.frame.image, r.detections, pose));
      header.frame_id = camera_frame_;
      msg.header = header;
      image_pub_.publish(msg);
    }
  }

  void close() override {
    pose_pub_.shutdown();
    odom_pub_.shutdown();
    tf_pub_.shutdown();
    image_pub_.shutdown();
    nh_.reset();
  }

 private:
  void wait_for_subscribers() {
    waited_ = true;
    if (wait_for_ == 0) return;
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(wait_timeout_));
    for (;;) {
      std::string short_topic;
      for (const ros::Publisher* p : {&pose_pub_, &odom_pub_, &tf_pub_}) {
        if (*p && static_cast<int>(p->getNumSubscribers()) < wait_for_) short_topic = p->getTopic();
      }
      if (short_topic.empty()) return;
      if (std::chrono::steady_clock::now() > deadline) {
        throw StageError(stage_, "topic " + short_topic + " has fewer than " +
                                     std::to_string(wait_for_) + " subscribers after " +
                                     std::to_string(wait_timeout_) + " s (wait_for_subscribers)");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  std::string stage_, world_frame_, body_frame_, camera_frame_;
  bool use_now_ = false;
  int wait_for_ = 0;
  double wait_timeout_ = 10.0;
  bool waited_ = false;
  Eigen::Matrix<double, 6, 6> fallback_;
  std::unique_ptr<ros::NodeHandle> nh_;
  ros::Publisher pose_pub_, odom_pub_, tf_pub_, image_pub_;
};

}  // namespace yolotag::ros1

YOLOTAG_PLUGIN(yolotag::ros1::RosSink, "ros", yolotag::PluginKind::kSink, "1.0.0",
               "publishes poses to ROS 1: PoseStamped, Odometry with covariance, TF, annotated image",
               yolotag::kNeedsNothing)
