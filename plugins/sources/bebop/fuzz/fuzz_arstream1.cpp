// libFuzzer: ARStream v1 fragment reassembly and its ack, from length-prefixed fragments.
#include "bebop/protocol/arstream1.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bebop::proto;
  Stream1Reassembler r;
  std::size_t pos = 0;
  while (pos + 2 <= size) {
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(data[pos] << 8 | data[pos + 1]), size - pos - 2);
    if (auto f = parse_fragment(data + pos + 2, n)) r.push(*f);
    parse_ack(data + pos + 2, n);
    pos += 2 + n;
  }
  const Bytes a = encode_ack(r.ack());
  if (!parse_ack(a.data(), a.size())) __builtin_trap();
  return 0;
}
