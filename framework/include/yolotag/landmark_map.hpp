#pragma once
// The known world: marker id -> 6-DoF pose of the marker in the world and its edge length.
//
// Marker frame: origin at the marker centre, x to the right and y up as the marker is seen
// upright from the front, z out of the printed face towards the viewer. Its corners, in the
// framework's order (top-left, top-right, bottom-right, bottom-left), are
// (-s/2, s/2, 0), (s/2, s/2, 0), (s/2, -s/2, 0), (-s/2, -s/2, 0) with s the edge length of
// the black square.

#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace yolotag {

struct Landmark {
  int id = -1;
  double size = 0.0;  // edge of the black square, metres
  Eigen::Isometry3d world_from_marker = Eigen::Isometry3d::Identity();

  // World coordinates of the four corners, framework order.
  std::array<Eigen::Vector3d, 4> world_corners() const;
};

class LandmarkMap {
 public:
  LandmarkMap() = default;
  explicit LandmarkMap(std::vector<Landmark> landmarks, std::string family = "tag36h11");

  // YAML:  family: tag36h11
  //        markers:
  //          - {id: 1, size: 0.20, position: [x, y, z], rpy_deg: [roll, pitch, yaw]}
  // Throws ConfigError naming the file, line and key on any problem (duplicate ids too).
  static LandmarkMap load_yaml(const std::filesystem::path& path);

  const Landmark* find(int id) const;  // nullptr when the id is not in the map
  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  const std::string& family() const { return family_; }
  std::size_t size() const { return landmarks_.size(); }

 private:
  std::vector<Landmark> landmarks_;
  std::map<int, std::size_t> index_;
  std::string family_;
};

}  // namespace yolotag
