#include "detections_msg.hpp"

#include <algorithm>
#include <stdexcept>

namespace yolotag::bag {

sensor_msgs::PointCloud to_detections_msg(const std::vector<Detection>& detections) {
  sensor_msgs::PointCloud msg;
  msg.channels.resize(3);
  msg.channels[0].name = "id";
  msg.channels[1].name = "confidence";
  msg.channels[2].name = "corner";
  for (const Detection& d : detections) {
    for (int c = 0; c < 4; ++c) {
      geometry_msgs::Point32 p;
      p.x = static_cast<float>(d.corners[static_cast<std::size_t>(c)].x);
      p.y = static_cast<float>(d.corners[static_cast<std::size_t>(c)].y);
      p.z = 0.0f;
      msg.points.push_back(p);
      msg.channels[0].values.push_back(static_cast<float>(d.id));
      msg.channels[1].values.push_back(static_cast<float>(d.confidence));
      msg.channels[2].values.push_back(static_cast<float>(c));
    }
  }
  return msg;
}

std::vector<Detection> from_detections_msg(const sensor_msgs::PointCloud& msg) {
  auto channel = [&](const std::string& name) -> const std::vector<float>& {
    for (const auto& ch : msg.channels) {
      if (ch.name == name) {
        if (ch.values.size() != msg.points.size()) {
          throw std::invalid_argument("detections channel '" + name + "' has " +
                                      std::to_string(ch.values.size()) + " values for " +
                                      std::to_string(msg.points.size()) + " points");
        }
        return ch.values;
      }
    }
    throw std::invalid_argument("detections cloud has no '" + name + "' channel");
  };
  if (msg.points.size() % 4 != 0) {
    throw std::invalid_argument("detections cloud has " + std::to_string(msg.points.size()) +
                                " points, not 4 per marker");
  }
  const auto& ids = channel("id");
  const auto& conf = channel("confidence");
  std::vector<Detection> out;
  for (std::size_t k = 0; k < msg.points.size() / 4; ++k) {
    Detection d;
    d.id = static_cast<int>(ids[4 * k]);
    d.confidence = conf[4 * k];
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (std::size_t c = 0; c < 4; ++c) {
      const auto& p = msg.points[4 * k + c];
      d.corners[c] = cv::Point2d(p.x, p.y);
      x0 = std::min(x0, static_cast<double>(p.x));
      y0 = std::min(y0, static_cast<double>(p.y));
      x1 = std::max(x1, static_cast<double>(p.x));
      y1 = std::max(y1, static_cast<double>(p.y));
    }
    d.box = cv::Rect2d(x0, y0, x1 - x0, y1 - y0);
    out.push_back(d);
  }
  return out;
}

}  // namespace yolotag::bag
