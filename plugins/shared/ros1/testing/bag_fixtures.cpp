#include "bag_fixtures.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>

#include "yolotag/geometry.hpp"
#include "yolotag/ros1/convert.hpp"
#include "yolotag/ros1/image_convert.hpp"

namespace yolotag::bag::testing {

cv::Mat synthetic_image(int k, bool gray, int width, int height) {
  cv::Mat m(height, width, gray ? CV_8UC1 : CV_8UC3);
  cv::RNG rng(static_cast<uint64_t>(1000 + k));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

Eigen::Isometry3d truth_at(double t) {
  const double s = t - 100.0;
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = rotation_from_rpy(0.0, 0.0, 0.3 * s);
  p.translation() = Eigen::Vector3d(0.5 * s, -0.2 * s, 1.0);
  return p;
}

void write_bag(const SyntheticBag& spec) {
  rosbag::Bag bag(spec.path, rosbag::bagmode::Write);
  if (spec.compression != "none" && spec.compression != "lz4" && spec.compression != "bz2")
    throw std::invalid_argument("SyntheticBag: compression '" + spec.compression + "' is none of none, lz4, bz2");
  bag.setCompression(spec.compression == "none"  ? rosbag::compression::Uncompressed
                     : spec.compression == "bz2" ? rosbag::compression::BZ2
                                                 : rosbag::compression::LZ4);
  bag.setChunkThreshold(spec.chunk_bytes);
  // Messages are written in stamp order, as a recorder would: ground truth interleaved.
  const double gt_dt = 1.0 / spec.gt_rate;
  double next_gt = spec.gt_start;
  int gt_seq = 0;
  auto write_gt_until = [&](double t) {
    while (!spec.gt_type.empty() && next_gt <= std::min(t, spec.gt_end) + 1e-12) {
      const ros::Time stamp = ros1::to_ros_time(next_gt);
      const Eigen::Isometry3d pose = truth_at(next_gt);
      if (spec.gt_type == "pose") {
        geometry_msgs::PoseStamped m;
        m.header.stamp = stamp;
        m.header.frame_id = "world";
        m.pose = ros1::to_pose_msg(pose);
        bag.write(spec.gt_topic, stamp, m);
      } else if (spec.gt_type == "transform") {
        geometry_msgs::TransformStamped m;
        m.header.stamp = stamp;
        m.header.frame_id = "world";
        m.child_frame_id = "drone";
        m.transform = ros1::to_transform_msg(pose);
        bag.write(spec.gt_topic, stamp, m);
      } else {
        nav_msgs::Odometry m;
        m.header.stamp = stamp;
        m.pose.pose = ros1::to_pose_msg(pose);
        bag.write(spec.gt_topic, stamp, m);
      }
      next_gt = spec.gt_start + (++gt_seq) * gt_dt;
    }
  };
  for (int k = 0; k < spec.frames; ++k) {
    const double t = spec.t0 + k / spec.fps;
    write_gt_until(t);
    const ros::Time stamp = ros1::to_ros_time(t);
    const cv::Mat image = synthetic_image(k, spec.encoding == "mono8", spec.width, spec.height);
    if (spec.encoding == "png" || spec.encoding == "jpeg") {
      sensor_msgs::CompressedImage m;
      m.header.stamp = stamp;
      m.format = spec.encoding == "png" ? "bgr8; png compressed bgr8" : "jpeg";
      cv::imencode(spec.encoding == "png" ? ".png" : ".jpg", image, m.data);
      bag.write(spec.image_topic, stamp, m);
    } else {
      sensor_msgs::Image m;
      cv::Mat stored = image;
      if (spec.encoding == "rgb8") cv::cvtColor(image, stored, cv::COLOR_BGR2RGB);
      m = ros1::to_image_msg(stored);
      m.encoding = spec.encoding;
      m.header.stamp = stamp;
      bag.write(spec.image_topic, stamp, m);
    }
    if (spec.camera_info) {
      sensor_msgs::CameraInfo info;
      info.header.stamp = stamp;
      info.width = static_cast<uint32_t>(spec.width);
      info.height = static_cast<uint32_t>(spec.height);
      info.distortion_model = "plumb_bob";
      info.D = {0.01, -0.002, 0.0, 0.0, 0.0};
      info.K = {40.0, 0, 16.0, 0, 41.0, 12.0, 0, 0, 1};
      bag.write("/cam/camera_info", stamp, info);
    }
  }
  write_gt_until(spec.gt_end);
  bag.close();
}

std::size_t file_size(const std::string& path) { return std::filesystem::file_size(path); }

void truncated_copy(const std::string& from, const std::string& to, std::size_t bytes) {
  std::ifstream in(from, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  data.resize(std::min(bytes, data.size()));
  std::ofstream(to, std::ios::binary) << data;
}

void corrupt_copy(const std::string& from, const std::string& to, std::size_t offset) {
  std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing);
  std::fstream f(to, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(static_cast<std::streamoff>(offset));
  const std::string junk(64, '\xff');
  f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
}

}  // namespace yolotag::bag::testing
