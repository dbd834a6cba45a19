#include "yolotag/params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "yolotag/errors.hpp"

namespace yolotag {

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kPath: return "path";
    case ParamType::kEnum: return "enum";
    case ParamType::kIntList: return "int list";
    case ParamType::kDoubleList: return "double list";
  }
  return "?";
}

namespace {
std::string format_number(double v) {
  std::ostringstream out;
  out.precision(12);
  out << v;
  return out.str();
}
}  // namespace

std::string format_value(const ParamValue& value) {
  struct Visitor {
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(double v) const { return format_number(v); }
    std::string operator()(const std::string& v) const { return v; }
    std::string operator()(const std::vector<std::int64_t>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
      return s + "]";
    }
    std::string operator()(const std::vector<double>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

std::string ParamSpec::rule_text() const {
  std::string text = to_string(type);
  if (type == ParamType::kEnum) {
    text = "one of {";
    for (std::size_t i = 0; i < choices.size(); ++i) text += (i ? ", " : "") + choices[i];
    return text + "}";
  }
  if (list_size) text += " of " + std::to_string(*list_size);
  if (min && max) {
    text += " in [" + format_number(*min) + ", " + format_number(*max) + "]";
  } else if (min) {
    text += " >= " + format_number(*min);
  } else if (max) {
    text += " <= " + format_number(*max);
  }
  if (must_exist) text += ", must exist";
  return text;
}

std::string ParamSpec::check(const ParamValue& value) const {
  auto in_range = [&](double v) {
    if (!std::isfinite(v)) return false;
    return !((min && v < *min) || (max && v > *max));
  };
  const std::string shown = format_value(value);
  switch (type) {
    case ParamType::kBool:
      if (!std::holds_alternative<bool>(value)) return "expected a bool, got '" + shown + "'";
      return "";
    case ParamType::kInt: {
      if (!std::holds_alternative<std::int64_t>(value)) return "expected an int, got '" + shown + "'";
      if (!in_range(double(std::get<std::int64_t>(value))))
        return "value " + shown + " is out of range: " + rule_text();
      return "";
    }
    case ParamType::kDouble: {
      double v;
      if (std::holds_alternative<double>(value)) v = std::get<double>(value);
      else if (std::holds_alternative<std::int64_t>(value)) v = double(std::get<std::int64_t>(value));
      else return "expected a number, got '" + shown + "'";
      if (!in_range(v)) return "value " + shown + " is out of range: " + rule_text();
      return "";
    }
    case ParamType::kString:
    case ParamType::kPath:
      if (!std::holds_alternative<std::string>(value)) return "expected a string, got '" + shown + "'";
      if (type == ParamType::kPath && std::get<std::string>(value).empty()) return "path is empty";
      return "";
    case ParamType::kEnum: {
      if (!std::holds_alternative<std::string>(value)) return "expected one of the choices, got '" + shown + "'";
      const auto& s = std::get<std::string>(value);
      if (std::find(choices.begin(), choices.end(), s) == choices.end())
        return "value '" + s + "' is not " + rule_text();
      return "";
    }
    case ParamType::kIntList: {
      if (!std::holds_alternative<std::vector<std::int64_t>>(value))
        return "expected a list of ints, got '" + shown + "'";
      const auto& v = std::get<std::vector<std::int64_t>>(value);
      if (list_size && v.size() != *list_size)
        return "expected " + std::to_string(*list_size) + " elements, got " + std::to_string(v.size());
      for (auto e : v)
        if (!in_range(double(e))) return "element " + std::to_string(e) + " is out of range: " + rule_text();
      return "";
    }
    case ParamType::kDoubleList: {
      if (!std::holds_alternative<std::vector<double>>(value))
        return "expected a list of numbers, got '" + shown + "'";
      const auto& v = std::get<std::vector<double>>(value);
      if (list_size && v.size() != *list_size)
        return "expected " + std::to_string(*list_size) + " elements, got " + std::to_string(v.size());
      for (auto e : v)
        if (!in_range(e)) return "element " + format_number(e) + " is out of range: " + rule_text();
      return "";
    }
  }
  return "unknown parameter type";
}

namespace {
ParamSpec make_spec(std::string name, ParamType type, std::optional<ParamValue> default_value) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.default_value = std::move(default_value);
  return spec;
}
}  // namespace

ParamSpec& ParamSchema::push(ParamSpec spec) {
  if (find(spec.name) != nullptr)
    throw Error("parameter '" + spec.name + "' is declared twice in the schema");
  specs_.push_back(std::move(spec));
  return specs_.back();
}

ParamSpec& ParamSchema::add_bool(std::string name, bool d) {
  return push(make_spec(std::move(name), ParamType::kBool, ParamValue(d)));
}
ParamSpec& ParamSchema::add_int(std::string name, std::int64_t d) {
  return push(make_spec(std::move(name), ParamType::kInt, ParamValue(d)));
}
ParamSpec& ParamSchema::add_double(std::string name, double d) {
  return push(make_spec(std::move(name), ParamType::kDouble, ParamValue(d)));
}
ParamSpec& ParamSchema::add_string(std::string name, std::string d) {
  return push(make_spec(std::move(name), ParamType::kString, ParamValue(std::move(d))));
}
ParamSpec& ParamSchema::add_enum(std::string name, std::vector<std::string> choices, std::string d) {
  ParamSpec spec = make_spec(std::move(name), ParamType::kEnum, ParamValue(std::move(d)));
  spec.choices = std::move(choices);
  return push(std::move(spec));
}
ParamSpec& ParamSchema::add_path(std::string name) {
  ParamSpec spec = make_spec(std::move(name), ParamType::kPath, std::nullopt);
  spec.required = true;
  return push(std::move(spec));
}
ParamSpec& ParamSchema::add_int_list(std::string name, std::vector<std::int64_t> d) {
  return push(make_spec(std::move(name), ParamType::kIntList, ParamValue(std::move(d))));
}
ParamSpec& ParamSchema::add_double_list(std::string name, std::vector<double> d) {
  return push(make_spec(std::move(name), ParamType::kDoubleList, ParamValue(std::move(d))));
}
ParamSpec& ParamSchema::add(std::string name, ParamType type) {
  ParamSpec spec = make_spec(std::move(name), type, std::nullopt);
  spec.required = true;
  return push(std::move(spec));
}

const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

// ---- Params -----------------------------------------------------------------------------

const ParamValue& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw Error("parameter '" + name + "' is not set (and has no default)");
  return it->second;
}

namespace {
template <class T>
const T& typed(const ParamValue& v, const std::string& name, const char* what) {
  if (const T* p = std::get_if<T>(&v)) return *p;
  throw Error("parameter '" + name + "' is not " + what + " (it is '" + format_value(v) + "')");
}
}  // namespace

bool Params::get_bool(const std::string& n) const { return typed<bool>(at(n), n, "a bool"); }
std::int64_t Params::get_int(const std::string& n) const { return typed<std::int64_t>(at(n), n, "an int"); }
double Params::get_double(const std::string& n) const {
  const ParamValue& v = at(n);
  if (const auto* i = std::get_if<std::int64_t>(&v)) return double(*i);
  return typed<double>(v, n, "a number");
}
const std::string& Params::get_string(const std::string& n) const {
  return typed<std::string>(at(n), n, "a string");
}
std::filesystem::path Params::get_path(const std::string& n) const { return get_string(n); }
std::vector<std::int64_t> Params::get_int_list(const std::string& n) const {
  return typed<std::vector<std::int64_t>>(at(n), n, "an int list");
}
std::vector<double> Params::get_double_list(const std::string& n) const {
  const ParamValue& v = at(n);
  if (const auto* ints = std::get_if<std::vector<std::int64_t>>(&v))
    return std::vector<double>(ints->begin(), ints->end());
  return typed<std::vector<double>>(v, n, "a double list");
}

}  // namespace yolotag
