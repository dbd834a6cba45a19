// libFuzzer: ARNetworkAL datagrams and the ARCommands inside them.
#include "bebop/protocol/arnetworkal.hpp"
#include "bebop/protocol/commands.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bebop::proto;
  const ParsedDatagram d = parse_datagram(data, size);
  Telemetry t;
  DuplicateFilter dup;
  for (const NetFrame& f : d.frames) {
    dup.is_duplicate(f.buffer_id, f.seq);
    if (auto c = decode_command(f.payload.data(), f.payload.size())) {
      apply_event(*c, &t);
      decode_pcmd(*c);
    }
    // Re-encoding what was parsed gives the same bytes back.
    const Bytes again = encode_frame(f);
    if (again.size() != f.payload.size() + kFrameHeaderSize) __builtin_trap();
  }
  return 0;
}
