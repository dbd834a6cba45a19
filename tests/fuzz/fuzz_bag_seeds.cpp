// Writes the seed corpus of fuzz_bag into a folder: small bags written by rosbag's own writer
// (the bag tests' fixtures), each prefixed by fuzz_bag's option byte.
// usage: fuzz_bag_seeds DIR
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>

#include "bag_fixtures.hpp"

using yolotag::bag::testing::SyntheticBag;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_bag_seeds DIR\n";
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  struct Seed {
    std::string name, encoding, gt_type;
    bool camera_info;
    unsigned char options;  // fuzz_bag.cpp: 1 gt, 2 camera_info, 4 bag stamps, 8 compressed
  };
  const Seed seeds[] = {
      {"bgr8_pose_info", "bgr8", "pose", true, 1 | 2},
      {"mono8_transform", "mono8", "transform", false, 1 | 4},
      {"rgb8_odom", "rgb8", "odom", false, 1},
      {"png_info", "png", "", true, 2 | 8},
      {"jpeg", "jpeg", "", false, 8},
  };
  for (const Seed& s : seeds) {
    SyntheticBag spec;
    spec.path = (dir / (s.name + ".bag.tmp")).string();
    spec.frames = 3;
    spec.width = 8;
    spec.height = 6;
    spec.encoding = s.encoding;
    spec.gt_type = s.gt_type;
    spec.gt_rate = 20.0;
    spec.camera_info = s.camera_info;
    spec.chunk_bytes = 1024;
    if (s.options & 8) spec.image_topic = "/cam/image_raw/compressed";
    yolotag::bag::testing::write_bag(spec);
    std::ifstream in(spec.path, std::ios::binary);
    const std::string bag((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream out(dir / s.name, std::ios::binary);
    out.put(static_cast<char>(s.options));
    out << bag;
    std::filesystem::remove(spec.path);
  }
  return 0;
}
