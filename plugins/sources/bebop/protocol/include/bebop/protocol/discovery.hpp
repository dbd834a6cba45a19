#pragma once
// Discovery (libARDiscovery's Wi-Fi connection): over TCP to the drone's port 44444 the
// controller sends one JSON object, the drone answers with one; each is NUL-terminated by
// Parrot's SDK, though some clients omit the NUL. Both are flat objects of numbers and strings.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace bebop::proto {

constexpr std::size_t kDiscoveryMaxMessage = 4096;  // larger messages are refused

// A flat JSON object: numbers, strings, booleans and null (kept as text with their kind);
// nested objects and arrays are skipped (depth <= 16).
struct JsonValue {
  enum Kind { kNumber, kString, kBool, kNull } kind = kNull;
  std::string text;   // the decoded string, or the number / literal as written
  double number = 0;  // for kNumber
};
using JsonObject = std::map<std::string, JsonValue>;
// nullopt and `error` set (with the byte offset) when `text` is not one JSON object.
std::optional<JsonObject> parse_json_object(const std::string& text, std::string* error);
std::string json_escape(const std::string& s);

// Length of the first complete message in `buf` (through its NUL, or through the closing brace
// of the top-level object when there is no NUL), or 0 when more bytes are needed.
std::size_t discovery_message_length(const std::string& buf);

struct DiscoveryRequest {
  int d2c_port = 43210;
  bool d2c_port_as_string = false;  // some clients send "43210"
  std::string controller_type = "computer";
  std::string controller_name = "yolotag";
  std::optional<int> stream_port;   // arstream2_client_stream_port: offers ARStream2 (RTP)
  std::optional<int> control_port;  // arstream2_client_control_port (RTCP)
  std::optional<int> qos_mode;
  std::optional<int> metadata_version;  // arstream2_supported_metadata_version
};
std::string encode_request(const DiscoveryRequest& r);  // JSON text, no NUL
std::optional<DiscoveryRequest> parse_request(const std::string& text, std::string* error);

struct DiscoveryReply {
  int status = 0;  // 0 = accepted; non-zero: the drone refuses (e.g. another controller)
  int c2d_port = 54321;
  std::optional<int> stream_port;   // arstream2_server_stream_port; absent: ARStream v1
  std::optional<int> control_port;  // arstream2_server_control_port
  int max_packet_size = 1500;       // arstream2_max_packet_size
  int qos_mode = 0;
  int max_bitrate = 1500000;        // arstream2_max_bitrate
  int max_latency_ms = 0;           // arstream2_max_latency
  int max_network_latency_ms = 200; // arstream2_max_network_latency
};
std::string encode_reply(const DiscoveryReply& r);  // JSON text, no NUL
std::optional<DiscoveryReply> parse_reply(const std::string& text, std::string* error);

}  // namespace bebop::proto
