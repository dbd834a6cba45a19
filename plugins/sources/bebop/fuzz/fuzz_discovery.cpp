// libFuzzer: the discovery JSON, both directions, and message framing.
#include <string>

#include "bebop/protocol/discovery.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bebop::proto;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::size_t len = discovery_message_length(text);
  if (len > text.size()) __builtin_trap();
  std::string error;
  if (auto r = parse_request(text, &error)) {
    auto back = parse_request(encode_request(*r), &error);
    if (!back || back->d2c_port != r->d2c_port) __builtin_trap();
  }
  if (auto r = parse_reply(text, &error)) {
    auto back = parse_reply(encode_reply(*r), &error);
    if (!back || back->status != r->status) __builtin_trap();
  }
  return 0;
}
