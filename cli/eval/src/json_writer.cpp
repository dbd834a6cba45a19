#include "yolotag_eval/json_writer.hpp"

#include <stdexcept>

namespace yolotag::eval {

// Only the innermost open container ever grows, so the pointers to the outer ones (whose
// storage holds the inner ones) stay valid.
JsonWriter& JsonWriter::put(common::Json v, bool open) {
  common::Json* slot = nullptr;
  if (open_.empty()) {
    root_ = std::move(v);
    slot = &root_;
  } else if (open_.back()->is_object()) {
    if (!have_key_) throw std::logic_error("JsonWriter: a value in an object needs a key first");
    have_key_ = false;
    slot = &((*open_.back())[key_] = std::move(v));
  } else {
    open_.back()->push_back(std::move(v));
    slot = &open_.back()->back();
  }
  if (open) open_.push_back(slot);
  return *this;
}

JsonWriter& JsonWriter::begin_object() { return put(common::Json::object(), true); }
JsonWriter& JsonWriter::begin_array() { return put(common::Json::array(), true); }

JsonWriter& JsonWriter::end_object() {
  if (open_.empty() || !open_.back()->is_object()) throw std::logic_error("JsonWriter: no object to close");
  open_.pop_back();
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  if (open_.empty() || !open_.back()->is_array()) throw std::logic_error("JsonWriter: no array to close");
  open_.pop_back();
  return *this;
}

JsonWriter& JsonWriter::key(const std::string& k) {
  if (open_.empty() || !open_.back()->is_object()) throw std::logic_error("JsonWriter: key outside an object");
  key_ = k;
  have_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(double v) { return put(common::number_or_null(v), false); }
JsonWriter& JsonWriter::value(long long v) { return put(common::Json(v), false); }
JsonWriter& JsonWriter::value(bool v) { return put(common::Json(v), false); }
JsonWriter& JsonWriter::value(const std::string& v) { return put(common::Json(v), false); }
JsonWriter& JsonWriter::null() { return put(common::Json(nullptr), false); }

JsonWriter& JsonWriter::raw(const std::string& json) { return put(common::Json::parse(json), false); }

JsonWriter& JsonWriter::field_numbers(const std::string& k, const std::vector<double>& v) {
  common::Json a = common::Json::array();
  for (double x : v) a.push_back(common::number_or_null(x));
  key(k);
  return put(std::move(a), false);
}

std::string JsonWriter::str() const {
  if (!open_.empty()) throw std::logic_error("JsonWriter: str() with a container still open");
  return common::dump_json(root_, indent_);
}

}  // namespace yolotag::eval
