// libFuzzer: the ARStream2 RTP depacketiser. The input is a sequence of packets, each
// prefixed by a 2-byte big-endian length (a packet capture without the UDP headers).
#include "bebop/protocol/rtp.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bebop::proto;
  RtpDepacketizer dp(8);
  std::vector<AccessUnit> out;
  std::size_t pos = 0;
  while (pos + 2 <= size) {
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(data[pos] << 8 | data[pos + 1]), size - pos - 2);
    dp.push(data + pos + 2, n, &out);
    pos += 2 + n;
    if (out.size() > 64) out.clear();  // bounded, like the source's keep-newest queue
  }
  dp.flush(&out);
  for (const AccessUnit& u : out) split_annexb(u.annexb.data(), u.annexb.size());
  split_annexb(data, size);
  return 0;
}
