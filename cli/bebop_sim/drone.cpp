#include "drone.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "bebop/protocol/discovery.hpp"

namespace bebop::sim {
namespace {
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
constexpr auto kEventRetry = milliseconds(150);
constexpr int kEventTries = 5;
}  // namespace

DroneLink::DroneLink(const LinkOptions& options) : o_(options), rng_(options.seed ^ 0xb3b0b2ULL) {
  discovery_ = std::make_unique<net::TcpListener>(o_.bind, o_.discovery_port);
  c2d_ = std::make_unique<net::UdpSocket>(o_.bind, o_.c2d_port);
  rtp_ = std::make_unique<net::UdpSocket>(o_.bind, o_.stream_port);
  if (o_.arstream2) rtcp_ = std::make_unique<net::UdpSocket>(o_.bind, o_.control_port);
}

DroneLink::~DroneLink() { stop(); }

void DroneLink::start() {
  running_ = true;
  threads_.emplace_back([this] { discovery_loop(); });
  threads_.emplace_back([this] { receive_loop(); });
  threads_.emplace_back([this] { sender_loop(); });
}

void DroneLink::stop() {
  if (!running_.exchange(false)) return;
  waker_.wake();
  out_cv_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

bool DroneLink::connected() const {
  std::lock_guard<std::mutex> l(mu_);
  return have_session_;
}

void DroneLink::cut() {
  cut_ = true;  // seen by the loops within one wait (200 ms at most)
}

ControlInbox DroneLink::take_inbox() {
  std::lock_guard<std::mutex> l(mu_);
  ControlInbox in = inbox_;
  inbox_.take_off = inbox_.land = inbox_.emergency = inbox_.flat_trim = false;
  inbox_.max_tilt.reset();
  inbox_.max_vertical_speed.reset();
  inbox_.max_rotation_speed.reset();
  inbox_.max_altitude.reset();
  return in;
}

void DroneLink::discovery_loop() {
  while (running_) {
    if (cut_) {  // no radio: a controller's discovery finds nobody (its connect times out)
      std::this_thread::sleep_for(milliseconds(50));
      continue;
    }
    auto conn = discovery_->accept(milliseconds(200), &waker_);
    if (!conn) continue;
    std::string buf;
    std::size_t len = 0;
    const auto deadline = Clock::now() + milliseconds(2000);
    while (running_ && Clock::now() < deadline && (len = proto::discovery_message_length(buf)) == 0) {
      if (conn->receive_some(&buf, milliseconds(100), &waker_) == 0) break;  // peer closed
      if (buf.size() > proto::kDiscoveryMaxMessage) break;
    }
    if (len == 0) len = buf.size();  // closed without NUL or brace: try what came
    std::string error;
    const auto req = proto::parse_request(buf.substr(0, len), &error);
    if (!req) {
      std::cerr << "yolotag-bebop-sim: discovery from " << conn->peer().to_string() << " refused: " << error << "\n";
      proto::DiscoveryReply refuse;
      refuse.status = -1;
      const std::string text = proto::encode_reply(refuse) + '\0';
      conn->send_all(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), milliseconds(500), &waker_);
      continue;
    }
    const net::Endpoint peer = conn->peer();
    proto::DiscoveryReply reply;
    reply.c2d_port = c2d_->local_port();
    reply.max_packet_size = static_cast<int>(o_.max_packet_size);
    const bool rtp = o_.arstream2 && req->stream_port.has_value();
    if (o_.arstream2) {
      reply.stream_port = o_.stream_port;
      reply.control_port = o_.control_port;
    }
    {
      std::lock_guard<std::mutex> l(mu_);
      have_session_ = true;
      ++session_id_;
      client_d2c_ = net::Endpoint{peer.address, static_cast<std::uint16_t>(req->d2c_port)};
      client_rtp_ = rtp;
      client_stream_ = net::Endpoint{peer.address, static_cast<std::uint16_t>(rtp ? *req->stream_port : 0)};
      client_control_ =
          net::Endpoint{peer.address, static_cast<std::uint16_t>(rtp && req->control_port ? *req->control_port : 0)};
      last_rx_ = Clock::now();
      seq_ = proto::SeqCounter{};
      dup_ = proto::DuplicateFilter{};
      pending_.clear();
      rtp_ssrc_ = static_cast<std::uint32_t>(rng_());
      packetizer_ = std::make_unique<proto::RtpPacketizer>(rtp_ssrc_, o_.max_packet_size, static_cast<std::uint16_t>(rng_()));
      rtp_packets_ = rtp_octets_ = 0;
      last_video_wall_ = Clock::time_point{};
      v1_frame_number_ = 0;
      video_enabled_ = false;
    }
    const std::string text = proto::encode_reply(reply) + '\0';
    conn->send_all(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), milliseconds(500), &waker_);
    ++counters_.sessions;
    std::cerr << "yolotag-bebop-sim: controller \"" << req->controller_name << "\" at " << peer.address
              << " (d2c " << req->d2c_port << (req->d2c_port_as_string ? ", sent as a string" : "") << "), video "
              << (rtp ? "ARStream2 RTP to port " + std::to_string(*req->stream_port) : std::string("ARStream v1"))
              << "\n";
    if (on_session_) on_session_();
  }
}

void DroneLink::receive_loop() {
  auto last_ping = Clock::now();
  while (running_) {
    net::Endpoint from;
    auto d = c2d_->receive(milliseconds(20), &waker_, &from);
    if (d && cut_) {
      ++counters_.cut_dropped;  // sent into a dead radio
      d.reset();
    }
    if (d) {
      ++counters_.datagrams_in;
      bool ours;
      {
        std::lock_guard<std::mutex> l(mu_);
        ours = have_session_ && from.address == client_d2c_.address;
        if (ours) last_rx_ = Clock::now();
      }
      if (ours) {
        const auto parsed = proto::parse_datagram(d->data(), d->size());
        for (const auto& f : parsed.frames) handle_frame(f, from);
      }
    }
    retry_events();
    service_rtcp();
    // Pings keep the link measured, as the drone's ARNetworkAL does; the session ends when
    // the controller goes quiet.
    const auto now = Clock::now();
    bool timed_out = false;
    {
      std::lock_guard<std::mutex> l(mu_);
      if (have_session_ && now - last_rx_ > std::chrono::duration<double>(o_.client_timeout_s)) {
        have_session_ = false;
        video_enabled_ = false;
        timed_out = true;
      }
    }
    if (timed_out) std::cerr << "yolotag-bebop-sim: controller silent for " << o_.client_timeout_s << " s, session ended\n";
    if (now - last_ping > milliseconds(500) && connected()) {
      last_ping = now;
      proto::NetFrame ping;
      ping.type = proto::FrameType::kData;
      ping.buffer_id = proto::buffer::kPing;
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
      proto::ByteWriter w(&ping.payload);  // struct timespec, as libARNetworkAL sends it
      w.u64(static_cast<std::uint64_t>(ns / 1000000000));
      w.u64(static_cast<std::uint64_t>(ns % 1000000000));
      send_net(ping, true);
    }
  }
}

void DroneLink::handle_frame(const proto::NetFrame& f, const net::Endpoint&) {
  using proto::FrameType;
  namespace b = proto::buffer;
  if (f.type == FrameType::kAck) {
    if (f.payload.empty()) return;
    const std::uint8_t acked_buffer = static_cast<std::uint8_t>(f.buffer_id - b::kAckOffset);
    std::lock_guard<std::mutex> l(mu_);
    pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                  [&](const PendingAck& p) {
                                    return p.frame.buffer_id == acked_buffer && p.frame.seq == f.payload[0];
                                  }),
                   pending_.end());
    return;
  }
  if (f.buffer_id == b::kPing) {  // the controller's ping: echo it on the pong buffer
    proto::NetFrame pong;
    pong.type = FrameType::kData;
    pong.buffer_id = b::kPong;
    pong.payload = f.payload;
    send_net(pong, true);
    return;
  }
  if (f.buffer_id == b::kPong) return;  // the answer to our ping
  if (f.buffer_id == b::kC2dVideoAck) {
    if (proto::parse_ack(f.payload.data(), f.payload.size())) ++counters_.v1_acks;
    return;
  }
  bool duplicate = false;
  if (f.type == FrameType::kDataWithAck) {
    proto::NetFrame ack;
    {
      std::lock_guard<std::mutex> l(mu_);
      ack = proto::make_ack(f.buffer_id, f.seq, seq_.next(static_cast<std::uint8_t>(f.buffer_id + b::kAckOffset)));
      duplicate = dup_.is_duplicate(f.buffer_id, f.seq);
    }
    send_net(ack, true);
    ++counters_.acks_sent;
  }
  if (duplicate) return;  // a retry whose ack we sent already
  if (f.buffer_id != b::kC2dNonAck && f.buffer_id != b::kC2dAck && f.buffer_id != b::kC2dEmergency) return;
  if (auto c = proto::decode_command(f.payload.data(), f.payload.size())) {
    ++counters_.commands;
    handle_command(*c);
  }
}

void DroneLink::handle_command(const proto::Command& c) {
  namespace cmd = proto::cmd;
  proto::ByteReader r(c.args.data(), c.args.size());
  std::lock_guard<std::mutex> l(mu_);
  if (c.id == cmd::kPcmd) {
    if (auto p = proto::decode_pcmd(c)) {
      inbox_.pcmd = *p;
      inbox_.pcmd_time = Clock::now();
    }
  } else if (c.id == cmd::kTakeOff) {
    inbox_.take_off = true;
  } else if (c.id == cmd::kLanding) {
    inbox_.land = true;
  } else if (c.id == cmd::kEmergency) {
    inbox_.emergency = true;
  } else if (c.id == cmd::kFlatTrim) {
    inbox_.flat_trim = true;
  } else if (c.id == cmd::kMaxTilt) {
    const float v = r.f32();
    if (r.ok()) inbox_.max_tilt = v;
  } else if (c.id == cmd::kMaxVerticalSpeed) {
    const float v = r.f32();
    if (r.ok()) inbox_.max_vertical_speed = v;
  } else if (c.id == cmd::kMaxRotationSpeed) {
    const float v = r.f32();
    if (r.ok()) inbox_.max_rotation_speed = v;
  } else if (c.id == cmd::kMaxAltitude) {
    const float v = r.f32();
    if (r.ok()) inbox_.max_altitude = v;
  } else if (c.id == cmd::kVideoEnable) {
    const std::uint8_t on = r.u8();
    if (r.ok()) {
      video_enabled_ = on != 0;
      // Answered like the drone: the state event, with ack (sent outside the lock below).
    }
  }
  if (c.id == cmd::kVideoEnable && r.ok()) {
    const proto::Bytes ev = proto::encode_enum_command(cmd::kVideoEnableChanged, video_enabled_ ? 0 : 1);
    proto::NetFrame f;
    f.type = proto::FrameType::kDataWithAck;
    f.buffer_id = proto::buffer::kD2cEvents;
    f.seq = seq_.next(f.buffer_id);
    f.payload = ev;
    pending_.push_back(PendingAck{f, Clock::now() + kEventRetry, 1});
    // Sending needs the lock released: queue it directly (enqueue takes only out_mu_).
    proto::Bytes d = proto::encode_frame(f);
    enqueue(false, client_d2c_, std::move(d), 0);
  }
}

void DroneLink::send_event(const proto::Bytes& command) {
  proto::NetFrame f;
  f.type = proto::FrameType::kDataWithAck;
  f.buffer_id = proto::buffer::kD2cEvents;
  f.payload = command;
  net::Endpoint to;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!have_session_) return;
    f.seq = seq_.next(f.buffer_id);
    pending_.push_back(PendingAck{f, Clock::now() + kEventRetry, 1});
    to = client_d2c_;
  }
  enqueue(false, to, proto::encode_frame(f), 0);
}

void DroneLink::send_navdata(const proto::Bytes& command) {
  proto::NetFrame f;
  f.type = proto::FrameType::kData;
  f.buffer_id = proto::buffer::kD2cNavdata;
  f.payload = command;
  send_net(f, true);
}

void DroneLink::retry_events() {
  std::vector<proto::Bytes> again;
  net::Endpoint to;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!have_session_) return;
    const auto now = Clock::now();
    to = client_d2c_;
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->next_try > now) {
        ++it;
        continue;
      }
      if (it->tries >= kEventTries) {  // the drone gives up on this event, like ARNetworkAL
        it = pending_.erase(it);
        continue;
      }
      ++it->tries;
      it->next_try = now + kEventRetry;
      again.push_back(proto::encode_frame(it->frame));
      ++it;
    }
  }
  for (auto& d : again) {
    ++counters_.retries;
    enqueue(false, to, std::move(d), 0);
  }
}

void DroneLink::send_net(const proto::NetFrame& f, bool) {
  net::Endpoint to;
  proto::NetFrame g = f;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!have_session_) return;
    to = client_d2c_;
    if (g.type != proto::FrameType::kAck) g.seq = seq_.next(g.buffer_id);
  }
  enqueue(false, to, proto::encode_frame(g), 0);
}

void DroneLink::send_video(const std::vector<std::uint8_t>& annexb, double t, bool idr) {
  if (!video_enabled_ || annexb.empty()) return;
  std::vector<proto::Bytes> packets;
  net::Endpoint to;
  bool rtp;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!have_session_) return;
    rtp = client_rtp_;
    if (rtp) {
      to = client_stream_;
      const auto ts = static_cast<std::uint32_t>(std::llround(t * proto::kRtpClockHz) & 0xffffffffLL);
      packets = packetizer_->packetize(annexb.data(), annexb.size(), ts);
      rtp_packets_ += static_cast<std::uint32_t>(packets.size());
      for (const auto& p : packets) rtp_octets_ += static_cast<std::uint32_t>(p.size() - proto::kRtpHeaderSize);
      last_video_t_ = t;
      last_video_wall_ = Clock::now();
    } else {
      to = client_d2c_;
      const std::uint16_t number = ++v1_frame_number_;  // starts at 1
      for (const auto& frag : proto::fragment_frame(annexb.data(), annexb.size(), number, idr)) {
        proto::NetFrame f;
        f.type = proto::FrameType::kDataLowLatency;
        f.buffer_id = proto::buffer::kD2cVideoData;
        f.seq = seq_.next(f.buffer_id);
        f.payload = proto::encode_fragment(frag);
        packets.push_back(proto::encode_frame(f));
      }
    }
  }
  ++counters_.video_frames;
  // One delay for the frame (a Wi-Fi burst), so its packets keep their order while frames
  // may overtake each other when the jitter exceeds the frame period.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double jitter;
  {
    std::lock_guard<std::mutex> l(out_mu_);
    jitter = o_.jitter_ms * u(rng_);
  }
  for (auto& p : packets) enqueue(rtp, to, std::move(p), o_.video_latency_ms + jitter);
}

void DroneLink::service_rtcp() {
  if (!rtcp_ || cut_) return;
  // Receiver reports from the controller (its RR + SDES compound packets).
  net::Endpoint from;
  while (auto d = rtcp_->receive(milliseconds(0), nullptr, &from)) {
    const proto::RtcpCompound c = proto::parse_rtcp(d->data(), d->size());
    for (const auto& rr : c.receiver_reports) {
      ++counters_.rtcp_receiver_reports;
      for (const auto& b : rr.blocks) {
        counters_.rtcp_reported_lost = b.cumulative_lost;
        counters_.rtcp_reported_jitter = b.jitter;
      }
    }
  }
  // A sender report every 100 ms (ARStream2's minimum RTCP interval) once video flows: the
  // drone clock (RTP timestamp) against its wall clock (NTP format), and what was sent.
  const auto now = Clock::now();
  proto::SenderReport sr;
  net::Endpoint to;
  {
    std::lock_guard<std::mutex> l(mu_);
    if (!have_session_ || !client_rtp_ || client_control_.port == 0 || last_video_wall_ == Clock::time_point{}) return;
    if (now - last_sr_ < milliseconds(100)) return;
    last_sr_ = now;
    to = client_control_;
    sr.ssrc = rtp_ssrc_;
    const double wall = std::chrono::duration<double>(now.time_since_epoch()).count();
    sr.ntp = (static_cast<std::uint64_t>(wall) << 32) |
             static_cast<std::uint64_t>((wall - std::floor(wall)) * 4294967296.0);
    const double t = last_video_t_ + std::chrono::duration<double>(now - last_video_wall_).count();
    sr.rtp_timestamp = static_cast<std::uint32_t>(std::llround(t * proto::kRtpClockHz) & 0xffffffffLL);
    sr.packet_count = rtp_packets_;
    sr.octet_count = rtp_octets_;
  }
  const proto::Bytes b = proto::encode_sender_report(sr);
  rtcp_->send_to(to, b.data(), b.size());  // to the discovery peer only (the network rule)
  ++counters_.rtcp_sender_reports;
}

void DroneLink::enqueue(bool rtp, const net::Endpoint& to, proto::Bytes data, double extra_delay_ms) {
  std::lock_guard<std::mutex> l(out_mu_);
  if (cut_) {
    ++counters_.cut_dropped;
    return;
  }
  std::uniform_real_distribution<double> u(0.0, 100.0);
  if (o_.loss_pct > 0 && u(rng_) < o_.loss_pct) {
    ++counters_.dropped;
    return;
  }
  const double delay_ms = extra_delay_ms;
  Outgoing item{Clock::now() + std::chrono::microseconds(static_cast<long>(delay_ms * 1000)), out_order_++, rtp, to,
                std::move(data)};
  out_.push(std::move(item));
  out_cv_.notify_one();
}

void DroneLink::sender_loop() {
  std::unique_lock<std::mutex> l(out_mu_);
  while (running_) {
    if (out_.empty()) {
      out_cv_.wait_for(l, milliseconds(50));
      continue;
    }
    const auto due = out_.top().due;
    if (due > Clock::now()) {
      out_cv_.wait_until(l, due);
      continue;
    }
    Outgoing item = out_.top();
    out_.pop();
    l.unlock();
    // The network rule: a datagram only ever goes to the discovery peer, which the loopback
    // bind guarantees is on this machine.
    (item.rtp ? rtp_ : c2d_)->send_to(item.to, item.data.data(), item.data.size());
    ++counters_.sent;
    l.lock();
  }
}

}  // namespace bebop::sim
