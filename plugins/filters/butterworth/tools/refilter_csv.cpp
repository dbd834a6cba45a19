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

#include "yolotag/common/csv.hpp"
#include "yolotag/common/input_error.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/testkit.hpp"

namespace {

std::string unescape(std::string s) {
  for (std::size_t i = 0; (i = s.find("\\n", i)) != std::string::npos;) s.replace(i, 2, "\n");
  return s;
}

}  // namespace

int run(char** argv);

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: refilter_csv IN.csv OUT.csv FILTER_YAML\n");
    return 2;
  }
  try {
    return run(argv);
  } catch (const yolotag::common::InputError& e) {
    std::fprintf(stderr, "refilter_csv: %s\n", e.what());
    return 2;
  }
}

int run(char** argv) {
  // The common CSV reader: columns by name, errors naming file:line.
  const yolotag::common::CsvTable table(yolotag::common::read_text_file(argv[1]), argv[1]);
  const auto col = table.require({"frame", "t", "valid", "x", "y", "z", "yaw", "qw", "qx", "qy", "qz"});
  std::vector<std::vector<std::string>> rows;
  std::vector<yolotag::PoseEstimate> raw;
  for (const auto& row : table.rows()) {
    yolotag::PoseEstimate p;
    p.t = table.number(row, col[1]);
    p.valid = row.fields[col[2]] == "1";
    if (p.valid) {
      const Eigen::Quaterniond q(table.number(row, col[7]), table.number(row, col[8]), table.number(row, col[9]),
                                 table.number(row, col[10]));
      p.world_from_body.linear() = q.normalized().toRotationMatrix();
      p.world_from_body.translation() =
          Eigen::Vector3d(table.number(row, col[3]), table.number(row, col[4]), table.number(row, col[5]));
    } else {
      p.reason = "invalid in input";
    }
    raw.push_back(p);
    rows.push_back(row.fields);
  }
  yolotag::testkit::PluginHarness h(unescape(argv[3]), yolotag::PluginKind::kFilter);
  const auto out = h.filter_all(raw);
  if (out.size() != raw.size()) {
    std::fprintf(stderr, "filter returned %zu estimates for %zu\n", out.size(), raw.size());
    return 1;
  }
  std::ofstream o(argv[2]);
  for (std::size_t k = 0; k < table.header().size(); ++k) o << (k ? "," : "") << table.header()[k];
  o << "\n";
  char buf[64];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    auto& c = rows[i];
    if (out[i].valid) {
      const auto v = out[i].xyz_yaw();
      const Eigen::Quaterniond q(out[i].world_from_body.linear());
      const double vals[] = {v.x, v.y, v.z, v.yaw, q.w(), q.x(), q.y(), q.z()};
      for (int k = 0; k < 8; ++k) {
        std::snprintf(buf, sizeof buf, k < 4 ? "%.6f" : "%.9f", vals[k]);
        c[col[3 + static_cast<std::size_t>(k)]] = buf;
      }
    }
    for (std::size_t k = 0; k < c.size(); ++k) o << (k ? "," : "") << c[k];
    o << "\n";
  }
  return 0;
}
