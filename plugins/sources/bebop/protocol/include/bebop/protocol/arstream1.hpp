#pragma once
// ARStream v1 (libARStream, the Bebop's stream before ARStream2): each H.264 frame is cut into
// fragments sent as ARNetworkAL DATA_LOW_LATENCY frames on buffer 125. Fragment payload:
// `u16 frame number, u8 flags, u8 fragment index, u8 fragments per frame` (LE) then the data.
// Frame numbers count up from 1 and wrap; flags bit 0 ("flush frame") marks frames that start
// with SPS/PPS + IDR. The controller acknowledges on buffer 13 with `u16 frame number, u64
// high, u64 low`: the 128-bit mask of the fragments it holds (fragment i is bit i of low for
// i < 64, bit i - 64 of high otherwise).

#include <bitset>
#include <cstdint>
#include <optional>
#include <vector>

#include "bebop/protocol/bytes.hpp"

namespace bebop::proto {

constexpr std::size_t kStream1HeaderSize = 5;
constexpr std::size_t kStream1MaxFragments = 128;
constexpr std::size_t kStream1AckSize = 18;
constexpr std::size_t kStream1DefaultFragmentSize = 1000;
constexpr std::uint8_t kStream1FlushFrame = 0x01;

struct Stream1Fragment {
  std::uint16_t frame_number = 0;
  std::uint8_t flags = 0;
  std::uint8_t index = 0;
  std::uint8_t count = 0;
  Bytes data;
};
Bytes encode_fragment(const Stream1Fragment& f);
std::optional<Stream1Fragment> parse_fragment(const std::uint8_t* data, std::size_t size);
// One frame -> its fragments (at most 128 of at most fragment_size data bytes; a larger frame
// is refused with an empty result).
std::vector<Stream1Fragment> fragment_frame(const std::uint8_t* data, std::size_t size, std::uint16_t frame_number,
                                            bool flush_frame, std::size_t fragment_size = kStream1DefaultFragmentSize);

struct Stream1Ack {
  std::uint16_t frame_number = 0;
  std::bitset<128> received;
};
Bytes encode_ack(const Stream1Ack& a);
std::optional<Stream1Ack> parse_ack(const std::uint8_t* data, std::size_t size);

struct Stream1Stats {
  std::uint64_t fragments = 0, malformed = 0, frames = 0;
  std::uint64_t lost_frames = 0;     // frame numbers skipped or left incomplete
  std::uint64_t dropped_frames = 0;  // complete, but skipped while waiting for a flush frame
};

// Fragments -> frames. A frame is delivered once all its fragments are in; a frame left
// incomplete when a newer one starts is lost, and frames are then skipped until the next flush
// frame (the decoder needs its IDR). `ack()` gives the mask to send back for the current frame.
class Stream1Reassembler {
 public:
  struct Frame {
    std::uint16_t frame_number = 0;
    bool flush = false;
    Bytes data;
  };
  // Returns a completed frame, if this fragment completed one.
  std::optional<Frame> push(const Stream1Fragment& f);
  Stream1Ack ack() const;
  const Stream1Stats& stats() const { return stats_; }

 private:
  void start(const Stream1Fragment& f);
  Stream1Stats stats_;
  bool active_ = false, delivered_ = false, wait_flush_ = true;
  bool have_last_ = false;
  std::uint16_t last_number_ = 0;  // the newest frame number seen
  Stream1Fragment meta_;
  std::vector<Bytes> parts_;
  std::bitset<128> got_;
};

}  // namespace bebop::proto
