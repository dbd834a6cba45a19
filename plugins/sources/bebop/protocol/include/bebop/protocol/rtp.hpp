#pragma once
// ARStream2 video: H.264 over RTP (RFC 3550 header, RFC 6184 payload): single NAL unit
// packets, STAP-A (type 24) aggregates and FU-A (type 28) fragments; payload type 96, 90 kHz
// clock, the marker bit on the last packet of an access unit (a frame).

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "bebop/protocol/bytes.hpp"

namespace bebop::proto {

constexpr std::size_t kRtpHeaderSize = 12;
constexpr std::uint8_t kRtpPayloadType = 96;
constexpr double kRtpClockHz = 90000.0;

struct RtpHeader {
  bool marker = false;
  std::uint8_t payload_type = kRtpPayloadType;
  std::uint16_t seq = 0;
  std::uint32_t timestamp = 0;
  std::uint32_t ssrc = 0;
};
// The RTP header and the offset of the payload (after CSRCs and any header extension);
// nullopt for anything that is not an RTP version-2 packet with a non-empty payload.
struct RtpPacketView {
  RtpHeader header;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
};
std::optional<RtpPacketView> parse_rtp(const std::uint8_t* data, std::size_t size);
void write_rtp_header(const RtpHeader& h, Bytes* out);

// Splits an Annex B byte stream (00 00 01 / 00 00 00 01 start codes) into NAL units (without
// start codes).
std::vector<std::pair<const std::uint8_t*, std::size_t>> split_annexb(const std::uint8_t* data, std::size_t size);

// Access unit -> RTP packets of at most max_packet_size bytes (header included). NAL units that
// fit are sent alone, or several small ones (SPS, PPS) together in a STAP-A; larger ones as FU-A.
class RtpPacketizer {
 public:
  RtpPacketizer(std::uint32_t ssrc, std::size_t max_packet_size = 1500, std::uint16_t first_seq = 0);
  // `annexb`: one access unit; `timestamp`: 90 kHz. Returns the datagrams in order.
  std::vector<Bytes> packetize(const std::uint8_t* annexb, std::size_t size, std::uint32_t timestamp);
  std::uint16_t next_seq() const { return seq_; }

 private:
  Bytes packet(std::uint32_t ts, bool marker) ;
  std::uint32_t ssrc_;
  std::size_t max_payload_;
  std::uint16_t seq_;
};

// RTP packets -> complete access units, as Annex B (start code before each NAL unit).
//  - Packets are put back in order within a window of `reorder_window` packets: a missing
//    sequence number is declared lost once that many later packets have arrived (or on flush()).
//  - A lost packet drops the access unit it belonged to (and the one in progress), and every
//    access unit after it until one holding an IDR slice: the decoder would show garbage.
//  - Duplicates and packets older than the window are discarded and counted.
struct AccessUnit {
  std::uint32_t rtp_timestamp = 0;
  Bytes annexb;
  bool has_idr = false;  // holds an IDR slice (NAL type 5)
  bool complete = true;  // ended by the marker bit (false: ended by the next timestamp)
};
struct DepacketizerStats {
  std::uint64_t packets = 0;        // accepted RTP packets
  std::uint64_t malformed = 0;      // not RTP, wrong payload type, bad NAL structure
  std::uint64_t lost_packets = 0;   // sequence numbers that never arrived
  std::uint64_t reordered = 0;      // arrived after a later sequence number
  std::uint64_t duplicates = 0;     // seen twice, or too late to use
  std::uint64_t access_units = 0;   // delivered
  std::uint64_t dropped_units = 0;  // incomplete, or skipped while waiting for an IDR
};

class RtpDepacketizer {
 public:
  explicit RtpDepacketizer(std::size_t reorder_window = 32);
  // Feeds one datagram; complete access units are appended to `out`.
  void push(const std::uint8_t* data, std::size_t size, std::vector<AccessUnit>* out);
  // Gives up on every gap now (e.g. no packet for a while): what is buffered is processed.
  void flush(std::vector<AccessUnit>* out);
  // After a reconnect: forget the stream (the next one may start at any sequence number).
  void reset();
  const DepacketizerStats& stats() const { return stats_; }
  bool waiting_for_idr() const { return wait_idr_; }

 private:
  struct Pending {
    Bytes data;
  };
  void process(const Bytes& packet, std::vector<AccessUnit>* out);
  void finish_unit(bool by_marker, std::vector<AccessUnit>* out);
  void mark_loss();
  void drain(std::vector<AccessUnit>* out);
  std::size_t window_;
  DepacketizerStats stats_;
  bool started_ = false;
  std::int64_t expected_ = 0;             // extended sequence number expected next
  std::map<std::int64_t, Bytes> pending_;  // out-of-order packets by extended seq
  // the access unit being assembled
  bool in_unit_ = false;
  std::uint32_t unit_ts_ = 0;
  AccessUnit unit_;
  bool unit_corrupt_ = false;
  bool in_fu_ = false;
  bool wait_idr_ = true;  // a decoder starts at an IDR
};

}  // namespace bebop::proto
