#pragma once
// JSON through one well-kept library (nlohmann-json, Debian's nlohmann-json3-dev) instead of
// hand-written writers: strings are escaped and numbers printed round-trip by it.
// Non-finite numbers (NaN for "no samples") become null, as JSON has no NaN.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace yolotag::common {

using Json = nlohmann::ordered_json;  // keys in insertion order: files diff well

// The text of `value`: `indent` spaces a level, or one line for indent <= 0. Bytes that are
// not UTF-8 (a tool's output quoted in an error) are replaced rather than thrown on.
std::string dump_json(const Json& value, int indent = 2);

// A number, or null when it is NaN or infinite.
Json number_or_null(double v);

// Writes `value` with two-space indentation and a final newline; throws std::runtime_error
// naming the file when it cannot be written.
void write_json_file(const std::filesystem::path& path, const Json& value);

}  // namespace yolotag::common
