#include "bebop/protocol/rtp.hpp"

namespace bebop::proto {
namespace {
constexpr std::uint8_t kStartCode[4] = {0, 0, 0, 1};
constexpr int kNalStapA = 24;
constexpr int kNalFuA = 28;
constexpr int kNalIdr = 5;
// An 856x480 H.264 frame is tens of kB; bound what a broken stream can make us hold.
constexpr std::size_t kMaxUnitBytes = 4u << 20;
}  // namespace

std::optional<RtpPacketView> parse_rtp(const std::uint8_t* d, std::size_t n) {
  if (n < kRtpHeaderSize) return std::nullopt;
  if ((d[0] >> 6) != 2) return std::nullopt;
  const bool padding = d[0] & 0x20, extension = d[0] & 0x10;
  const std::size_t csrc = d[0] & 0x0f;
  RtpPacketView v;
  v.header.marker = d[1] & 0x80;
  v.header.payload_type = d[1] & 0x7f;
  v.header.seq = static_cast<std::uint16_t>(d[2] << 8 | d[3]);
  v.header.timestamp = static_cast<std::uint32_t>(d[4]) << 24 | d[5] << 16 | d[6] << 8 | d[7];
  v.header.ssrc = static_cast<std::uint32_t>(d[8]) << 24 | d[9] << 16 | d[10] << 8 | d[11];
  std::size_t off = kRtpHeaderSize + 4 * csrc;
  if (off > n) return std::nullopt;
  if (extension) {  // ARStream2 carries its metadata here; YoloTag does not use it
    if (n - off < 4) return std::nullopt;
    const std::size_t words = static_cast<std::size_t>(d[off + 2] << 8 | d[off + 3]);
    off += 4 + 4 * words;
    if (off > n) return std::nullopt;
  }
  std::size_t end = n;
  if (padding) {
    const std::size_t pad = d[n - 1];
    if (pad == 0 || pad > end - off) return std::nullopt;
    end -= pad;
  }
  if (end <= off) return std::nullopt;
  v.payload = d + off;
  v.payload_size = end - off;
  return v;
}

void write_rtp_header(const RtpHeader& h, Bytes* out) {
  out->push_back(0x80);
  out->push_back(static_cast<std::uint8_t>((h.marker ? 0x80 : 0) | (h.payload_type & 0x7f)));
  out->push_back(static_cast<std::uint8_t>(h.seq >> 8));
  out->push_back(static_cast<std::uint8_t>(h.seq));
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<std::uint8_t>(h.timestamp >> s));
  for (int s = 24; s >= 0; s -= 8) out->push_back(static_cast<std::uint8_t>(h.ssrc >> s));
}

std::vector<std::pair<const std::uint8_t*, std::size_t>> split_annexb(const std::uint8_t* d, std::size_t n) {
  std::vector<std::pair<const std::uint8_t*, std::size_t>> nals;
  std::size_t i = 0, start = std::string::npos;
  auto close = [&](std::size_t end) {
    if (start == std::string::npos) return;
    while (end > start && d[end - 1] == 0) --end;  // trailing zeros belong to the next start code
    if (end > start) nals.emplace_back(d + start, end - start);
  };
  while (i + 3 <= n) {
    if (d[i] == 0 && d[i + 1] == 0 && d[i + 2] == 1) {
      close(i);
      i += 3;
      start = i;
    } else {
      ++i;
    }
  }
  if (start != std::string::npos) close(n);
  return nals;
}

RtpPacketizer::RtpPacketizer(std::uint32_t ssrc, std::size_t max_packet_size, std::uint16_t first_seq)
    : ssrc_(ssrc), max_payload_(max_packet_size > kRtpHeaderSize + 3 ? max_packet_size - kRtpHeaderSize : 3),
      seq_(first_seq) {}

Bytes RtpPacketizer::packet(std::uint32_t ts, bool marker) {
  RtpHeader h;
  h.marker = marker;
  h.seq = seq_++;
  h.timestamp = ts;
  h.ssrc = ssrc_;
  Bytes p;
  p.reserve(kRtpHeaderSize + max_payload_);
  write_rtp_header(h, &p);
  return p;
}

std::vector<Bytes> RtpPacketizer::packetize(const std::uint8_t* annexb, std::size_t size, std::uint32_t ts) {
  const auto nals = split_annexb(annexb, size);
  std::vector<Bytes> out;
  std::size_t i = 0;
  while (i < nals.size()) {
    const bool last_nal = i + 1 == nals.size();
    const auto [p, n] = nals[i];
    if (n > max_payload_) {  // FU-A
      const std::uint8_t indicator = static_cast<std::uint8_t>((p[0] & 0xe0) | kNalFuA);
      const std::uint8_t type = p[0] & 0x1f;
      const std::size_t chunk = max_payload_ - 2;
      for (std::size_t off = 1; off < n; off += chunk) {
        const std::size_t len = std::min(chunk, n - off);
        const bool first = off == 1, end = off + len == n;
        Bytes pk = packet(ts, end && last_nal);
        pk.push_back(indicator);
        pk.push_back(static_cast<std::uint8_t>((first ? 0x80 : 0) | (end ? 0x40 : 0) | type));
        pk.insert(pk.end(), p + off, p + off + len);
        out.push_back(std::move(pk));
      }
      ++i;
      continue;
    }
    // How many of the following NAL units fit in one STAP-A with this one?
    std::size_t j = i, bytes = 1;
    while (j < nals.size() && nals[j].second <= max_payload_ && bytes + 2 + nals[j].second <= max_payload_) {
      bytes += 2 + nals[j].second;
      ++j;
    }
    if (j - i >= 2) {
      std::uint8_t nri = 0;
      for (std::size_t k = i; k < j; ++k) nri = std::max<std::uint8_t>(nri, nals[k].first[0] & 0x60);
      Bytes pk = packet(ts, j == nals.size());
      pk.push_back(static_cast<std::uint8_t>(nri | kNalStapA));
      for (std::size_t k = i; k < j; ++k) {
        pk.push_back(static_cast<std::uint8_t>(nals[k].second >> 8));
        pk.push_back(static_cast<std::uint8_t>(nals[k].second));
        pk.insert(pk.end(), nals[k].first, nals[k].first + nals[k].second);
      }
      out.push_back(std::move(pk));
      i = j;
    } else {
      Bytes pk = packet(ts, last_nal);
      pk.insert(pk.end(), p, p + n);
      out.push_back(std::move(pk));
      ++i;
    }
  }
  return out;
}

RtpDepacketizer::RtpDepacketizer(std::size_t reorder_window) : window_(reorder_window < 1 ? 1 : reorder_window) {}

void RtpDepacketizer::reset() {
  started_ = false;
  pending_.clear();
  in_unit_ = false;
  unit_ = AccessUnit{};
  unit_corrupt_ = false;
  in_fu_ = false;
  wait_idr_ = true;
}

void RtpDepacketizer::push(const std::uint8_t* data, std::size_t size, std::vector<AccessUnit>* out) {
  const auto v = parse_rtp(data, size);
  if (!v || v->header.payload_type != kRtpPayloadType) {
    ++stats_.malformed;
    return;
  }
  const std::uint16_t seq = v->header.seq;
  if (!started_) {
    started_ = true;
    expected_ = seq;
  }
  // Extend the 16-bit number to the one nearest the expected value.
  const std::int64_t base = expected_ & ~std::int64_t{0xffff};
  std::int64_t ext = base | seq;
  if (ext < expected_ - 32768) ext += 65536;
  else if (ext > expected_ + 32768) ext -= 65536;
  if (ext < expected_ || pending_.count(ext)) {
    ++stats_.duplicates;
    return;
  }
  ++stats_.packets;
  if (!pending_.empty() && ext < pending_.rbegin()->first) ++stats_.reordered;
  pending_.emplace(ext, Bytes(data, data + size));
  // A packet far ahead (a sender restart) is not a loss of 30000 packets: resynchronise.
  if (ext - expected_ > 4096) {
    mark_loss();
    expected_ = pending_.begin()->first;
  }
  drain(out);
  while (pending_.size() > window_) {
    stats_.lost_packets += static_cast<std::uint64_t>(pending_.begin()->first - expected_);
    mark_loss();
    expected_ = pending_.begin()->first;
    drain(out);
  }
}

void RtpDepacketizer::flush(std::vector<AccessUnit>* out) {
  while (!pending_.empty()) {
    if (pending_.begin()->first != expected_) {
      stats_.lost_packets += static_cast<std::uint64_t>(pending_.begin()->first - expected_);
      mark_loss();
      expected_ = pending_.begin()->first;
    }
    drain(out);
  }
}

void RtpDepacketizer::drain(std::vector<AccessUnit>* out) {
  while (!pending_.empty() && pending_.begin()->first == expected_) {
    Bytes p = std::move(pending_.begin()->second);
    pending_.erase(pending_.begin());
    ++expected_;
    process(p, out);
  }
}

void RtpDepacketizer::mark_loss() {
  // The unit in progress is dropped when it finishes; when none is, the lost packet may have
  // begun the next one. Either way the decoder's references are gone until an IDR.
  if (in_unit_) unit_corrupt_ = true;
  wait_idr_ = true;
  in_fu_ = false;
}

void RtpDepacketizer::finish_unit(bool by_marker, std::vector<AccessUnit>* out) {
  if (!in_unit_) return;
  in_unit_ = false;
  in_fu_ = false;
  unit_.complete = by_marker;
  if (unit_corrupt_ || unit_.annexb.empty()) {
    ++stats_.dropped_units;
    wait_idr_ = true;
  } else if (wait_idr_ && !unit_.has_idr) {
    ++stats_.dropped_units;
  } else {
    wait_idr_ = false;
    ++stats_.access_units;
    out->push_back(std::move(unit_));
  }
  unit_ = AccessUnit{};
  unit_corrupt_ = false;
}

void RtpDepacketizer::process(const Bytes& packet, std::vector<AccessUnit>* out) {
  const auto v = parse_rtp(packet.data(), packet.size());
  if (!v) return;  // checked in push()
  if (in_unit_ && v->header.timestamp != unit_ts_) finish_unit(false, out);  // marker lost
  if (!in_unit_) {
    in_unit_ = true;
    unit_ts_ = v->header.timestamp;
    unit_.rtp_timestamp = unit_ts_;
  }
  const std::uint8_t* p = v->payload;
  const std::size_t n = v->payload_size;
  const int type = p[0] & 0x1f;
  Bytes& au = unit_.annexb;
  auto add_nal = [&](const std::uint8_t* nal, std::size_t len) {
    au.insert(au.end(), kStartCode, kStartCode + 4);
    au.insert(au.end(), nal, nal + len);
    if ((nal[0] & 0x1f) == kNalIdr) unit_.has_idr = true;
  };
  if (au.size() + n > kMaxUnitBytes) {  // a marker and a new timestamp that never come
    unit_corrupt_ = true;
    ++stats_.malformed;
    au.clear();
  }
  if (type >= 1 && type <= 23) {
    if (in_fu_) unit_corrupt_ = true;  // a fragment's end never came
    in_fu_ = false;
    add_nal(p, n);
  } else if (type == kNalStapA) {
    if (in_fu_) unit_corrupt_ = true;
    in_fu_ = false;
    std::size_t off = 1;
    bool any = false;
    while (off + 2 <= n) {
      const std::size_t len = static_cast<std::size_t>(p[off] << 8 | p[off + 1]);
      off += 2;
      if (len == 0 || len > n - off) {
        ++stats_.malformed;
        unit_corrupt_ = true;
        break;
      }
      add_nal(p + off, len);
      any = true;
      off += len;
    }
    if (!any || off != n) {
      if (!unit_corrupt_) ++stats_.malformed;
      unit_corrupt_ = true;
    }
  } else if (type == kNalFuA) {
    if (n < 3) {
      ++stats_.malformed;
      unit_corrupt_ = true;
    } else {
      const bool start = p[1] & 0x80, end = p[1] & 0x40;
      if (start) {
        if (in_fu_) unit_corrupt_ = true;
        const std::uint8_t header = static_cast<std::uint8_t>((p[0] & 0xe0) | (p[1] & 0x1f));
        au.insert(au.end(), kStartCode, kStartCode + 4);
        au.push_back(header);
        if ((header & 0x1f) == kNalIdr) unit_.has_idr = true;
        in_fu_ = true;
      } else if (!in_fu_) {
        unit_corrupt_ = true;  // its start was lost or never sent
      }
      if (in_fu_) au.insert(au.end(), p + 2, p + n);
      if (end) in_fu_ = false;
    }
  } else {
    ++stats_.malformed;  // STAP-B, MTAP, FU-B: not sent by ARStream2
    unit_corrupt_ = true;
  }
  if (v->header.marker) finish_unit(true, out);
}

}  // namespace bebop::proto
