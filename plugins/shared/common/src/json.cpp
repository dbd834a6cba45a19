#include "yolotag/common/json.hpp"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace yolotag::common {

std::string dump_json(const Json& value, int indent) {
  return value.dump(indent > 0 ? indent : -1, ' ', false, Json::error_handler_t::replace);
}

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

void write_json_file(const std::filesystem::path& path, const Json& value) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << dump_json(value, 2) << "\n";
  if (!out) throw std::runtime_error("error writing " + path.string());
}

}  // namespace yolotag::common
