#include "yolotag/testkit_run.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "yolotag/errors.hpp"

namespace yolotag::testkit {

CapturedRun run_capturing_log(const PipelineConfig& config, const RunOptions& options) {
  std::ostringstream log;
  std::streambuf* saved = std::cerr.rdbuf(log.rdbuf());
  CapturedRun out;
  try {
    out.stats = run_pipeline(config, options);
  } catch (...) {
    std::cerr.rdbuf(saved);
    throw;
  }
  std::cerr.rdbuf(saved);
  out.log = log.str();
  return out;
}

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : line) {
    if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field += c;
    }
  }
  fields.push_back(field);
  return fields;
}

}  // namespace

std::vector<PoseCsvRow> read_pose_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot open the pose file");
  std::string line;
  if (!std::getline(in, line)) throw Error(path.string() + ":1: empty, no header");
  std::map<std::string, std::size_t> column;
  const std::vector<std::string> header = split_fields(line);
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (const char* required : {"frame", "t", "valid", "x", "y", "z"})
    if (!column.count(required))
      throw Error(path.string() + ":1: no column '" + required + "' in the header: not a csv sink's pose file");
  const bool has_gt = column.count("gt_x") && column.count("gt_y") && column.count("gt_z");
  std::vector<PoseCsvRow> rows;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    const std::vector<std::string> f = split_fields(line);
    const auto at = [&](const char* name) -> const std::string& {
      const std::size_t i = column.at(name);
      if (i >= f.size())
        throw Error(path.string() + ":" + std::to_string(line_no) + ": " + std::to_string(f.size()) +
                    " fields, no '" + name + "'");
      return f[i];
    };
    const auto number = [&](const char* name) {
      const std::string& s = at(name);
      try {
        std::size_t used = 0;
        const double v = std::stod(s, &used);
        if (used == s.size()) return v;
      } catch (const std::exception&) {
      }
      throw Error(path.string() + ":" + std::to_string(line_no) + ": " + name + " '" + s + "' is not a number");
    };
    PoseCsvRow r;
    r.frame = static_cast<std::uint64_t>(number("frame"));
    r.t = number("t");
    r.valid = at("valid") == "1";
    // One column after the other (arguments of one call are read in no fixed order), so that
    // an error names the first bad column.
    const auto vector_of = [&](const char* x, const char* y, const char* z) {
      Eigen::Vector3d v;
      v.x() = number(x);
      v.y() = number(y);
      v.z() = number(z);
      return v;
    };
    if (r.valid) r.position = vector_of("x", "y", "z");
    if (has_gt && !at("gt_x").empty()) r.gt_position = vector_of("gt_x", "gt_y", "gt_z");
    rows.push_back(r);
  }
  return rows;
}

std::optional<double> position_rmse(const std::vector<PoseCsvRow>& rows) {
  double sum2 = 0;
  std::size_t n = 0;
  for (const PoseCsvRow& r : rows) {
    if (!r.valid || !r.gt_position) continue;
    sum2 += (r.position - *r.gt_position).squaredNorm();
    ++n;
  }
  if (n == 0) return std::nullopt;
  return std::sqrt(sum2 / static_cast<double>(n));
}

}  // namespace yolotag::testkit
