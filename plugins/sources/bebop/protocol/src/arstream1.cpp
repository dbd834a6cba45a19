#include "bebop/protocol/arstream1.hpp"

namespace bebop::proto {

Bytes encode_fragment(const Stream1Fragment& f) {
  Bytes out;
  ByteWriter w(&out);
  w.u16(f.frame_number);
  w.u8(f.flags);
  w.u8(f.index);
  w.u8(f.count);
  w.raw(f.data.data(), f.data.size());
  return out;
}

std::optional<Stream1Fragment> parse_fragment(const std::uint8_t* data, std::size_t size) {
  if (size < kStream1HeaderSize) return std::nullopt;
  ByteReader r(data, size);
  Stream1Fragment f;
  f.frame_number = r.u16();
  f.flags = r.u8();
  f.index = r.u8();
  f.count = r.u8();
  if (f.count == 0 || f.count > kStream1MaxFragments || f.index >= f.count) return std::nullopt;
  f.data.assign(data + kStream1HeaderSize, data + size);
  return f;
}

std::vector<Stream1Fragment> fragment_frame(const std::uint8_t* data, std::size_t size, std::uint16_t number,
                                            bool flush, std::size_t fragment_size) {
  std::vector<Stream1Fragment> out;
  if (fragment_size == 0 || size == 0) return out;
  const std::size_t count = (size + fragment_size - 1) / fragment_size;
  if (count > kStream1MaxFragments) return out;
  for (std::size_t i = 0; i < count; ++i) {
    Stream1Fragment f;
    f.frame_number = number;
    f.flags = flush ? kStream1FlushFrame : 0;
    f.index = static_cast<std::uint8_t>(i);
    f.count = static_cast<std::uint8_t>(count);
    const std::size_t off = i * fragment_size;
    f.data.assign(data + off, data + std::min(size, off + fragment_size));
    out.push_back(std::move(f));
  }
  return out;
}

Bytes encode_ack(const Stream1Ack& a) {
  std::uint64_t hi = 0, lo = 0;
  for (int i = 0; i < 64; ++i) {
    if (a.received[i]) lo |= std::uint64_t{1} << i;
    if (a.received[i + 64]) hi |= std::uint64_t{1} << i;
  }
  Bytes out;
  ByteWriter w(&out);
  w.u16(a.frame_number);
  w.u64(hi);
  w.u64(lo);
  return out;
}

std::optional<Stream1Ack> parse_ack(const std::uint8_t* data, std::size_t size) {
  if (size != kStream1AckSize) return std::nullopt;
  ByteReader r(data, size);
  Stream1Ack a;
  a.frame_number = r.u16();
  const std::uint64_t hi = r.u64(), lo = r.u64();
  for (int i = 0; i < 64; ++i) {
    a.received[i] = (lo >> i) & 1;
    a.received[i + 64] = (hi >> i) & 1;
  }
  return a;
}

void Stream1Reassembler::start(const Stream1Fragment& f) {
  if (active_ && !delivered_) {  // the previous frame never completed
    ++stats_.lost_frames;
    wait_flush_ = true;
  }
  if (have_last_) {
    const std::uint16_t gap = static_cast<std::uint16_t>(f.frame_number - last_number_ - 1);
    if (gap > 0 && gap < 32768) {  // whole frames whose fragments all vanished
      stats_.lost_frames += gap;
      wait_flush_ = true;
    }
  }
  have_last_ = true;
  last_number_ = f.frame_number;
  active_ = true;
  delivered_ = false;
  meta_ = f;
  meta_.data.clear();
  parts_.assign(f.count, Bytes{});
  got_.reset();
}

std::optional<Stream1Reassembler::Frame> Stream1Reassembler::push(const Stream1Fragment& f) {
  if (f.count == 0 || f.count > kStream1MaxFragments || f.index >= f.count) {
    ++stats_.malformed;
    return std::nullopt;
  }
  ++stats_.fragments;
  if (!active_ || f.frame_number != meta_.frame_number) {
    // Older frame numbers (a retransmission of a frame we gave up on) are ignored.
    const std::uint16_t ahead = static_cast<std::uint16_t>(f.frame_number - meta_.frame_number);
    if (active_ && (ahead == 0 || ahead >= 32768)) return std::nullopt;
    start(f);
  }
  if (f.count != meta_.count) {
    ++stats_.malformed;
    return std::nullopt;
  }
  if (delivered_ || got_[f.index]) return std::nullopt;  // a retry of what we have
  got_[f.index] = true;
  parts_[f.index] = f.data;
  meta_.flags |= f.flags;
  if (got_.count() != meta_.count) return std::nullopt;
  delivered_ = true;
  Frame out;
  out.frame_number = meta_.frame_number;
  out.flush = meta_.flags & kStream1FlushFrame;
  for (const Bytes& p : parts_) out.data.insert(out.data.end(), p.begin(), p.end());
  parts_.clear();
  if (wait_flush_ && !out.flush) {
    ++stats_.dropped_frames;
    return std::nullopt;
  }
  wait_flush_ = false;
  ++stats_.frames;
  return out;
}

Stream1Ack Stream1Reassembler::ack() const {
  Stream1Ack a;
  a.frame_number = meta_.frame_number;
  a.received = got_;
  return a;
}

}  // namespace bebop::proto
