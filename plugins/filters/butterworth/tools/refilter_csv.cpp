// Runs a filter plugin over the raw poses of a csv sink's pose file and writes the same file
// with the filtered poses, so filter settings can be compared on one run of the detector and
// solver (which costs a minute a flight) instead of one run each.
//   build/bin/refilter_csv IN.csv OUT.csv "plugin: butterworth\ncutoff_hz: 2"
// Columns are the csv sink's: frame,t,valid,x,y,z,yaw,qw,qx,qy,qz,markers,reproj_px[,gt_...].

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

std::string unescape(std::string s) {
  for (std::size_t i = 0; (i = s.find("\\n", i)) != std::string::npos;) s.replace(i, 2, "\n");
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: refilter_csv IN.csv OUT.csv FILTER_YAML\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  std::string header;
  if (!std::getline(in, header) || header.rfind("frame,t,valid,x,y,z,yaw,qw,qx,qy,qz", 0) != 0) {
    std::fprintf(stderr, "%s: not a csv sink pose file (header %s)\n", argv[1], header.c_str());
    return 2;
  }
  std::vector<std::vector<std::string>> rows;
  std::vector<yolotag::PoseEstimate> raw;
  for (std::string line; std::getline(in, line);) {
    auto c = split(line);
    if (c.size() < 13) continue;
    yolotag::PoseEstimate p;
    p.t = std::stod(c[1]);
    p.valid = c[2] == "1";
    if (p.valid) {
      const Eigen::Quaterniond q(std::stod(c[7]), std::stod(c[8]), std::stod(c[9]), std::stod(c[10]));
      p.world_from_body.linear() = q.normalized().toRotationMatrix();
      p.world_from_body.translation() = Eigen::Vector3d(std::stod(c[3]), std::stod(c[4]), std::stod(c[5]));
    } else {
      p.reason = "invalid in input";
    }
    raw.push_back(p);
    rows.push_back(std::move(c));
  }
  yolotag::testkit::PluginHarness h(unescape(argv[3]), yolotag::PluginKind::kFilter);
  const auto out = h.filter_all(raw);
  if (out.size() != raw.size()) {
    std::fprintf(stderr, "filter returned %zu estimates for %zu\n", out.size(), raw.size());
    return 1;
  }
  std::ofstream o(argv[2]);
  o << header << "\n";
  char buf[64];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto& c = rows[i];
    if (out[i].valid) {
      const auto v = out[i].xyz_yaw();
      const Eigen::Quaterniond q(out[i].world_from_body.linear());
      const double vals[] = {v.x, v.y, v.z, v.yaw, q.w(), q.x(), q.y(), q.z()};
      for (int k = 0; k < 8; ++k) {
        std::snprintf(buf, sizeof buf, k < 4 ? "%.6f" : "%.9f", vals[k]);
        c[3 + static_cast<std::size_t>(k)] = buf;
      }
    }
    for (std::size_t k = 0; k < c.size(); ++k) o << (k ? "," : "") << c[k];
    o << "\n";
  }
  return 0;
}
