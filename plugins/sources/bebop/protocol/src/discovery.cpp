#include "bebop/protocol/discovery.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace bebop::proto {
namespace {

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : s_(s) {}

  std::optional<JsonObject> object(std::string* error) {
    JsonObject out;
    ws();
    if (!eat('{')) return fail("expected '{'", error);
    ws();
    if (eat('}')) return finish(std::move(out), error);
    while (true) {
      ws();
      std::string key;
      if (!string(&key)) return fail("expected a string key", error);
      ws();
      if (!eat(':')) return fail("expected ':' after key \"" + key + "\"", error);
      ws();
      JsonValue v;
      if (!value(&v, 1)) return fail("bad value for key \"" + key + "\"", error);
      out[key] = std::move(v);
      ws();
      if (eat(',')) continue;
      if (eat('}')) break;
      return fail("expected ',' or '}'", error);
    }
    return finish(std::move(out), error);
  }

 private:
  std::optional<JsonObject> finish(JsonObject o, std::string* error) {
    ws();
    if (pos_ != s_.size()) return fail("trailing characters after the object", error);
    return o;
  }
  std::optional<JsonObject> fail(const std::string& what, std::string* error) {
    if (error) *error = what + " at byte " + std::to_string(pos_);
    return std::nullopt;
  }
  void ws() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool literal(const char* word) {
    const std::string w(word);
    if (s_.compare(pos_, w.size(), w) != 0) return false;
    pos_ += w.size();
    return true;
  }
  static int hex(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  }
  bool string(std::string* out) {
    if (!eat('"')) return false;
    while (pos_ < s_.size()) {
      const char c = s_[pos_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c != '\\') {
        out->push_back(c);
        continue;
      }
      if (pos_ >= s_.size()) return false;
      const char e = s_[pos_++];
      switch (e) {
        case '"': case '\\': case '/': out->push_back(e); break;
        case 'b': out->push_back('\b'); break;
        case 'f': out->push_back('\f'); break;
        case 'n': out->push_back('\n'); break;
        case 'r': out->push_back('\r'); break;
        case 't': out->push_back('\t'); break;
        case 'u': {
          if (s_.size() - pos_ < 4) return false;
          int cp = 0;
          for (int i = 0; i < 4; ++i) {
            const int h = hex(s_[pos_++]);
            if (h < 0) return false;
            cp = cp * 16 + h;
          }
          // UTF-8 of the BMP code point (surrogates are kept as they are: names only).
          if (cp < 0x80) {
            out->push_back(static_cast<char>(cp));
          } else if (cp < 0x800) {
            out->push_back(static_cast<char>(0xc0 | (cp >> 6)));
            out->push_back(static_cast<char>(0x80 | (cp & 0x3f)));
          } else {
            out->push_back(static_cast<char>(0xe0 | (cp >> 12)));
            out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3f)));
            out->push_back(static_cast<char>(0x80 | (cp & 0x3f)));
          }
          break;
        }
        default: return false;
      }
    }
    return false;
  }
  bool number(JsonValue* v) {
    const std::size_t start = pos_;
    if (eat('-')) {}
    if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_]))) return false;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (eat('.')) {
      if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_]))) return false;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (!eat('+')) eat('-');
      if (pos_ >= s_.size() || !std::isdigit(static_cast<unsigned char>(s_[pos_]))) return false;
      while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    }
    v->kind = JsonValue::kNumber;
    v->text = s_.substr(start, pos_ - start);
    v->number = std::strtod(v->text.c_str(), nullptr);
    return true;
  }
  // Nested containers are skipped: the discovery messages are flat.
  bool skip_container(char open, int depth) {
    if (depth > 16) return false;
    const char close = open == '{' ? '}' : ']';
    ++pos_;
    ws();
    if (eat(close)) return true;
    while (true) {
      ws();
      if (open == '{') {
        std::string k;
        if (!string(&k)) return false;
        ws();
        if (!eat(':')) return false;
        ws();
      }
      JsonValue v;
      if (!value(&v, depth + 1)) return false;
      ws();
      if (eat(',')) continue;
      return eat(close);
    }
  }
  bool value(JsonValue* v, int depth) {
    if (pos_ >= s_.size()) return false;
    const char c = s_[pos_];
    if (c == '"') {
      v->kind = JsonValue::kString;
      return string(&v->text);
    }
    if (c == '{' || c == '[') {
      v->kind = JsonValue::kNull;
      v->text = "<nested>";
      return skip_container(c, depth);
    }
    if (literal("true")) {
      v->kind = JsonValue::kBool;
      v->text = "true";
      return true;
    }
    if (literal("false")) {
      v->kind = JsonValue::kBool;
      v->text = "false";
      return true;
    }
    if (literal("null")) {
      v->kind = JsonValue::kNull;
      v->text = "null";
      return true;
    }
    return number(v);
  }
  const std::string& s_;
  std::size_t pos_ = 0;
};

// A port or count: a JSON integer, or a string holding one (some clients quote numbers).
std::optional<int> get_int(const JsonObject& o, const std::string& key, bool* was_string = nullptr) {
  auto it = o.find(key);
  if (it == o.end()) return std::nullopt;
  const JsonValue& v = it->second;
  double d;
  if (v.kind == JsonValue::kNumber) {
    d = v.number;
  } else if (v.kind == JsonValue::kString && !v.text.empty()) {
    char* end = nullptr;
    d = std::strtod(v.text.c_str(), &end);
    if (*end != '\0') return std::nullopt;
    if (was_string) *was_string = true;
  } else {
    return std::nullopt;
  }
  if (!(std::fabs(d) < 2147483647.0) || d != std::floor(d)) return std::nullopt;
  return static_cast<int>(d);
}

std::string get_string(const JsonObject& o, const std::string& key, const std::string& fallback) {
  auto it = o.find(key);
  return it != o.end() && it->second.kind == JsonValue::kString ? it->second.text : fallback;
}

std::string strip_nul(const std::string& text) {
  const std::size_t z = text.find('\0');
  return z == std::string::npos ? text : text.substr(0, z);
}

bool valid_port(int p) { return p > 0 && p < 65536; }

}  // namespace

std::optional<JsonObject> parse_json_object(const std::string& text, std::string* error) {
  if (text.size() > kDiscoveryMaxMessage) {
    if (error) *error = "message of " + std::to_string(text.size()) + " bytes exceeds " +
                        std::to_string(kDiscoveryMaxMessage);
    return std::nullopt;
  }
  return JsonParser(text).object(error);
}

std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out.push_back('\\');
      out.push_back(c);
    } else if (static_cast<unsigned char>(c) < 0x20) {
      static const char* digits = "0123456789abcdef";
      out += "\\u00";
      out.push_back(digits[(c >> 4) & 0xf]);
      out.push_back(digits[c & 0xf]);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::size_t discovery_message_length(const std::string& buf) {
  int depth = 0;
  bool in_string = false, escape = false, started = false;
  for (std::size_t i = 0; i < buf.size(); ++i) {
    const char c = buf[i];
    if (c == '\0') return i + 1;
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '{' || c == '[') { ++depth; started = true; }
    else if (c == '}' || c == ']') {
      if (--depth == 0 && started) {
        // A NUL may follow in the same read: take it too.
        return i + 1 < buf.size() && buf[i + 1] == '\0' ? i + 2 : i + 1;
      }
      if (depth < 0) return i + 1;  // garbage: let the parser report it
    }
  }
  return 0;
}

std::string encode_request(const DiscoveryRequest& r) {
  std::ostringstream o;
  o << "{\"d2c_port\": ";
  if (r.d2c_port_as_string) o << '"' << r.d2c_port << '"';
  else o << r.d2c_port;
  o << ", \"controller_type\": \"" << json_escape(r.controller_type) << "\", \"controller_name\": \""
    << json_escape(r.controller_name) << '"';
  if (r.stream_port) o << ", \"arstream2_client_stream_port\": " << *r.stream_port;
  if (r.control_port) o << ", \"arstream2_client_control_port\": " << *r.control_port;
  if (r.metadata_version) o << ", \"arstream2_supported_metadata_version\": " << *r.metadata_version;
  if (r.qos_mode) o << ", \"qos_mode\": " << *r.qos_mode;
  o << "}";
  return o.str();
}

std::optional<DiscoveryRequest> parse_request(const std::string& text, std::string* error) {
  auto obj = parse_json_object(strip_nul(text), error);
  if (!obj) return std::nullopt;
  DiscoveryRequest r;
  bool as_string = false;
  const auto d2c = get_int(*obj, "d2c_port", &as_string);
  if (!d2c || !valid_port(*d2c)) {
    if (error) *error = "d2c_port missing or not a port number (1..65535)";
    return std::nullopt;
  }
  r.d2c_port = *d2c;
  r.d2c_port_as_string = as_string;
  r.controller_type = get_string(*obj, "controller_type", "");
  r.controller_name = get_string(*obj, "controller_name", "");
  r.stream_port = get_int(*obj, "arstream2_client_stream_port");
  r.control_port = get_int(*obj, "arstream2_client_control_port");
  if ((r.stream_port && !valid_port(*r.stream_port)) || (r.control_port && !valid_port(*r.control_port))) {
    if (error) *error = "arstream2 client port out of range (1..65535)";
    return std::nullopt;
  }
  r.qos_mode = get_int(*obj, "qos_mode");
  r.metadata_version = get_int(*obj, "arstream2_supported_metadata_version");
  return r;
}

std::string encode_reply(const DiscoveryReply& r) {
  std::ostringstream o;
  o << "{\"status\": " << r.status << ", \"c2d_port\": " << r.c2d_port << ", \"qos_mode\": " << r.qos_mode;
  if (r.stream_port) o << ", \"arstream2_server_stream_port\": " << *r.stream_port;
  if (r.control_port) o << ", \"arstream2_server_control_port\": " << *r.control_port;
  if (r.stream_port) {
    o << ", \"arstream2_max_packet_size\": " << r.max_packet_size << ", \"arstream2_max_latency\": "
      << r.max_latency_ms << ", \"arstream2_max_network_latency\": " << r.max_network_latency_ms
      << ", \"arstream2_max_bitrate\": " << r.max_bitrate;
  }
  o << "}";
  return o.str();
}

std::optional<DiscoveryReply> parse_reply(const std::string& text, std::string* error) {
  auto obj = parse_json_object(strip_nul(text), error);
  if (!obj) return std::nullopt;
  DiscoveryReply r;
  const auto status = get_int(*obj, "status");
  if (!status) {
    if (error) *error = "reply has no integer \"status\"";
    return std::nullopt;
  }
  r.status = *status;
  const auto c2d = get_int(*obj, "c2d_port");
  if (r.status == 0 && (!c2d || !valid_port(*c2d))) {
    if (error) *error = "reply has status 0 but no valid c2d_port";
    return std::nullopt;
  }
  if (c2d) r.c2d_port = *c2d;
  r.stream_port = get_int(*obj, "arstream2_server_stream_port");
  r.control_port = get_int(*obj, "arstream2_server_control_port");
  if (r.stream_port && !valid_port(*r.stream_port)) r.stream_port.reset();
  if (r.control_port && !valid_port(*r.control_port)) r.control_port.reset();
  if (auto v = get_int(*obj, "arstream2_max_packet_size")) r.max_packet_size = *v;
  if (auto v = get_int(*obj, "qos_mode")) r.qos_mode = *v;
  if (auto v = get_int(*obj, "arstream2_max_bitrate")) r.max_bitrate = *v;
  if (auto v = get_int(*obj, "arstream2_max_latency")) r.max_latency_ms = *v;
  if (auto v = get_int(*obj, "arstream2_max_network_latency")) r.max_network_latency_ms = *v;
  return r;
}

}  // namespace bebop::proto
