// The controller link against yolotag-bebop-sim over 127.0.0.1: frames decode and match the
// sim's own render, loss and jitter are survived, a killed simulator is reported as link loss
// within timeout_ms and a new one is reconnected to, and interrupt() ends every wait within 1 s.
// Network rule: every address here is 127.0.0.1.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "bebop/codec/h264.hpp"
#include "bebop/net/socket.hpp"
#include "frame_generator.hpp"
#include "command_link.hpp"
#include "link.hpp"
#include "paths.hpp"
#include "sim_process.hpp"
#include "yolotag/pipeline_config.hpp"

using namespace bebop;
using Clock = std::chrono::steady_clock;
using testing_ns = int;

namespace {

struct Ports {
  int discovery, c2d, server_stream, d2c, stream;
};
Ports ports(int slot) {
  const int b = bebop::testing::port_base(slot);
  return Ports{b, b + 1, b + 2, b + 4, b + 5};  // b + 3: the simulator's RTCP (server_stream + 1)
}

std::vector<std::string> sim_args(const Ports& p, std::vector<std::string> extra) {
  std::vector<std::string> a = {"--bind", "127.0.0.1", "--discovery-port", std::to_string(p.discovery), "--c2d-port",
                                std::to_string(p.c2d), "--stream-port", std::to_string(p.server_stream)};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

LinkOptions link_options(const Ports& p) {
  LinkOptions o;
  o.address = "127.0.0.1";  // never the real drone's address in a test
  o.discovery_port = static_cast<std::uint16_t>(p.discovery);
  o.d2c_port = static_cast<std::uint16_t>(p.d2c);
  o.stream_port = static_cast<std::uint16_t>(p.stream);
  o.control_port = static_cast<std::uint16_t>(p.stream + 1);
  o.timeout_ms = 800;
  o.reconnect_timeout_s = 10;
  return o;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

TEST(BebopLoopback, FramesDecodeAndMatchTheSimsOwnRender) {
  const Ports p = ports(0);
  bebop::testing::SimProcess sim(sim_args(p, {"--fly", "spiral_eight", "--preset", "clean", "--duration-s", "20"}));
  BebopLink link(link_options(p));

  // The same frames, rendered here by the sim's own generator (clean preset, colour).
  const auto cam = yolotag::CameraModel::load_yaml(YOLOTAG_SOURCE_DIR "/pipelines/config/bebop2_camera.yaml");
  const auto map = yolotag::LandmarkMap::load_yaml(YOLOTAG_SOURCE_DIR "/pipelines/config/lab_wall_map.yaml");
  yolotag::CameraMount mount;
  mount.xyz = Eigen::Vector3d(0.09, 0, 0);
  yolotag::sim::SimSettings s;
  s.realism = yolotag::sim::make_preset("clean");
  s.color = true;
  s.duration_s = 20;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& l : map.landmarks()) c += l.world_from_marker.translation();
  s.flight.look_at = c / static_cast<double>(map.size());
  yolotag::sim::FrameGenerator gen(cam, map, mount.body_from_camera(),
                                   yolotag::sim::make_spiral_eight(yolotag::sim::EightShape{}, 0.4), s);

  std::vector<double> psnrs;
  double last_t = -1;
  const auto start = Clock::now();
  while (psnrs.size() < 40 && seconds_since(start) < 15) {
    auto f = link.next_frame();
    ASSERT_TRUE(f);
    ASSERT_EQ(f->image.cols, 856);
    ASSERT_EQ(f->image.rows, 480);
    ASSERT_EQ(f->image.type(), CV_8UC3);
    EXPECT_GT(f->t, last_t) << "timestamps from RTP must increase";
    last_t = f->t;
    const double k = f->t * 30.0;
    ASSERT_NEAR(k, std::round(k), 1e-3) << "frame time is not on the 30 fps grid: " << f->t;
    const yolotag::Frame ref = gen.frame(static_cast<std::size_t>(std::llround(k)));
    psnrs.push_back(codec::psnr(f->image, ref.image));
  }
  ASSERT_GE(psnrs.size(), 40u);
  std::sort(psnrs.begin(), psnrs.end());
  EXPECT_GE(psnrs.front(), 30.0) << "worst PSNR against the sim's render";
  std::cout << "PSNR min " << psnrs.front() << " median " << psnrs[psnrs.size() / 2] << " dB\n";
  const LinkStats st = link.stats();
  EXPECT_EQ(st.rtp.lost_packets, 0u);
  EXPECT_GT(st.navdata, 0u);
  EXPECT_GT(st.events, 0u);  // FlyingStateChanged, battery, VideoEnableChanged
  EXPECT_TRUE(link.telemetry().flying_state.has_value());
  EXPECT_TRUE(link.telemetry().battery_percent.has_value());
  EXPECT_TRUE(link.telemetry().video_enabled.value_or(false));
  // RTCP: the simulator's sender reports arrive, our receiver reports go out (nothing lost).
  EXPECT_GT(st.rtcp_sender_reports, 0u);
  EXPECT_GT(st.rtcp_receiver_reports, 0u);
  EXPECT_EQ(st.rtcp_malformed, 0u);
  EXPECT_EQ(st.rtcp_reported_lost, 0);
}

TEST(BebopLoopback, SurvivesLossAndJitterAndCountsLosses) {
  const Ports p = ports(1);
  // The Bebop2's own bitrate (1.5 Mbit/s); an IDR every half second.
  bebop::testing::SimProcess sim(sim_args(p, {"--fly", "spiral_eight", "--preset", "paper", "--loss-pct", "5",
                                              "--jitter-ms", "20", "--idr-interval", "15", "--bitrate-kbps", "1500",
                                              "--seed", "3"}));
  LinkOptions o = link_options(p);
  // This test is about packet loss, not link loss: a loaded machine can starve the simulator
  // for longer than the other tests' 800 ms.
  o.timeout_ms = 3000;
  BebopLink link(o);
  int frames = 0, recoveries = 0;
  double last_t = -1, max_gap = 0;
  const auto start = Clock::now();
  while (seconds_since(start) < 10) {
    auto f = link.next_frame();
    ASSERT_TRUE(f);
    if (last_t >= 0) {
      EXPECT_GT(f->t, last_t);
      max_gap = std::max(max_gap, f->t - last_t);
      if (f->t - last_t > 2.5 / 30.0) ++recoveries;  // frames were lost before this one
    }
    last_t = f->t;
    ++frames;
  }
  const LinkStats st = link.stats();
  std::cout << "frames " << frames << ", recoveries " << recoveries << ", lost packets " << st.rtp.lost_packets
            << " of " << st.rtp.packets + st.rtp.lost_packets << ", dropped units " << st.rtp.dropped_units
            << ", reordered " << st.rtp.reordered << ", largest gap " << max_gap << " s, decode failures "
            << st.decode_failures << ", command retries " << st.command_retries << "\n";
  EXPECT_GT(st.rtp.lost_packets, 0u) << "5 % loss must show up in the counters";
  EXPECT_GT(st.rtp.dropped_units, 0u);
  EXPECT_GE(recoveries, 2) << "the stream must come back at the IDRs after losses";
  EXPECT_GE(frames, 15);
  EXPECT_EQ(st.decode_failures, 0u) << "a broken access unit reached the decoder";
  EXPECT_EQ(st.link_losses, 0u);
  // The receiver reports tell the drone about the loss (RFC 3550's count: expected - received,
  // as of the newest report). A packet still missing at the report but inside the reorder window
  // is not yet lost for the depacketiser (it may arrive late), so the report may count up to a
  // window more than the depacketiser has (seen: 74 against 72 under load).
  EXPECT_GT(st.rtcp_receiver_reports, 0u);
  EXPECT_GT(st.rtcp_reported_lost, 0);
  EXPECT_LE(static_cast<std::uint64_t>(st.rtcp_reported_lost),
            st.rtp.lost_packets + st.rtp.duplicates + o.reorder_window);
}

TEST(BebopLoopback, KilledSimIsLinkLossWithinTimeoutThenReconnects) {
  const Ports p = ports(2);
  auto sim = std::make_unique<bebop::testing::SimProcess>(sim_args(p, {"--fly", "spiral_eight", "--preset", "clean"}));
  LinkOptions o = link_options(p);
  BebopLink link(o);
  // The link as a controller holds it (command_link.hpp): it must say when the drone is gone.
  BebopCommandLink commands;
  commands.attach(&link);
  for (int i = 0; i < 10; ++i) {
    auto f = link.next_frame();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->link_losses, 0u);
    EXPECT_FALSE(f->after_link_loss);
  }
  EXPECT_TRUE(commands.status().connected);
  EXPECT_TRUE(commands.status().flight_state.has_value());
  link.take_events();
  std::atomic<bool> stop{false};
  sim->stop(SIGKILL);
  const auto killed = Clock::now();
  // Pull until the loss is reported (next_frame keeps trying to reconnect meanwhile, so it is
  // run in a helper thread and the events are watched here).
  std::unique_ptr<bebop::testing::SimProcess> sim2;
  double lost_after = -1;
  std::optional<VideoFrame> first_after;
  std::thread puller([&] {
    while (!stop) {
      auto f = link.next_frame();
      if (!f) return;
      // A frame of the new session: the link counts the loss in it. (Not "after sim2 was
      // started": the new simulator's first frame may arrive before that flag is set, and it is
      // the one that carries after_link_loss.)
      if (f->link_losses >= 1) {
        first_after = std::move(f);
        return;
      }
    }
  });
  while (seconds_since(killed) < 5 && lost_after < 0) {
    for (const auto& e : link.take_events())
      if (e.find("link lost") != std::string::npos) lost_after = seconds_since(killed);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_GE(lost_after, 0) << "no link-loss event within 5 s of the kill";
  EXPECT_LE(lost_after, o.timeout_ms / 1000.0 + 0.2);
  std::cout << "link loss reported " << lost_after * 1000 << " ms after the kill (timeout_ms " << o.timeout_ms << ")\n";
  // During the loss the controller's view says so, and piloting sends nothing.
  EXPECT_FALSE(commands.status().connected);
  const std::uint64_t pcmd_before = commands.pcmd_sent();
  yolotag::vehicle::PilotInput hover;
  commands.pilot(hover);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(commands.pcmd_sent(), pcmd_before) << "PCMD sent while the link is down";
  sim2 = std::make_unique<bebop::testing::SimProcess>(sim_args(p, {"--fly", "spiral_eight", "--preset", "clean"}));
  const auto restarted = Clock::now();
  while (seconds_since(restarted) < 10 && link.stats().connects < 2)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  puller.join();  // returns on the first frame of the new session
  EXPECT_EQ(link.stats().connects, 2u);
  EXPECT_EQ(link.stats().link_losses, 1u);
  // Frames after the reconnect say so (the source copies the count into Frame::link_losses).
  ASSERT_TRUE(first_after);
  EXPECT_EQ(first_after->link_losses, 1u);
  EXPECT_TRUE(first_after->after_link_loss);
  EXPECT_TRUE(commands.status().connected);
  // After the reconnect the newest input goes out again at 40 Hz.
  const auto resumed = Clock::now();
  const std::uint64_t pcmd_then = commands.pcmd_sent();
  while (seconds_since(resumed) < 0.5) ASSERT_TRUE(link.next_frame());
  EXPECT_GE(commands.pcmd_sent() - pcmd_then, 10u);
  commands.on_run_ending();
  const std::uint64_t pcmd_at_end = commands.pcmd_sent();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(commands.pcmd_sent(), pcmd_at_end) << "nothing may be sent once the run ends";
  commands.attach(nullptr);
}

TEST(BebopLoopback, InterruptEndsDiscoveryStreamingAndReconnectWithinOneSecond) {
  const Ports p = ports(3);
  // 1. During discovery: a TCP server that accepts and never answers.
  {
    net::TcpListener silent("127.0.0.1", static_cast<std::uint16_t>(p.discovery));
    LinkOptions o = link_options(p);
    o.timeout_ms = 20000;
    BebopLink link(o);
    std::thread t([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      link.interrupt();
    });
    const auto t0 = Clock::now();
    EXPECT_FALSE(link.next_frame());
    EXPECT_LT(seconds_since(t0), 0.3 + 1.0);
    t.join();
  }
  // 2. While streaming.
  {
    bebop::testing::SimProcess sim(sim_args(p, {"--fly", "spiral_eight", "--preset", "clean"}));
    BebopLink link(link_options(p));
    ASSERT_TRUE(link.next_frame());
    std::atomic<bool> done{false};
    Clock::time_point asked;
    std::thread t([&] {
      while (!done) {
        if (!link.next_frame()) {
          done = true;
          return;
        }
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    asked = Clock::now();
    link.interrupt();
    t.join();
    EXPECT_LT(seconds_since(asked), 1.0);
  }
  // 3. With the simulator gone: reconnecting with backoff.
  {
    LinkOptions o = link_options(p);
    BebopLink link(o);
    std::thread t([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // in its backoff by then
      link.interrupt();
    });
    const auto t0 = Clock::now();
    EXPECT_FALSE(link.next_frame());
    EXPECT_LT(seconds_since(t0), 1.5 + 1.0);
    EXPECT_GT(link.stats().discovery_failures, 0u);
    t.join();
  }
}

TEST(BebopLoopback, CommandsModeTakesOffFliesByPcmdAndLands) {
  const Ports p = ports(4);
  bebop::testing::SimProcess sim(sim_args(p, {"--fly", "commands", "--preset", "clean"}));
  BebopLink link(link_options(p));
  ASSERT_TRUE(link.next_frame());
  auto pump_until = [&](auto pred, double seconds) {
    const auto t0 = Clock::now();
    while (seconds_since(t0) < seconds) {
      if (!link.next_frame()) return false;
      if (pred(link.telemetry())) return true;
    }
    return false;
  };
  using proto::FlyingState;
  EXPECT_TRUE(pump_until([](const proto::Telemetry& t) { return t.flying_state == FlyingState::kLanded; }, 3));
  link.send_command(proto::encode_command(proto::cmd::kTakeOff), true);
  EXPECT_TRUE(pump_until([](const proto::Telemetry& t) { return t.flying_state == FlyingState::kTakingOff; }, 3));
  ASSERT_TRUE(pump_until([](const proto::Telemetry& t) {
    return t.flying_state == FlyingState::kHovering && t.altitude && *t.altitude > 0.9;
  }, 8)) << "no hover at ~1 m after take-off";
  EXPECT_NEAR(*link.telemetry().altitude, 1.0, 0.1);
  // Pitch forward at 40 Hz for 1.5 s: facing the wall (+y), so NED speedY = -vy < 0.
  proto::Pcmd pc;
  pc.flag = 1;
  pc.pitch = 50;
  const auto t0 = Clock::now();
  auto last = Clock::now() - std::chrono::seconds(1);
  bool flying = false;
  while (seconds_since(t0) < 1.5) {
    if (Clock::now() - last >= std::chrono::milliseconds(25)) {
      last = Clock::now();
      pc.last_word = proto::pcmd_timestamp_and_seq(static_cast<std::uint32_t>(seconds_since(t0) * 1000), 0);
      link.send_command(proto::encode_pcmd(pc), false);
    }
    ASSERT_TRUE(link.next_frame());
    flying = flying || link.telemetry().flying_state == FlyingState::kFlying;
  }
  EXPECT_TRUE(flying);
  ASSERT_TRUE(link.telemetry().speed_y);
  EXPECT_LT(*link.telemetry().speed_y, -0.3f) << "PCMD pitch did not move the drone forward";
  link.send_command(proto::encode_command(proto::cmd::kLanding), true);
  EXPECT_TRUE(pump_until([](const proto::Telemetry& t) { return t.flying_state == FlyingState::kLanded; }, 10));
  EXPECT_EQ(link.stats().commands_unacked, 0u);
}

TEST(BebopLoopback, ArStreamV1WhenTheDroneOffersNoRtpPorts) {
  const Ports p = ports(5);
  bebop::testing::SimProcess sim(sim_args(p, {"--fly", "spiral_eight", "--preset", "clean", "--no-arstream2"}));
  BebopLink link(link_options(p));
  double last_t = -1;
  for (int i = 0; i < 30; ++i) {
    auto f = link.next_frame();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->image.cols, 856);
    EXPECT_GT(f->t, last_t);
    last_t = f->t;
  }
  const LinkStats st = link.stats();
  EXPECT_EQ(st.rtp.packets, 0u) << "no RTP was offered";
  EXPECT_GE(st.v1.frames, 30u);
  EXPECT_GT(st.v1.fragments, st.v1.frames) << "frames travel as several fragments";
  EXPECT_EQ(st.v1.lost_frames, 0u);
}
