#pragma once
// A minimal streaming JSON writer: objects, arrays, strings, numbers (NaN and infinities
// become null, as JSON has no such numbers), booleans. Enough for our result files.

#include <cstddef>
#include <string>
#include <vector>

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

  const std::string& str() const { return out_; }
  static std::string escape(const std::string& s);

 private:
  void before_value();
  void newline();
  void close(char bracket);
  std::string out_;
  std::vector<bool> first_;  // per open container: no element written yet
  bool after_key_ = false;
  int indent_;
};

}  // namespace yolotag::eval
