#pragma once
// The drone's side of the ARSDK3 link, as a Bebop2 speaks it: discovery on TCP, ARNetworkAL
// on UDP (acks, pings, retries of its own acked events), commands on buffers 10, 11 and 12,
// events and navdata back, and video out as ARStream2 RTP (or ARStream v1 fragments when the
// client's discovery message offers no RTP ports). Everything it sends goes through a delay
// line that adds the configured latency, jitter and loss. Only the discovery peer is ever
// sent to.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <queue>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bebop/net/socket.hpp"
#include "bebop/protocol/arnetworkal.hpp"
#include "bebop/protocol/arstream1.hpp"
#include "bebop/protocol/commands.hpp"
#include "bebop/protocol/rtcp.hpp"
#include "bebop/protocol/rtp.hpp"

namespace bebop::sim {

struct LinkOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t discovery_port = 44444;
  std::uint16_t c2d_port = 54321;
  std::uint16_t stream_port = 5004;   // our RTP source port, announced in the reply
  std::uint16_t control_port = 5005;  // RTCP: sender reports out, receiver reports in
  bool arstream2 = true;              // false: announce no RTP ports (v1 only)
  std::size_t max_packet_size = 1500;
  double video_latency_ms = 0;
  double jitter_ms = 0;
  double loss_pct = 0;                // of every datagram the drone sends
  std::uint64_t seed = 0;
  double client_timeout_s = 5.0;      // no datagram from the controller: the session ends
};

// What the flight loop learns from the controller, drained once per physics step.
struct ControlInbox {
  std::optional<proto::Pcmd> pcmd;
  std::chrono::steady_clock::time_point pcmd_time{};
  bool take_off = false, land = false, emergency = false, flat_trim = false;
  std::optional<float> max_tilt, max_vertical_speed, max_rotation_speed, max_altitude;
};

struct LinkCounters {
  std::atomic<std::uint64_t> sessions{0}, datagrams_in{0}, commands{0}, acks_sent{0}, retries{0}, sent{0}, dropped{0},
      video_frames{0}, v1_acks{0}, rtcp_sender_reports{0}, rtcp_receiver_reports{0}, cut_dropped{0};
  // From the controller's newest receiver report (RTCP): what it says it lost.
  std::atomic<std::int64_t> rtcp_reported_lost{0};
  std::atomic<std::uint32_t> rtcp_reported_jitter{0};
};

class DroneLink {
 public:
  explicit DroneLink(const LinkOptions& options);  // binds; throws std::runtime_error
  ~DroneLink();
  void start();
  void stop();

  // The flight loop's side.
  ControlInbox take_inbox();
  bool video_enabled() const { return video_enabled_; }
  bool connected() const;
  // The radio dies for good (a test of the link-loss failsafe): nothing is received or sent
  // from now on and discovery is not answered, while the flight model flies on.
  void cut();
  bool is_cut() const { return cut_; }
  // Sends one encoded access unit (Annex B) captured at drone time t (s): RTP or v1.
  void send_video(const std::vector<std::uint8_t>& annexb, double t, bool idr);
  void send_navdata(const proto::Bytes& command);  // buffer 127, best effort
  void send_event(const proto::Bytes& command);    // buffer 126, with ack and retries
  const LinkCounters& counters() const { return counters_; }
  // Called with every new session (after discovery), so the flight loop can send the states.
  void on_session(std::function<void()> fn) { on_session_ = std::move(fn); }

 private:
  struct Outgoing {
    std::chrono::steady_clock::time_point due;
    std::uint64_t order;
    bool rtp;
    net::Endpoint to;
    proto::Bytes data;
    bool operator>(const Outgoing& o) const { return due != o.due ? due > o.due : order > o.order; }
  };
  struct PendingAck {
    proto::NetFrame frame;
    std::chrono::steady_clock::time_point next_try;
    int tries = 0;
  };
  void discovery_loop();
  void receive_loop();
  void sender_loop();
  void handle_frame(const proto::NetFrame& f, const net::Endpoint& from);
  void handle_command(const proto::Command& c);
  void send_net(const proto::NetFrame& f, bool delayed);
  void enqueue(bool rtp, const net::Endpoint& to, proto::Bytes data, double extra_delay_ms);
  void retry_events();
  void service_rtcp();  // sender reports out, receiver reports in

  LinkOptions o_;
  std::unique_ptr<net::TcpListener> discovery_;
  std::unique_ptr<net::UdpSocket> c2d_, rtp_, rtcp_;
  net::Waker waker_;
  std::atomic<bool> running_{false};
  std::atomic<bool> cut_{false};
  std::vector<std::thread> threads_;
  std::function<void()> on_session_;

  mutable std::mutex mu_;  // session, inbox, sequence numbers, pending acks
  bool have_session_ = false;
  std::uint64_t session_id_ = 0;
  net::Endpoint client_d2c_, client_stream_, client_control_;  // control: port 0 when not offered
  bool client_rtp_ = false;
  std::chrono::steady_clock::time_point last_rx_{};
  ControlInbox inbox_;
  proto::SeqCounter seq_;
  proto::DuplicateFilter dup_;
  std::vector<PendingAck> pending_;
  std::unique_ptr<proto::RtpPacketizer> packetizer_;
  std::uint32_t rtp_ssrc_ = 0;
  std::uint32_t rtp_packets_ = 0, rtp_octets_ = 0;  // this session's, for the sender reports
  double last_video_t_ = 0;                          // drone time of the newest frame sent
  std::chrono::steady_clock::time_point last_video_wall_{}, last_sr_{};
  std::uint16_t v1_frame_number_ = 0;
  std::atomic<bool> video_enabled_{false};

  std::mutex out_mu_;
  std::condition_variable out_cv_;
  std::priority_queue<Outgoing, std::vector<Outgoing>, std::greater<Outgoing>> out_;
  std::uint64_t out_order_ = 0;
  std::mt19937_64 rng_;
  LinkCounters counters_;
};

}  // namespace bebop::sim
