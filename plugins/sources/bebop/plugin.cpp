// The `bebop` source: the front camera of a Parrot Bebop2 over its Wi-Fi (ARSDK3), or of
// yolotag-bebop-sim on loopback. Live: it delivers the newest decoded frame, stamped with the
// drone's clock from the RTP timestamps.
#include <algorithm>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "command_link.hpp"
#include "link.hpp"
#include "vehicle_telemetry.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/source.hpp"

namespace {

using namespace yolotag;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

class BebopSource final : public Source {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_string("address", "192.168.42.1").describe(
        "the drone's IPv4 address (a Bebop2's own Wi-Fi: 192.168.42.1; yolotag-bebop-sim: 127.0.0.1)");
    s.add_int("discovery_port", 44444).range(1, 65535).describe("TCP port of the drone's discovery (JSON handshake)");
    s.add_int("d2c_port", 43210).range(1, 65535).describe("local UDP port the drone sends its ARNetworkAL frames to");
    s.add_int("stream_port", 55004).range(1, 65535).describe("local UDP port for the ARStream2 RTP video");
    s.add_int("control_port", 55005).range(1, 65535).describe(
        "local UDP port for RTCP: the drone's sender reports in, our receiver reports (RR + SDES) out");
    s.add_int("timeout_ms", 1500).range(100, 60000).describe(
        "no datagram from the drone for this long: link lost, reported, then reconnect with backoff");
    s.add_double("reconnect_timeout_s", 30.0).range(0.1, 86400).describe(
        "give up with an error after failing to (re)connect for this long");
    s.add_int("reorder_window", 64).range(1, 4096).describe("RTP packets held to put reordered packets back in order");
    s.add_bool("color", true).describe("BGR frames (true) or the decoded luma plane (false, no colour conversion)");
    s.add_double("fps", 30.0).range(1, 240).describe("the stream's frame rate, only to number frames (Bebop2: 30)");
    s.add("stats_path", ParamType::kPath).optional().describe(
        "write the link's counters and latencies as JSON here at the end of the run");
    return s;
  }

  void configure(const Params& p, const StageContext& ctx) override {
    ctx_ = ctx;
    bebop::LinkOptions o;
    o.address = p.get_string("address");
    o.discovery_port = static_cast<std::uint16_t>(p.get_int("discovery_port"));
    o.d2c_port = static_cast<std::uint16_t>(p.get_int("d2c_port"));
    o.stream_port = static_cast<std::uint16_t>(p.get_int("stream_port"));
    o.control_port = static_cast<std::uint16_t>(p.get_int("control_port"));
    o.timeout_ms = static_cast<int>(p.get_int("timeout_ms"));
    o.reconnect_timeout_s = p.get_double("reconnect_timeout_s");
    o.reorder_window = static_cast<std::size_t>(p.get_int("reorder_window"));
    o.color = p.get_bool("color");
    o.fps = p.get_double("fps");
    // Link events (connected, lost, reconnect failures) are the stage's warnings, at once:
    // a reconnect can keep next() busy for a long time.
    o.on_event = [this](const std::string& e) { ctx_.warn(e); };
    if (p.has("stats_path")) stats_path_ = p.get_path("stats_path").string();
    try {
      link_ = std::make_unique<bebop::BebopLink>(o);
    } catch (const std::exception& e) {
      throw ConfigError("d2c_port", e.what());  // a port in use, or a bad address
    }
    // The link as a controller sink steers the drone through (command_link.hpp): the one
    // connection a Bebop2 accepts is this source's.
    const std::string name = yolotag::vehicle::command_link_name(o.address);
    auto shared = ctx.shared->get_or_create<yolotag::vehicle::CommandLink>(
        name, [] { return std::make_unique<bebop::BebopCommandLink>(); });
    command_link_ = std::dynamic_pointer_cast<bebop::BebopCommandLink>(shared);
    if (!command_link_)
      throw ConfigError("address", "another stage already registered a vehicle link '" + name +
                                       "' that is not this source's: one link per drone");
    command_link_->attach(link_.get());
  }

  std::optional<Frame> next() override {
    std::optional<bebop::VideoFrame> v;
    try {
      v = link_->next_frame();
    } catch (const std::exception& e) {
      report_events();
      throw StageError(ctx_.stage, e.what());
    }
    report_events();
    if (!v) return std::nullopt;
    Frame f;
    f.seq = v->seq;
    f.t = v->t;
    f.image = std::move(v->image);
    f.received = v->last_packet;  // the runtime's latency counts from the last RTP packet
    // Telemetry once the drone has reported anything in this session.
    if (v->telemetry_received != std::chrono::steady_clock::time_point{})
      f.telemetry = bebop::to_vehicle_telemetry(v->telemetry, v->telemetry_received);
    f.link_losses = static_cast<std::uint32_t>(v->link_losses);
    return f;
  }

  bool is_live() const override { return true; }
  void interrupt() override {
    if (link_) link_->interrupt();
  }

  void close() override {
    if (!link_) return;
    // Whoever still holds the command link sends nothing more through this link.
    if (command_link_) command_link_->attach(nullptr);
    const bebop::LinkStats s = link_->stats();
    std::ostringstream j;
    j << "{\"connects\": " << s.connects << ", \"link_losses\": " << s.link_losses
      << ", \"discovery_failures\": " << s.discovery_failures << ", \"frames_decoded\": " << s.frames_decoded
      << ", \"decode_failures\": " << s.decode_failures << ", \"rtp_packets\": " << s.rtp.packets
      << ", \"rtp_lost_packets\": " << s.rtp.lost_packets << ", \"rtp_reordered\": " << s.rtp.reordered
      << ", \"rtp_duplicates\": " << s.rtp.duplicates << ", \"rtp_dropped_units\": " << s.rtp.dropped_units
      << ", \"rtp_malformed\": " << s.rtp.malformed << ", \"events\": " << s.events << ", \"navdata\": " << s.navdata
      << ", \"acks_sent\": " << s.acks_sent << ", \"commands_sent\": " << s.commands_sent
      << ", \"pcmd_sent\": " << (command_link_ ? command_link_->pcmd_sent() : 0)
      << ", \"command_retries\": " << s.command_retries << ", \"commands_unacked\": " << s.commands_unacked
      << ", \"video_reenables\": " << s.video_reenables
      << ", \"rtcp_sender_reports\": " << s.rtcp_sender_reports
      << ", \"rtcp_receiver_reports\": " << s.rtcp_receiver_reports << ", \"rtcp_malformed\": " << s.rtcp_malformed
      << ", \"rtcp_reported_lost\": " << s.rtcp_reported_lost << ", \"rtcp_reported_jitter\": " << s.rtcp_reported_jitter
      << ", \"pings_answered\": " << s.pings_answered << ", \"pongs\": " << s.pongs
      << ", \"decode_ms_median\": " << percentile(s.decode_ms, 0.5)
      << ", \"decode_ms_p95\": " << percentile(s.decode_ms, 0.95)
      << ", \"packet_to_frame_ms_median\": " << percentile(s.packet_to_frame_ms, 0.5)
      << ", \"packet_to_frame_ms_p95\": " << percentile(s.packet_to_frame_ms, 0.95);
    const auto& t = link_->telemetry();
    if (t.battery_percent) j << ", \"battery_percent\": " << *t.battery_percent;
    if (t.flying_state) j << ", \"flying_state\": \"" << bebop::proto::to_string(*t.flying_state) << "\"";
    j << "}";
    ctx_.warn("bebop link: " + j.str());
    if (!stats_path_.empty()) {
      std::ofstream out(stats_path_);
      out << j.str() << "\n";
    }
    link_.reset();
  }

 private:
  void report_events() {
    // Until the runtime carries link state to the sinks, link events are the stage's warnings.
    for (const auto& e : link_->take_events()) ctx_.warn(e);
  }
  StageContext ctx_;
  std::unique_ptr<bebop::BebopLink> link_;
  std::shared_ptr<bebop::BebopCommandLink> command_link_;
  std::string stats_path_;
};

}  // namespace

YOLOTAG_PLUGIN(BebopSource, "bebop", yolotag::PluginKind::kSource, "0.1.0",
               "Parrot Bebop2 front camera over ARSDK3 (discovery, ARNetworkAL, ARStream2 RTP, H.264)",
               yolotag::kNeedsNothing)
