#include "bebop/protocol/arnetworkal.hpp"

#include <algorithm>

namespace bebop::proto {

const char* to_string(FrameType type) {
  switch (type) {
    case FrameType::kAck: return "ACK";
    case FrameType::kData: return "DATA";
    case FrameType::kDataLowLatency: return "DATA_LOW_LATENCY";
    case FrameType::kDataWithAck: return "DATA_WITH_ACK";
  }
  return "?";
}

bool is_valid_frame_type(std::uint8_t type) { return type >= 1 && type <= 4; }

void append_frame(const NetFrame& frame, Bytes* datagram) {
  ByteWriter w(datagram);
  w.u8(static_cast<std::uint8_t>(frame.type));
  w.u8(frame.buffer_id);
  w.u8(frame.seq);
  w.u32(static_cast<std::uint32_t>(kFrameHeaderSize + frame.payload.size()));
  w.raw(frame.payload.data(), frame.payload.size());
}

Bytes encode_frame(const NetFrame& frame) {
  Bytes out;
  out.reserve(kFrameHeaderSize + frame.payload.size());
  append_frame(frame, &out);
  return out;
}

NetFrame make_ack(std::uint8_t buffer_id, std::uint8_t acked_seq, std::uint8_t ack_seq) {
  NetFrame f;
  f.type = FrameType::kAck;
  f.buffer_id = static_cast<std::uint8_t>(buffer_id + buffer::kAckOffset);
  f.seq = ack_seq;
  f.payload = {acked_seq};
  return f;
}

ParsedDatagram parse_datagram(const std::uint8_t* data, std::size_t size) {
  ParsedDatagram out;
  std::size_t pos = 0;
  while (pos < size) {
    const std::size_t left = size - pos;
    if (left < kFrameHeaderSize) {
      out.error = std::to_string(left) + " trailing byte(s) at offset " + std::to_string(pos) +
                  ": too short for a 7-byte frame header";
      break;
    }
    ByteReader r(data + pos, left);
    const std::uint8_t type = r.u8();
    const std::uint8_t id = r.u8();
    const std::uint8_t seq = r.u8();
    const std::uint32_t frame_size = r.u32();
    if (!is_valid_frame_type(type)) {
      out.error = "frame at offset " + std::to_string(pos) + " has unknown type " + std::to_string(type);
      break;
    }
    if (frame_size < kFrameHeaderSize || frame_size > left) {
      out.error = "frame at offset " + std::to_string(pos) + " declares size " + std::to_string(frame_size) +
                  " but " + std::to_string(left) + " byte(s) remain (header is 7)";
      break;
    }
    NetFrame f;
    f.type = static_cast<FrameType>(type);
    f.buffer_id = id;
    f.seq = seq;
    f.payload.assign(data + pos + kFrameHeaderSize, data + pos + frame_size);
    out.frames.push_back(std::move(f));
    pos += frame_size;
  }
  return out;
}

bool DuplicateFilter::is_duplicate(std::uint8_t buffer_id, std::uint8_t seq) {
  if (!init_) {
    std::fill(std::begin(last_), std::end(last_), -1);
    init_ = true;
  }
  if (last_[buffer_id] == seq) return true;
  last_[buffer_id] = seq;
  return false;
}

}  // namespace bebop::proto
