#pragma once
// The controller's side of a Bebop2 link: discovery over TCP, the ARNetworkAL session over UDP
// (acks both ways, ping/pong, retried acked commands), VideoEnable, ARStream2 RTP receive and
// H.264 decode, navdata, link-loss detection and reconnection with backoff.
//
// Single-threaded by design: next_frame() runs the whole link (both sockets) until a decoded
// frame is ready, so acks and pongs go out while a live source's next() is being called (the
// runtime calls it continuously; it never waits on downstream). interrupt(), send_command(),
// connected() and state() are the only calls safe from other threads (a controller's
// CommandLink, command_link.hpp, uses them).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "bebop/codec/h264.hpp"
#include "bebop/net/socket.hpp"
#include "bebop/protocol/arnetworkal.hpp"
#include "bebop/protocol/arstream1.hpp"
#include "bebop/protocol/commands.hpp"
#include "bebop/protocol/rtcp.hpp"
#include "bebop/protocol/rtp.hpp"

namespace bebop {

struct LinkOptions {
  std::string address = "192.168.42.1";  // the Bebop2's own Wi-Fi network
  std::uint16_t discovery_port = 44444;
  std::uint16_t d2c_port = 43210;
  std::uint16_t stream_port = 55004;
  std::uint16_t control_port = 55005;
  int timeout_ms = 1500;             // no datagram for this long: the link is lost
  double reconnect_timeout_s = 30;   // give up (error) after failing to reconnect this long
  std::size_t reorder_window = 64;   // RTP packets
  bool color = true;
  double fps = 30;                   // only to number frames from their RTP timestamps
  std::string controller_name = "yolotag";
  // Called at once with each link event (from the thread running next_frame()); without it
  // events queue for take_events().
  std::function<void(const std::string&)> on_event;
};

struct LinkStats {
  std::uint64_t connects = 0, link_losses = 0, discovery_failures = 0;
  std::uint64_t datagrams = 0, bad_datagrams = 0, events = 0, navdata = 0, acks_sent = 0;
  std::uint64_t commands_sent = 0, command_retries = 0, commands_unacked = 0;
  std::uint64_t video_reenables = 0;  // VideoEnable sent again: the drone answered, no video came
  std::uint64_t pings_answered = 0, pongs = 0;
  double last_rtt_ms = 0;
  std::uint64_t frames_decoded = 0, decode_failures = 0;
  // RTCP (ARStream2's control channel): sender reports received, receiver reports sent, and
  // the newest report block sent (what we told the drone we lost).
  std::uint64_t rtcp_sender_reports = 0, rtcp_receiver_reports = 0, rtcp_malformed = 0;
  std::int32_t rtcp_reported_lost = 0;
  std::uint32_t rtcp_reported_jitter = 0;
  proto::DepacketizerStats rtp;  // summed over sessions
  proto::Stream1Stats v1;        // ARStream v1 (current session)
  std::vector<double> decode_ms;        // per decoded frame
  std::vector<double> packet_to_frame_ms;  // last RTP packet of a frame -> frame returned
};

struct VideoFrame {
  std::uint64_t seq = 0;
  double t = 0;  // drone clock (RTP timestamp), seconds
  cv::Mat image;
  std::chrono::steady_clock::time_point last_packet;  // arrival of its last RTP packet
  proto::Telemetry telemetry;                          // the drone's latest navdata
  std::chrono::steady_clock::time_point telemetry_received{};  // arrival of its newest event (epoch: none yet)
  bool after_link_loss = false;                        // first frame since a reconnect
  std::uint64_t link_losses = 0;                       // link losses of this link before the frame
};

class BebopLink {
 public:
  explicit BebopLink(LinkOptions options);
  ~BebopLink();

  // Blocks until a new frame is decoded; reconnects by itself after a link loss. Returns
  // nullopt once interrupt() was called. Throws std::runtime_error when the drone stays
  // unreachable for reconnect_timeout_s, naming the address and what failed.
  std::optional<VideoFrame> next_frame();
  void interrupt();

  enum class Channel { kNonAck, kAck, kEmergency };  // buffers 10, 11 and 12
  // Thread safe: a command on buffer 10 (best effort, e.g. PCMD), 11 (acked and retried) or
  // 12 (emergency, acked and retried). Dropped while the link is down: false then.
  bool send_command(const proto::Bytes& command, bool with_ack);
  bool send_command(const proto::Bytes& command, Channel channel);
  bool connected() const { return connected_; }
  // Thread safe: what a controller needs of the drone's state, as last reported.
  struct State {
    bool connected = false;
    std::optional<proto::FlyingState> flying_state;
    std::optional<float> max_tilt_deg, max_vertical_speed_mps, max_rotation_speed_dps, max_altitude_m;
  };
  State state() const;
  LinkStats stats() const;  // a copy, RTP counters summed over sessions
  const proto::Telemetry& telemetry() const { return telemetry_; }
  // Human-readable link events (connected, lost, reconnect failures), oldest first; drained.
  std::vector<std::string> take_events();

 private:
  using Clock = std::chrono::steady_clock;
  struct Pending {
    proto::NetFrame frame;
    Clock::time_point next_try;
    int tries = 0;
  };
  bool connect_once(std::string* error);  // discovery + VideoEnable sent
  void lose_link(const std::string& why);
  bool reconnect();  // false when interrupted
  void handle_net(const std::vector<std::uint8_t>& d);
  void handle_rtp(const std::vector<std::uint8_t>& d, Clock::time_point arrival);
  void decode_units(std::vector<proto::AccessUnit>& units, Clock::time_point arrival);
  void handle_v1_fragment(const proto::NetFrame& f);
  void handle_rtcp(const std::vector<std::uint8_t>& d);
  void send_receiver_report();
  void send_frame(proto::NetFrame f);
  void service_timers();
  void event(const std::string& e);

  LinkOptions o_;
  net::Waker waker_;
  std::unique_ptr<net::UdpSocket> d2c_, video_, rtcp_;
  net::Endpoint c2d_;
  net::Endpoint drone_control_;  // the drone's RTCP port (port 0: none announced)
  proto::RtcpReceiverStats rtcp_stats_;
  std::uint32_t own_ssrc_ = 0;   // ours, in the receiver reports
  Clock::time_point last_rr_{};
  std::atomic<bool> connected_{false};
  bool just_reconnected_ = false;
  Clock::time_point last_rx_, last_video_rx_, last_ping_;
  Clock::time_point last_video_enable_;  // the newest VideoEnable sent (the stream watchdog)
  std::mutex send_mu_;  // seq counters, pending acks and the socket for send_command()
  proto::SeqCounter seq_;
  std::vector<Pending> pending_;
  proto::DuplicateFilter dup_;
  mutable std::mutex state_mu_;  // telemetry_ as other threads see it (state())
  proto::Telemetry telemetry_;  // reset at each (re)connect: reports of an earlier session are stale
  Clock::time_point telemetry_received_{};
  std::unique_ptr<proto::RtpDepacketizer> depack_;
  proto::DepacketizerStats rtp_before_;  // of earlier sessions
  std::unique_ptr<codec::H264Decoder> decoder_;
  bool stream_v1_ = false;  // the drone offered no ARStream2 ports: v1 on buffer 125
  std::unique_ptr<proto::Stream1Reassembler> v1_;
  std::int64_t v1_frames_ = -1;  // unwrapped frame number (they wrap at 65535)
  std::uint16_t v1_last_ = 0;
  bool have_ts0_ = false;
  std::int64_t ts_ext_ = 0;  // unwrapped RTP timestamp of the newest frame
  std::deque<VideoFrame> ready_;
  LinkStats stats_;
  std::mutex events_mu_;
  std::vector<std::string> events_;
};

}  // namespace bebop
