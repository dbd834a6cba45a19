#include "bag_source.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "bag_file_check.hpp"
#include "bag_inventory.hpp"
#include "gt_messages.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/ros1/convert.hpp"
#include "yolotag/ros1/image_convert.hpp"

namespace yolotag::bag {

namespace {

const char* kImageType = "sensor_msgs/Image";
const char* kCompressedType = "sensor_msgs/CompressedImage";

std::string fmt_t(double t) {
  std::ostringstream s;
  s.precision(3);
  s << std::fixed << t;
  return s.str();
}

}  // namespace

ParamSchema BagSource::schema() {
  ParamSchema s;
  s.add_path("path").existing().describe("the .bag file to replay");
  s.add_string("image_topic", "/camera/image_raw")
      .describe("sensor_msgs/Image (mono8, bgr8, rgb8) or sensor_msgs/CompressedImage (jpeg, "
                "png) topic");
  s.add_string("gt_topic", "")
      .describe("ground-truth pose topic (PoseStamped, PoseWithCovarianceStamped, "
                "TransformStamped as vicon_bridge publishes, or nav_msgs/Odometry), "
                "interpolated to each frame's stamp; empty: no ground truth");
  s.add_double("gt_max_gap", 0.1)
      .range(1e-6, 3600)
      .describe("seconds: frames between two ground-truth samples further apart than this "
                "(a tracking dropout) get no ground truth");
  s.add_string("camera_info_topic", "")
      .describe("sensor_msgs/CameraInfo topic; its first message is checked against the "
                "pipeline's camera and each image's size; empty: none");
  s.add_double("start", 0.0).at_least(0.0).describe("seconds into the bag to start at");
  s.add("end", ParamType::kDouble)
      .optional()
      .describe("seconds into the bag to stop at; absent: the end of the bag");
  s.add_double("rate", 0.0)
      .range(0.0, 1000.0)
      .describe("0: as fast as the pipeline runs (lossless); 1: the recorded rate; 2: twice it");
  s.add_enum("stamp", {"header", "bag"}, "header")
      .describe("frame time: the message's header.stamp (capture time) or the bag's receive "
                "time (for drivers that leave the header unstamped)");
  s.add_bool("recover_truncated", true)
      .describe("a bag whose index is missing or cut off (killed recording, truncated copy) is "
                "reindexed into a temp copy with `rosbag reindex` and read up to the damage; "
                "the run then ends with an error naming it");
  return s;
}

std::string BagSource::where(const std::string& topic) const {
  return "bag '" + bag_name_ + "', topic '" + topic + "'";
}

void BagSource::configure(const Params& params, const StageContext& context) {
  stage_ = context.stage;
  const std::filesystem::path path = params.get_path("path");
  bag_name_ = path.string();
  image_topic_ = params.get_string("image_topic");
  gt_topic_ = params.get_string("gt_topic");
  camera_info_topic_ = params.get_string("camera_info_topic");
  gt_max_gap_ = params.get_double("gt_max_gap");
  rate_ = params.get_double("rate");
  use_header_stamp_ = params.get_string("stamp") == "header";
  if (image_topic_.empty()) throw ConfigError("image_topic", "must name a topic");

  // rosbag trusts the file's lengths (a damaged bag made it read past a heap block): every
  // record is checked first (bag_file_check.hpp), and so is the reindexed copy of a truncated
  // bag before rosbag opens it.
  BagFileState state;
  try {
    state = check_bag_file(path);
  } catch (const std::runtime_error& e) {  // BagDamaged, or a file that cannot be read
    throw ConfigError("path", e.what());
  }
  std::string damage = state.reason;
  if (!state.truncated) {
    try {
      bag_ = std::make_unique<rosbag::Bag>(path.string(), rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      damage = e.what();  // something the check lets pass: recovery may still read it
    }
  }
  if (!bag_) {
    if (!params.get_bool("recover_truncated")) {
      throw ConfigError("path", "bag '" + bag_name_ + "' cannot be read: " + damage +
                                    " (truncated or unindexed? `rosbag reindex` may recover it)");
    }
    try {
      recovered_ = std::make_unique<RecoveredBag>(path);
      state = check_bag_file(recovered_->path());
      if (state.truncated) throw std::runtime_error("the reindexed copy is incomplete: " + state.reason);
      bag_ = std::make_unique<rosbag::Bag>(recovered_->path().string(), rosbag::bagmode::Read);
    } catch (const std::exception& e2) {
      throw ConfigError("path", "bag '" + bag_name_ + "' cannot be read (" + damage +
                                    ") and could not be recovered: " + e2.what());
    }
    context.warn("bag '" + bag_name_ + "' is damaged (" + damage +
                 "); reading the messages before the damage from a reindexed copy");
  }
  // A damaged chunk: rosbag reads a chunk only for a message in it, so every view below ends
  // before the chunk's first message and rosbag never touches it.
  ros::Time read_until = ros::TIME_MAX;
  if (state.damaged_chunk) {
    damaged_chunk_ = state.damaged_chunk->reason;
    // (nsec clamped: a damaged time must not make ros::Time throw)
    const ros::Time t(state.damaged_chunk->sec, std::min<std::uint32_t>(state.damaged_chunk->nsec, 999999999));
    if (t <= ros::TIME_MIN) throw ConfigError("path", damaged_chunk_ + " (no message comes before it)");
    read_until = t - ros::Duration(0, 1);
    context.warn(damaged_chunk_ + "; reading the messages before t = " + fmt_t(ros1::to_seconds(t)) +
                 " (bag time)");
  }

  const BagInventory inventory(*bag_);
  const TopicInfo* image = inventory.find(image_topic_);
  if (image == nullptr) {
    throw ConfigError("image_topic", "bag '" + bag_name_ + "' has no topic '" + image_topic_ +
                                         "'; it has " + inventory.describe());
  }
  if (image->datatype != kImageType && image->datatype != kCompressedType) {
    throw ConfigError("image_topic", where(image_topic_) + " carries " + image->datatype +
                                         ", not sensor_msgs/Image or sensor_msgs/CompressedImage");
  }
  compressed_ = image->datatype == kCompressedType;
  if (!gt_topic_.empty()) {
    const TopicInfo* gt = inventory.find(gt_topic_);
    if (gt == nullptr) {
      throw ConfigError("gt_topic", "bag '" + bag_name_ + "' has no topic '" + gt_topic_ +
                                        "'; it has " + inventory.describe());
    }
    if (!is_gt_datatype(gt->datatype)) {
      throw ConfigError("gt_topic", where(gt_topic_) + " carries " + gt->datatype + ", not one of " +
                                        gt_datatypes_text());
    }
  }
  if (!camera_info_topic_.empty()) {
    const TopicInfo* ci = inventory.find(camera_info_topic_);
    if (ci == nullptr || ci->datatype != "sensor_msgs/CameraInfo") {
      throw ConfigError("camera_info_topic",
                        ci == nullptr ? "bag '" + bag_name_ + "' has no topic '" + camera_info_topic_ +
                                            "'; it has " + inventory.describe()
                                      : where(camera_info_topic_) + " carries " + ci->datatype +
                                            ", not sensor_msgs/CameraInfo");
    }
  }

  const double start = params.get_double("start");
  const double duration = inventory.end_s() - inventory.begin_s();
  std::optional<double> end;
  if (params.has("end")) {
    end = params.get_double("end");
    if (*end <= start) {
      throw ConfigError("end", "end " + fmt_t(*end) + " s must be after start " + fmt_t(start) + " s");
    }
  }
  if (start > duration) {
    throw ConfigError("start", "start " + fmt_t(start) + " s is past the end of bag '" + bag_name_ +
                                   "' (" + fmt_t(duration) + " s long)");
  }
  const ros::Time t0 = ros1::to_ros_time(inventory.begin_s() + start);
  const ros::Time t1 = std::min(end ? ros1::to_ros_time(inventory.begin_s() + *end) : ros::TIME_MAX, read_until);
  read_until_ = read_until;

  if (!gt_topic_.empty()) load_ground_truth(*bag_, context);
  if (!camera_info_topic_.empty()) load_camera_info(*bag_, context);

  view_ = std::make_unique<rosbag::View>(*bag_, rosbag::TopicQuery(image_topic_), t0, t1);
  frame_count_ = view_->size();
  if (frame_count_ == 0 && !damaged_chunk_.empty()) {
    throw ConfigError("path", damaged_chunk_ + " (" + where(image_topic_) + " has no message before it)");
  }
  if (frame_count_ == 0) {
    throw ConfigError(params.has("end") ? "end" : "start",
                      where(image_topic_) + " has no message between " + fmt_t(start) + " s and " +
                          (end ? fmt_t(*end) + " s" : "the end"));
  }
  // Decode the first image now: a wrong encoding is a configuration problem, better reported
  // before the run than as the first frame's failure.
  it_ = view_->begin();
  try {
    ros::Time stamp;
    decode_image(*it_, &stamp);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("image_topic", where(image_topic_) + ": " + e.what());
  } catch (const rosbag::BagException& e) {
    throw ConfigError("path", where(image_topic_) + ": first image unreadable: " + e.what());
  }
}

void BagSource::load_ground_truth(const rosbag::Bag& bag, const StageContext& context) {
  // All of it, up front: a frame needs the sample after its stamp, which may lie anywhere
  // later in the bag, and poses are small (10 minutes at 200 Hz: 120k samples, 7 MB).
  rosbag::View view(bag, rosbag::TopicQuery(gt_topic_), ros::TIME_MIN, read_until_);
  std::size_t index = 0;
  try {
    for (auto it = view.begin(); it != view.end(); ++it, ++index) {
      const StampedPose p = read_gt_pose(*it);
      gt_.add(use_header_stamp_ ? p.header_t : ros1::to_seconds(it->getTime()), p.world_from_body);
    }
  } catch (const std::exception& e) {
    // Keep what was read: frames before the damage still get their ground truth.
    context.warn(where(gt_topic_) + ": message " + std::to_string(index) + " unreadable (" +
                 e.what() + "); ground truth stops at t = " +
                 (gt_.empty() ? std::string("(none read)") : fmt_t(gt_.last_t())));
  }
  if (gt_.empty()) {
    throw ConfigError("gt_topic", where(gt_topic_) + " holds no readable pose");
  }
}

void BagSource::load_camera_info(const rosbag::Bag& bag, const StageContext& context) {
  rosbag::View view(bag, rosbag::TopicQuery(camera_info_topic_), ros::TIME_MIN, read_until_);
  try {
    if (view.size() == 0) throw std::invalid_argument("no message before the damaged chunk (" + damaged_chunk_ + ")");
    auto info = view.begin()->instantiate<sensor_msgs::CameraInfo>();
    if (!info) throw std::invalid_argument("not a sensor_msgs/CameraInfo");
    camera_ = std::make_shared<CameraModel>(ros1::from_camera_info(*info));
  } catch (const std::exception& e) {
    throw ConfigError("camera_info_topic", where(camera_info_topic_) + ": " + e.what());
  }
  if (context.camera) {
    const CameraModel& a = *context.camera;
    const CameraModel& b = *camera_;
    double k_diff = 0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) k_diff = std::max(k_diff, std::abs(a.K()(r, c) - b.K()(r, c)));
    if (a.width() != b.width() || a.height() != b.height() || k_diff > 1e-6) {
      std::ostringstream msg;
      msg << where(camera_info_topic_) << ": the bag's calibration (" << b.width() << "x"
          << b.height() << ", fx " << b.fx() << ", fy " << b.fy() << ", cx " << b.cx() << ", cy "
          << b.cy() << ") differs from the pipeline's camera (" << a.width() << "x" << a.height()
          << ", fx " << a.fx() << ", fy " << a.fy() << ", cx " << a.cx() << ", cy " << a.cy()
          << "); the bag's calibration is used by every later stage";
      context.warn(msg.str());
    }
  }
}

double BagSource::stamp_of(const rosbag::MessageInstance& m, const ros::Time& header_stamp) const {
  return ros1::to_seconds(use_header_stamp_ ? header_stamp : m.getTime());
}

cv::Mat BagSource::decode_image(const rosbag::MessageInstance& m, ros::Time* header_stamp) const {
  if (compressed_) {
    auto msg = m.instantiate<sensor_msgs::CompressedImage>();
    if (!msg) throw std::invalid_argument("message is not a sensor_msgs/CompressedImage");
    *header_stamp = msg->header.stamp;
    return ros1::image_from_compressed(*msg);
  }
  auto msg = m.instantiate<sensor_msgs::Image>();
  if (!msg) throw std::invalid_argument("message is not a sensor_msgs/Image");
  *header_stamp = msg->header.stamp;
  return ros1::image_from_msg(*msg);
}

void BagSource::pace(double bag_t) {
  if (rate_ <= 0.0) return;
  const auto now = std::chrono::steady_clock::now();
  if (!wall0_) {
    wall0_ = now;
    bag_t0_ = bag_t;
    return;
  }
  const auto due = *wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>((bag_t - bag_t0_) / rate_));
  if (due > now) std::this_thread::sleep_until(due);
}

std::optional<Frame> BagSource::next() {
  if (done_) return std::nullopt;
  if (it_ == view_->end()) {
    done_ = true;
    if (!damaged_chunk_.empty()) {
      throw StageError(stage_, where(image_topic_) + ": the bag ends early, at a damaged chunk (" + damaged_chunk_ +
                                   "); " + std::to_string(delivered_) + " frames before it were delivered" +
                                   (delivered_ ? " (last at t = " + fmt_t(last_t_) + " s)" : ""));
    }
    if (recovered_) {
      throw StageError(stage_, where(image_topic_) + ": the bag is truncated; it ends after " +
                                   std::to_string(delivered_) + " frames (last at t = " +
                                   fmt_t(last_t_) + " s) and the rest of the recording is lost");
    }
    return std::nullopt;
  }
  Frame frame;
  try {
    const rosbag::MessageInstance& m = *it_;
    ros::Time header_stamp;
    frame.image = decode_image(m, &header_stamp);
    frame.t = stamp_of(m, header_stamp);
    frame.seq = delivered_;
    if (camera_ && (frame.image.cols != camera_->width() || frame.image.rows != camera_->height())) {
      throw std::invalid_argument("image is " + std::to_string(frame.image.cols) + "x" +
                                  std::to_string(frame.image.rows) + " but " + camera_info_topic_ +
                                  " says " + std::to_string(camera_->width()) + "x" +
                                  std::to_string(camera_->height()));
    }
    pace(ros1::to_seconds(m.getTime()));
    ++it_;
  } catch (const std::exception& e) {
    done_ = true;
    throw StageError(stage_, where(image_topic_) + ": message " + std::to_string(delivered_) +
                                 " unreadable (" + e.what() + "); " + std::to_string(delivered_) +
                                 " frames before it were delivered" +
                                 (delivered_ ? " (last at t = " + fmt_t(last_t_) + " s)" : ""));
  }
  if (!gt_.empty()) frame.gt_world_from_body = gt_.at(frame.t, gt_max_gap_);
  ++delivered_;
  last_t_ = frame.t;
  return frame;
}

void BagSource::close() {
  view_.reset();
  bag_.reset();
  recovered_.reset();
}

}  // namespace yolotag::bag

YOLOTAG_PLUGIN(yolotag::bag::BagSource, "bag", yolotag::PluginKind::kSource, "1.0.0",
               "replays a ROS 1 bag: images, ground truth interpolated to each frame",
               yolotag::kMayProvideCamera)
