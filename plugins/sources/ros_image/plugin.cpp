// The `ros_image` source: frames from a live ROS 1 image topic (bebop_autonomy's
// /bebop/image_raw, a usb_cam, a bag being played). Live: the runtime keeps the newest frame
// when the pipeline is busy, and so does this source between two next() calls.
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <ros/spinner.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/source.hpp"
#include "yolotag/ros1/convert.hpp"
#include "yolotag/ros1/image_convert.hpp"
#include "yolotag/ros1/node.hpp"

namespace yolotag::ros1 {

class RosImageSource : public Source {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_string("topic", "/bebop/image_raw").describe("image topic to subscribe to");
    s.add_enum("type", {"image", "compressed"}, "image")
        .describe("image: sensor_msgs/Image (mono8, bgr8, rgb8); compressed: "
                  "sensor_msgs/CompressedImage (jpeg, png), e.g. TOPIC/compressed");
    s.add_string("node_name", "yolotag")
        .describe("ROS node name (made unique with a suffix); the first ROS plugin's wins");
    s.add_double("first_image_timeout", 30.0)
        .range(0.01, 3600.0)
        .describe("seconds to wait for the first image before failing");
    s.add_double("idle_timeout", 5.0)
        .range(0.01, 3600.0)
        .describe("seconds without a new image after which the stream counts as ended (the "
                  "publisher stopped): the run ends normally");
    s.add_enum("stamp", {"header", "receipt"}, "header")
        .describe("frame time: the image's header.stamp, or the time it arrived (drivers "
                  "that do not stamp)");
    return s;
  }

  void configure(const Params& params, const StageContext& context) override {
    stage_ = context.stage;
    topic_ = params.get_string("topic");
    compressed_ = params.get_string("type") == "compressed";
    first_timeout_ = params.get_double("first_image_timeout");
    idle_timeout_ = params.get_double("idle_timeout");
    use_header_ = params.get_string("stamp") == "header";
    if (topic_.empty()) throw ConfigError("topic", "must name a topic");
    ensure_node(params.get_string("node_name"));
    nh_ = std::make_unique<ros::NodeHandle>();
    nh_->setCallbackQueue(&queue_);
    // Queue of 1 on the wire too: an old image is worth nothing to a live localiser.
    if (compressed_) {
      sub_ = nh_->subscribe<sensor_msgs::CompressedImage>(
          topic_, 1, [this](const sensor_msgs::CompressedImageConstPtr& m) { on_message(m, nullptr); });
    } else {
      sub_ = nh_->subscribe<sensor_msgs::Image>(
          topic_, 1, [this](const sensor_msgs::ImageConstPtr& m) { on_message(nullptr, m); });
    }
    spinner_ = std::make_unique<ros::AsyncSpinner>(1, &queue_);
    spinner_->start();
  }

  bool is_live() const override { return true; }

  void interrupt() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      interrupted_ = true;
    }
    cv_.notify_all();
  }

  std::optional<Frame> next() override {
    std::unique_lock<std::mutex> lock(mutex_);
    const double timeout = received_ == 0 ? first_timeout_ : idle_timeout_;
    const bool got = cv_.wait_for(lock, std::chrono::duration<double>(timeout),
                                  [this] { return pending_image_ || pending_compressed_ || interrupted_; });
    if (interrupted_) return std::nullopt;  // Ctrl-C: end the stream now, not at the next image
    if (!got) {
      if (received_ == 0) {
        throw StageError(stage_, "no image on topic '" + topic_ + "' within " +
                                     std::to_string(first_timeout_) +
                                     " s (is the publisher running? `rostopic info " + topic_ +
                                     "`; type: " + (compressed_ ? "compressed" : "image") + ")");
      }
      return std::nullopt;  // the stream ended
    }
    const auto image = std::move(pending_image_);
    const auto compressed = std::move(pending_compressed_);
    pending_image_.reset();
    pending_compressed_.reset();
    const std::uint64_t seq = pending_seq_;
    const ros::Time receipt = pending_receipt_;
    lock.unlock();

    Frame frame;
    frame.seq = seq;
    try {
      const std_msgs::Header& h = image ? image->header : compressed->header;
      frame.image = image ? image_from_msg(*image) : image_from_compressed(*compressed);
      frame.t = to_seconds(use_header_ && !h.stamp.isZero() ? h.stamp : receipt);
    } catch (const std::exception& e) {
      throw StageError(stage_, "topic '" + topic_ + "', image " + std::to_string(seq) + ": " + e.what());
    }
    return frame;
  }

  void close() override {
    if (spinner_) spinner_->stop();
    sub_.shutdown();
    spinner_.reset();
    nh_.reset();
  }

  ~RosImageSource() override { close(); }

 private:
  void on_message(const sensor_msgs::CompressedImageConstPtr& c, const sensor_msgs::ImageConstPtr& i) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_compressed_ = c;
      pending_image_ = i;
      pending_seq_ = received_++;  // a replaced image leaves a gap in seq
      pending_receipt_ = ros::Time::now();
    }
    cv_.notify_one();
  }

  std::string stage_, topic_;
  bool compressed_ = false, use_header_ = true;
  double first_timeout_ = 30, idle_timeout_ = 5;
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::NodeHandle> nh_;
  ros::Subscriber sub_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;

  std::mutex mutex_;
  std::condition_variable cv_;
  bool interrupted_ = false;  // guarded by mutex_
  sensor_msgs::ImageConstPtr pending_image_;
  sensor_msgs::CompressedImageConstPtr pending_compressed_;
  std::uint64_t pending_seq_ = 0, received_ = 0;
  ros::Time pending_receipt_;
};

}  // namespace yolotag::ros1

YOLOTAG_PLUGIN(yolotag::ros1::RosImageSource, "ros_image", yolotag::PluginKind::kSource, "1.0.0",
               "frames from a live ROS 1 image topic (e.g. /bebop/image_raw)",
               yolotag::kNeedsNothing)
