#include "bag_inventory.hpp"

#include <sstream>

#include <rosbag/view.h>

#include "yolotag/ros1/convert.hpp"

namespace yolotag::bag {

BagInventory::BagInventory(const rosbag::Bag& bag) {
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    topics_[c->topic].datatype = c->datatype;
  }
  for (auto& [topic, info] : topics_) {
    rosbag::View one(bag, rosbag::TopicQuery(topic));
    info.count = one.size();
  }
  if (all.size() > 0) {
    begin_s_ = ros1::to_seconds(all.getBeginTime());
    end_s_ = ros1::to_seconds(all.getEndTime());
  }
}

const TopicInfo* BagInventory::find(const std::string& topic) const {
  auto it = topics_.find(topic);
  return it == topics_.end() ? nullptr : &it->second;
}

std::string BagInventory::describe() const {
  if (topics_.empty()) return "no topics";
  std::ostringstream out;
  bool first = true;
  for (const auto& [topic, info] : topics_) {
    out << (first ? "" : ", ") << topic << " (" << info.datatype << ", " << info.count << " msgs)";
    first = false;
  }
  return out.str();
}

}  // namespace yolotag::bag
