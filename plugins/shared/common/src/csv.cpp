#include "yolotag/common/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <fstream>
#include <sstream>

#include "yolotag/common/input_error.hpp"

namespace yolotag::common {

namespace {
std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}
}  // namespace

std::vector<std::string> split_fields(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(sep, start);
    out.push_back(trim(line.substr(start, pos == std::string::npos ? std::string::npos : pos - start)));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return out;
}

std::optional<double> parse_finite(const std::string& field) {
  if (field.empty()) return std::nullopt;
  const char* begin = field.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end != begin + field.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

CsvTable::CsvTable(const std::string& text, std::string name, bool require_rows)
    : name_(std::move(name)) {
  std::size_t line_no = 0, pos = 0;
  bool have_header = false;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    const std::string line = trim(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    auto fields = split_fields(line, ',');
    if (!have_header) {
      header_ = std::move(fields);
      header_line_ = line_no;
      for (std::size_t i = 0; i < header_.size(); ++i) {
        if (header_[i].empty())
          throw InputError(name_, line_no, "header column " + std::to_string(i + 1) + " has no name");
        if (!index_.emplace(header_[i], i).second)
          throw InputError(name_, line_no, "header names column '" + header_[i] + "' twice");
      }
      have_header = true;
      continue;
    }
    if (fields.size() != header_.size())
      throw InputError(name_, line_no,
                       std::to_string(fields.size()) + " fields, but the header (line " +
                           std::to_string(header_line_) + ") has " +
                           std::to_string(header_.size()));
    rows_.push_back(CsvRow{line_no, std::move(fields)});
  }
  if (!have_header) throw InputError(name_, 0, "empty file (no header, no rows)");
  if (require_rows && rows_.empty())
    throw InputError(name_, header_line_, "no data rows after the header");
}

std::optional<std::size_t> CsvTable::column(const std::string& name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::size_t> CsvTable::require(const std::vector<std::string>& names) const {
  std::vector<std::size_t> cols;
  std::vector<std::string> missing;
  for (const auto& n : names) {
    const auto c = column(n);
    if (c) cols.push_back(*c);
    else missing.push_back("'" + n + "'");
  }
  if (!missing.empty())
    throw InputError(name_, header_line_,
                     "missing column" + std::string(missing.size() > 1 ? "s " : " ") +
                         join(missing) + " (the header has: " + join(header_) + ")");
  return cols;
}

bool CsvTable::empty(const CsvRow& row, std::size_t column) const {
  return row.fields.at(column).empty();
}

double CsvTable::number(const CsvRow& row, std::size_t column) const {
  const std::string& f = row.fields.at(column);
  if (f.empty()) throw InputError(name_, row.line, "column '" + header_[column] + "' is empty");
  const auto v = parse_finite(f);
  if (!v)
    throw InputError(name_, row.line,
                     "column '" + header_[column] + "' is not a finite number: '" + f + "'");
  return *v;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace yolotag::common
