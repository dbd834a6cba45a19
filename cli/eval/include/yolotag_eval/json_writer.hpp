#pragma once
// A streaming interface for building the result files (objects, arrays, strings, numbers,
// booleans) on top of nlohmann-json (the common io library's Json): escaping and number
// printing are the library's; NaN and infinities become null, as JSON has no such numbers.

#include <cstddef>
#include <string>
#include <vector>

#include "yolotag/common/json.hpp"

namespace yolotag::eval {

class JsonWriter {
 public:
  explicit JsonWriter(int indent = 2) : indent_(indent) {}

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double v);
  JsonWriter& value(long long v);
  JsonWriter& value(std::size_t v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(int v) { return value(static_cast<long long>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(const std::string& v);
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& null();
  // A whole JSON text written by another writer, inserted as one value.
  JsonWriter& raw(const std::string& json);
  template <class T>
  JsonWriter& field(const std::string& k, const T& v) { key(k); return value(v); }
  JsonWriter& field_numbers(const std::string& k, const std::vector<double>& v);

  // The document, indented by `indent` spaces a level (0: one line).
  std::string str() const;

 private:
  JsonWriter& put(common::Json v, bool open);
  common::Json root_;
  std::vector<common::Json*> open_;  // containers not yet closed, innermost last
  std::string key_;
  bool have_key_ = false;
  int indent_;
};

}  // namespace yolotag::eval
