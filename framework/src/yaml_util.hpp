#pragma once
// Internal YAML helpers: locations for messages, typed scalar parsing, "did you mean".

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "yolotag/errors.hpp"
#include "yolotag/params.hpp"

namespace yolotag::detail {

// "file:line:column" (1-based), or just "file" when the node has no mark.
std::string location(const std::string& file, const YAML::Node& node);
std::string location(const std::string& file, const YAML::Mark& mark);

// Parses a YAML document; a syntax error becomes a ConfigError at file:line:column.
YAML::Node load_yaml_file(const std::filesystem::path& file);
YAML::Node load_yaml_text(const std::string& text, const std::string& display_name);

// Converts a node to a value of the given type; on failure returns nullopt and sets *error.
std::optional<ParamValue> parse_value(const YAML::Node& node, ParamType type, std::string* error);

// The closest candidate within a small edit distance, or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);
std::string suggestion_suffix(const std::string& word, const std::vector<std::string>& candidates);

std::string describe_node(const YAML::Node& node);  // the value as written, for messages

// Reads key from a map node as T, recording an issue (with location) when absent or wrong.
template <class T>
std::optional<T> read_key(const YAML::Node& map, const std::string& key, const std::string& file,
                          const std::string& key_prefix, std::vector<ConfigIssue>* issues,
                          bool required = true) {
  const YAML::Node node = map[key];
  const std::string path = key_prefix.empty() ? key : key_prefix + "." + key;
  if (!node) {
    if (required) issues->push_back({location(file, map), path, "missing required key '" + key + "'"});
    return std::nullopt;
  }
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    issues->push_back({location(file, node), path, "cannot read '" + describe_node(node) + "'"});
    return std::nullopt;
  }
}

}  // namespace yolotag::detail
