#pragma once
// What a bag holds, per topic, so that a missing or mistyped topic is reported with the list
// of topics the bag does have.

#include <cstdint>
#include <map>
#include <string>

#include <rosbag/bag.h>

namespace yolotag::bag {

struct TopicInfo {
  std::string datatype;     // "sensor_msgs/Image"
  std::uint32_t count = 0;  // messages
};

class BagInventory {
 public:
  explicit BagInventory(const rosbag::Bag& bag);
  const TopicInfo* find(const std::string& topic) const;
  // "/a (sensor_msgs/Image, 300 msgs), /b (...)" or "no topics".
  std::string describe() const;
  double begin_s() const { return begin_s_; }
  double end_s() const { return end_s_; }

 private:
  std::map<std::string, TopicInfo> topics_;
  double begin_s_ = 0, end_s_ = 0;
};

}  // namespace yolotag::bag
