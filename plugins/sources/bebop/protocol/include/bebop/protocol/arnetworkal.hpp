#pragma once
// ARNetworkAL framing (libARNetworkAL's Wi-Fi network): every UDP datagram of the command
// channel holds one or more frames, each `u8 type, u8 buffer id, u8 seq, u32 size (LE, header
// included)` followed by size - 7 payload bytes.

#include <cstdint>
#include <string>
#include <vector>

#include "bebop/protocol/bytes.hpp"

namespace bebop::proto {

enum class FrameType : std::uint8_t {
  kAck = 1,             // payload: the acknowledged frame's seq (1 byte), on buffer id + 128
  kData = 2,            // best effort
  kDataLowLatency = 3,  // best effort, sent ahead of other data (ARStream v1 video)
  kDataWithAck = 4,     // the peer acknowledges; the sender retries until it does
};
const char* to_string(FrameType type);
bool is_valid_frame_type(std::uint8_t type);

// The buffers of a Bebop2 (ARController's device settings for ARDrone3).
namespace buffer {
constexpr std::uint8_t kPing = 0;             // either side: a ping (payload: a timespec)
constexpr std::uint8_t kPong = 1;             // the answer: the ping's payload echoed
constexpr std::uint8_t kC2dNonAck = 10;       // piloting (PCMD) and other best-effort commands
constexpr std::uint8_t kC2dAck = 11;          // commands with ack
constexpr std::uint8_t kC2dEmergency = 12;    // emergency, with ack
constexpr std::uint8_t kC2dVideoAck = 13;     // ARStream v1: the controller's fragment acks
constexpr std::uint8_t kD2cVideoData = 125;   // ARStream v1: video fragments
constexpr std::uint8_t kD2cEvents = 126;      // events and settings states, with ack
constexpr std::uint8_t kD2cNavdata = 127;     // navdata (attitude, speed, altitude), best effort
constexpr std::uint8_t kAckOffset = 128;      // the ack of buffer b travels on b + 128
}  // namespace buffer

constexpr std::size_t kFrameHeaderSize = 7;
// libARNetworkAL's Wi-Fi receive buffer; a datagram never exceeds it.
constexpr std::size_t kMaxDatagramSize = 65000;

struct NetFrame {
  FrameType type = FrameType::kData;
  std::uint8_t buffer_id = 0;
  std::uint8_t seq = 0;
  Bytes payload;
};

// Appends one encoded frame to `datagram` (frames are concatenated as they are).
void append_frame(const NetFrame& frame, Bytes* datagram);
Bytes encode_frame(const NetFrame& frame);
// The ack frame for a DATA_WITH_ACK frame received on `buffer_id` with `acked_seq`.
NetFrame make_ack(std::uint8_t buffer_id, std::uint8_t acked_seq, std::uint8_t ack_seq);

// All frames of one datagram. Parsing stops at the first frame that does not fit (size below
// the header or past the end); the frames before it are kept and `error` says what and where.
struct ParsedDatagram {
  std::vector<NetFrame> frames;
  std::string error;  // empty when the whole datagram parsed
};
ParsedDatagram parse_datagram(const std::uint8_t* data, std::size_t size);

// Per-buffer sequence numbers: a sender counts 0, 1, ... 255, 0; a receiver drops a DATA_WITH_ACK
// frame whose seq it has just seen (a retry whose ack was lost) but still acks it.
class SeqCounter {
 public:
  std::uint8_t next(std::uint8_t buffer_id) { return seq_[buffer_id]++; }

 private:
  std::uint8_t seq_[256] = {};
};
class DuplicateFilter {
 public:
  // True when (buffer, seq) repeats the last accepted frame of that buffer.
  bool is_duplicate(std::uint8_t buffer_id, std::uint8_t seq);

 private:
  int last_[256];
  bool init_ = false;
};

}  // namespace bebop::proto
