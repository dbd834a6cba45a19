#pragma once
// Parameters are declared once per plugin (GStreamer-style): the same schema validates the
// pipeline YAML, fills defaults and prints `yolotag-run --describe`.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace yolotag {

enum class ParamType { kBool, kInt, kDouble, kString, kPath, kEnum, kIntList, kDoubleList };
const char* to_string(ParamType type);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<std::int64_t>,
                                std::vector<double>>;
std::string format_value(const ParamValue& value);

// One declared parameter. Built fluently: schema.add_double("fps").default_value(30.0)...
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kString;
  std::optional<ParamValue> default_value;  // none and !required: the parameter is optional
  bool required = false;
  std::optional<double> min, max;          // for numbers and each element of number lists
  std::vector<std::string> choices;         // for kEnum
  std::optional<std::size_t> list_size;     // exact element count for lists, when fixed
  bool must_exist = false;                  // for kPath: checked during validation
  std::string doc;

  ParamSpec& default_value_of(ParamValue v) { default_value = std::move(v); return *this; }
  ParamSpec& is_required() { required = true; return *this; }
  ParamSpec& optional() { required = false; return *this; }  // no default, may be absent
  ParamSpec& range(double lo, double hi) { min = lo; max = hi; return *this; }
  ParamSpec& at_least(double lo) { min = lo; return *this; }
  ParamSpec& size(std::size_t n) { list_size = n; return *this; }
  ParamSpec& existing() { must_exist = true; return *this; }
  ParamSpec& describe(std::string text) { doc = std::move(text); return *this; }

  // Checks a value against type, range, choices and size; returns the broken rule or "".
  std::string check(const ParamValue& value) const;
  std::string rule_text() const;  // "double in [0.1, 1000]", "one of {a, b}"
};

class ParamSchema {
 public:
  ParamSpec& add_bool(std::string name, bool default_value);
  ParamSpec& add_int(std::string name, std::int64_t default_value);
  ParamSpec& add_double(std::string name, double default_value);
  ParamSpec& add_string(std::string name, std::string default_value);
  ParamSpec& add_enum(std::string name, std::vector<std::string> choices,
                      std::string default_value);
  ParamSpec& add_path(std::string name);  // required unless given a default
  ParamSpec& add_int_list(std::string name, std::vector<std::int64_t> default_value);
  ParamSpec& add_double_list(std::string name, std::vector<double> default_value);
  // A parameter of any type with no default: required unless marked optional.
  ParamSpec& add(std::string name, ParamType type);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  ParamSpec& push(ParamSpec spec);
  std::vector<ParamSpec> specs_;
};

// The validated parameters of one stage, defaults filled, paths absolute.
class Params {
 public:
  Params() = default;
  explicit Params(std::map<std::string, ParamValue> values) : values_(std::move(values)) {}

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  bool get_bool(const std::string& name) const;
  std::int64_t get_int(const std::string& name) const;
  double get_double(const std::string& name) const;  // ints are widened
  const std::string& get_string(const std::string& name) const;  // strings, enums and paths
  std::filesystem::path get_path(const std::string& name) const;
  std::vector<std::int64_t> get_int_list(const std::string& name) const;
  std::vector<double> get_double_list(const std::string& name) const;

  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

}  // namespace yolotag
