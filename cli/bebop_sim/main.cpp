// yolotag-bebop-sim: a simulated Parrot Bebop2 on loopback. It speaks the drone's side of
// ARSDK3 (discovery, ARNetworkAL, ARStream2 RTP or ARStream v1), flies the Bebop2 flight
// model under the commands it receives (or one of the sim's eights by itself), renders the
// lab from its true pose with the sim source's renderer, encodes H.264 with libavcodec and
// streams it. Prints a line with `listening` once ready; SIGINT/SIGTERM end it cleanly.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>

#include "bebop/codec/h264.hpp"
#include "bebop/net/socket.hpp"
#include "yolotag/vehicle/quadrotor.hpp"
#include "drone.hpp"
#include "frame_generator.hpp"
#include "lens.hpp"
#include "motion_blur.hpp"
#include "paths.hpp"
#include "planar_image.hpp"
#include "random.hpp"
#include "realism.hpp"
#include "yolotag/geometry.hpp"
#include "yolotag/pipeline_config.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace ys = yolotag::sim;
namespace proto = bebop::proto;
using yolotag::vehicle::FlightState;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

// Renders what the camera sees from a pose the flight model gives (the `commands` mode):
// the sim's scene, renderer and sensor, with motion blur from the pose's rates.
class LiveCamera {
 public:
  LiveCamera(const yolotag::CameraModel& calibrated, const yolotag::LandmarkMap& map, const ys::Realism& r,
             std::uint64_t seed)
      : r_(r), seed_(seed) {
    ys::SceneOptions so;
    so.illumination_gradient = r.illumination_gradient;
    so.occluders = r.occluders;
    so.occluder_seed = seed;
    scene_ = std::make_shared<ys::Scene>(so, map);
    renderer_ = std::make_unique<ys::Renderer>(ys::rendering_lens(calibrated, r.distortion_scale), scene_,
                                               r.optics_blur_px, 2);
    ys::SensorOptions sensor;
    sensor.vignetting = r.vignetting;
    sensor.read_noise = r.read_noise;
    sensor.shot_noise = r.shot_noise;
    sensor_ = std::make_unique<ys::Sensor>(calibrated.width(), calibrated.height(), sensor);
  }
  const ys::Scene& scene() const { return *scene_; }
  // start/mid/end: world_from_camera over the exposure.
  cv::Mat render(const ys::ExposurePoses& poses, std::uint64_t frame) const {
    cv::Mat sharp;
    std::vector<float> depth;
    renderer_->render(poses.mid, &sharp, &depth);
    if (r_.exposure_ms <= 0 && !sensor_->changes_image(r_.gain)) return sharp;
    ys::PlanarImage image = ys::PlanarImage::yuv420_from_bgr(sharp);
    if (r_.exposure_ms > 0) ys::apply_motion_blur(ys::exposure_motion_field(*renderer_, depth, poses), &image);
    sensor_->apply(&image, r_.gain, ys::frame_rng(seed_, frame, 0x9015e).next());
    return image.to_bgr();
  }

 private:
  ys::Realism r_;
  std::uint64_t seed_;
  std::shared_ptr<const ys::Scene> scene_;
  std::unique_ptr<ys::Renderer> renderer_;
  std::unique_ptr<ys::Sensor> sensor_;
};

proto::FlyingState to_proto(FlightState s) { return static_cast<proto::FlyingState>(static_cast<int>(s)); }

// NED-style reports as the drone sends them, from the lab's z-up world (x north, y west).
void send_navdata(bebop::sim::DroneLink& link, double roll, double pitch, double yaw, const Eigen::Vector3d& v,
                  double altitude) {
  link.send_navdata(proto::encode_float3_command(proto::cmd::kAttitudeChanged, static_cast<float>(roll),
                                                 static_cast<float>(-pitch), static_cast<float>(-yaw)));
  link.send_navdata(proto::encode_float3_command(proto::cmd::kSpeedChanged, static_cast<float>(v.x()),
                                                 static_cast<float>(-v.y()), static_cast<float>(-v.z())));
  link.send_navdata(proto::encode_double_command(proto::cmd::kAltitudeChanged, altitude));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"yolotag-bebop-sim: a simulated Bebop2 speaking ARSDK3 on loopback"};
  bebop::sim::LinkOptions lo;
  std::string preset = "paper", fly = "commands", truth_csv;
  std::string camera = YOLOTAG_SOURCE_DIR "/pipelines/config/bebop2_camera.yaml";
  std::string map = YOLOTAG_SOURCE_DIR "/pipelines/config/lab_wall_map.yaml";
  std::vector<double> mount_xyz = {0.09, 0, 0}, mount_rpy = {0, 0, 0}, start_xy = {2.84, 3.0};
  double duration_s = 0, fps = 30, speed = 0.4, start_yaw_deg = 90, physics_hz = 400;
  double cut_link_s = 0, link_lost_land_s = 0;
  int idr_interval = 30, bitrate_kbps = 0, crf = 20;
  std::uint64_t seed = 0;
  bool no_arstream2 = false;
  app.add_option("--bind", lo.bind, "address to listen on (loopback only)")->capture_default_str();
  app.add_option("--discovery-port", lo.discovery_port, "TCP discovery port")->capture_default_str();
  app.add_option("--c2d-port", lo.c2d_port, "UDP port for the controller's ARNetworkAL frames")->capture_default_str();
  app.add_option("--stream-port", lo.stream_port, "UDP port the RTP video leaves from (RTCP: the next port)")->capture_default_str();
  app.add_option("--preset", preset, "realism preset: paper, clean, hard")->check(CLI::IsMember({"paper", "clean", "hard"}))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of noise, vibration, loss and jitter")->capture_default_str();
  app.add_option("--truth-csv", truth_csv, "write the true state at 100 Hz: t,x,y,z,yaw,vx,vy,vz,state");
  app.add_option("--duration-s", duration_s, "stop after this many seconds (0: commands mode runs until a signal, "
                                             "an eight flies one lap)")->capture_default_str();
  app.add_option("--video-latency-ms", lo.video_latency_ms, "extra delay of every video packet")->capture_default_str();
  app.add_option("--loss-pct", lo.loss_pct, "percentage of the drone's datagrams dropped")->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--jitter-ms", lo.jitter_ms, "random extra delay per video frame, 0..this")->capture_default_str();
  app.add_option("--fly", fly, "commands: moves only by the commands it receives; spiral_eight, rect_eight: flies the "
                               "sim's path by itself")->check(CLI::IsMember({"commands", "spiral_eight", "rect_eight"}))
      ->capture_default_str();
  app.add_option("--fps", fps, "video frame rate")->capture_default_str();
  app.add_option("--idr-interval", idr_interval, "frames between IDR frames")->check(CLI::Range(1, 600))->capture_default_str();
  app.add_option("--bitrate-kbps", bitrate_kbps, "H.264 bitrate (0: constant quality --crf)")->capture_default_str();
  app.add_option("--crf", crf, "H.264 constant-quality factor when --bitrate-kbps is 0")->capture_default_str();
  app.add_option("--speed", speed, "speed along an eight, m/s")->capture_default_str();
  app.add_option("--start-xy", start_xy, "commands mode: where the drone stands, world metres")->expected(2);
  app.add_option("--start-yaw-deg", start_yaw_deg, "commands mode: heading (90 faces the marker wall)")->capture_default_str();
  app.add_option("--physics-hz", physics_hz, "flight model rate")->check(CLI::Range(200.0, 5000.0))->capture_default_str();
  app.add_option("--camera", camera, "camera calibration (ROS camera_info YAML)")->capture_default_str();
  app.add_option("--map", map, "landmark map YAML")->capture_default_str();
  app.add_option("--mount-xyz", mount_xyz, "camera position in the body frame")->expected(3);
  app.add_option("--mount-rpy-deg", mount_rpy, "camera rotation in the body frame")->expected(3);
  app.add_option("--cut-link-s", cut_link_s, "this many seconds after the first take-off command the radio dies for good "
                                             "(nothing in or out, discovery unanswered; 0: never)")
      ->check(CLI::Range(0.0, 3600.0))->capture_default_str();
  app.add_option("--link-lost-land-s", link_lost_land_s, "failsafe: airborne and nothing from the controller for this "
                                                         "long: land (0: hover on, as a Bebop2 with no GPS fix)")
      ->check(CLI::Range(0.0, 3600.0))->capture_default_str();
  app.add_flag("--no-arstream2", no_arstream2, "announce no RTP ports: ARStream v1 video on buffer 125");
  CLI11_PARSE(app, argc, argv);
  lo.arstream2 = !no_arstream2;
  lo.seed = seed;
  // RTCP on the port after the video's, as the Bebop2's 5004/5005.
  if (lo.stream_port == 0 || lo.stream_port == 65535) {
    std::cerr << "yolotag-bebop-sim: --stream-port " << lo.stream_port << ": needs a port and the next one for RTCP\n";
    return 2;
  }
  lo.control_port = static_cast<std::uint16_t>(lo.stream_port + 1);

  if (!bebop::net::is_loopback(lo.bind)) {
    std::cerr << "yolotag-bebop-sim: --bind " << lo.bind << " is not a loopback address; the simulator only serves "
              << "127.0.0.0/8\n";
    return 2;
  }

  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  try {
    const yolotag::CameraModel cam = yolotag::CameraModel::load_yaml(camera);
    const yolotag::LandmarkMap lab = yolotag::LandmarkMap::load_yaml(map);
    yolotag::CameraMount mount;
    mount.xyz = Eigen::Vector3d(mount_xyz[0], mount_xyz[1], mount_xyz[2]);
    mount.rpy_deg = Eigen::Vector3d(mount_rpy[0], mount_rpy[1], mount_rpy[2]);
    const Eigen::Isometry3d body_from_camera = mount.body_from_camera();

    ys::Realism realism = ys::make_preset(preset);
    realism.jpeg_quality = 0;         // the stream's own H.264 does the compressing
    realism.drop_probability = 0.0;   // losses come from the network (--loss-pct)

    // The eights: the sim source's own frame generator, so frames match it bit for bit
    // before encoding.
    std::unique_ptr<ys::FrameGenerator> eight;
    std::unique_ptr<LiveCamera> live;
    if (fly != "commands") {
      ys::SimSettings s;
      s.realism = realism;
      s.fps = fps;
      s.duration_s = duration_s;
      s.color = true;
      s.seed = seed;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& l : lab.landmarks()) c += l.world_from_marker.translation();
      if (lab.size() > 0) s.flight.look_at = c / static_cast<double>(lab.size());
      ys::EightShape shape;
      std::unique_ptr<ys::Path> path = fly == "spiral_eight" ? std::unique_ptr<ys::Path>(ys::make_spiral_eight(shape, speed))
                                                             : std::unique_ptr<ys::Path>(ys::make_rect_eight(shape, speed));
      eight = std::make_unique<ys::FrameGenerator>(cam, lab, body_from_camera, std::move(path), s);
      if (duration_s <= 0) duration_s = eight->nominal_frame_count() / fps;
    } else {
      live = std::make_unique<LiveCamera>(cam, lab, realism, seed);
    }

    bebop::codec::EncoderOptions eo;
    eo.width = cam.width();
    eo.height = cam.height();
    eo.fps = fps;
    eo.idr_interval = idr_interval;
    eo.bitrate_kbps = bitrate_kbps;
    eo.crf = crf;
    bebop::codec::H264Encoder encoder(eo);

    yolotag::vehicle::Quadrotor quad;
    quad.reset(Eigen::Vector3d(start_xy[0], start_xy[1], 0.0), start_yaw_deg * M_PI / 180.0);

    bebop::sim::DroneLink link(lo);
    std::atomic<bool> session_started{false};
    link.on_session([&] { session_started = true; });
    link.start();

    std::ofstream truth;
    if (!truth_csv.empty()) {
      truth.open(truth_csv);
      if (!truth) throw std::runtime_error("cannot write --truth-csv " + truth_csv);
      truth << "t,x,y,z,yaw,vx,vy,vz,state\n" << std::setprecision(9);
    }
    std::cout << "yolotag-bebop-sim: listening on " << lo.bind << " (discovery tcp " << lo.discovery_port << ", c2d udp "
              << lo.c2d_port << ", rtp from udp " << lo.stream_port << "), fly " << fly << ", preset " << preset
              << ", encoder " << encoder.encoder_name() << std::endl;

    const double dt = 1.0 / physics_hz;
    const auto t0 = Clock::now();
    double t_phys = 0, next_truth = 0, next_nav = 0, next_pos = 0, next_battery = 0;
    double battery = 100.0;
    std::size_t frame_k = 0;  // eights: delivered frame index; commands: nominal index
    double next_frame = 0;
    FlightState last_state = FlightState::kLanded;
    bool forced_idr_pending = true;
    std::optional<double> cut_at;       // drone time at which the radio dies (--cut-link-s)
    bool link_lost_landing = false;     // the failsafe landing was started (once per silence)
    std::optional<double> last_heard_t;  // drone time of the controller's newest datagram
    std::uint64_t heard_count = 0;
    Eigen::Isometry3d prev_pose = quad.state().world_from_body();

    // The true state at drone time t (eights: the path; commands: the model).
    auto truth_at = [&](double t, Eigen::Vector3d* p, Eigen::Vector3d* v, double* yaw, double* roll, double* pitch,
                        FlightState* st) {
      if (eight) {
        const Eigen::Isometry3d a = eight->flight().world_from_body(t), b = eight->flight().world_from_body(t + 1e-3);
        *p = a.translation();
        *v = (b.translation() - a.translation()) / 1e-3;
        const auto xyzyaw = yolotag::to_xyz_yaw(a);
        *yaw = xyzyaw.yaw;
        *pitch = std::asin(std::clamp(-a.linear()(2, 0), -1.0, 1.0));
        *roll = std::atan2(a.linear()(2, 1), a.linear()(2, 2));
        *st = FlightState::kFlying;
      } else {
        const auto& s = quad.state();
        *p = s.position;
        *v = s.velocity;
        *yaw = s.yaw;
        *roll = s.roll;
        *pitch = s.pitch;
        *st = s.state;
      }
    };

    while (!g_stop) {
      const double now = std::chrono::duration<double>(Clock::now() - t0).count();
      if (duration_s > 0 && now >= duration_s) break;
      const double target = std::min(now, next_frame);
      // Commands in, then the model up to the next frame (or now).
      bebop::sim::ControlInbox in = link.take_inbox();
      // Drone time throughout (t_phys): a starved simulator's clock runs slower than the wall's,
      // and the frames, the truth CSV and the controller all live on the drone's.
      if (in.take_off && cut_link_s > 0 && !cut_at) cut_at = t_phys + cut_link_s;
      if (cut_at && t_phys >= *cut_at && !link.is_cut()) {
        link.cut();
        std::cerr << "yolotag-bebop-sim: radio link cut at t = " << t_phys << " s (--cut-link-s " << cut_link_s << ")"
                  << std::endl;
      }
      const std::uint64_t heard = link.counters().datagrams_in;
      if (heard != heard_count) {
        heard_count = heard;
        last_heard_t = t_phys;
      }
      // The drone's own link-loss failsafe. With no PCMD it hovers (below); a Bebop2 whose
      // controller is gone starts its return home after its ReturnHomeDelay where it has a GPS fix
      // and hovers on where it has none (indoors). --link-lost-land-s stands in for a drone set to
      // come down: it lands where it is (the lab has no GPS, so no home to return to).
      if (!eight && link_lost_land_s > 0 && last_heard_t) {
        const double silence = t_phys - *last_heard_t;
        const FlightState fs = quad.state().state;
        const bool airborne = fs == FlightState::kHovering || fs == FlightState::kFlying || fs == FlightState::kTakingOff;
        if (silence < link_lost_land_s) {
          link_lost_landing = false;
        } else if (airborne && !link_lost_landing) {
          link_lost_landing = true;
          quad.land();
          std::cerr << "yolotag-bebop-sim: nothing from the controller for " << silence
                    << " s while airborne: failsafe landing at t = " << t_phys << " s" << std::endl;
        }
      }
      if (in.take_off) quad.take_off();
      if (in.land) quad.land();
      if (in.emergency) quad.emergency();
      if (in.max_tilt) {
        quad.settings().max_tilt_deg = std::clamp<double>(*in.max_tilt, 5, 35);
        link.send_event(proto::encode_float3_command(proto::cmd::kMaxTiltChanged, quad.settings().max_tilt_deg, 5, 35));
      }
      if (in.max_vertical_speed) {
        quad.settings().max_vertical_speed_mps = std::clamp<double>(*in.max_vertical_speed, 0.5, 6);
        link.send_event(proto::encode_float3_command(proto::cmd::kMaxVerticalSpeedChanged,
                                                     quad.settings().max_vertical_speed_mps, 0.5, 6));
      }
      if (in.max_rotation_speed) {
        quad.settings().max_rotation_speed_dps = std::clamp<double>(*in.max_rotation_speed, 10, 200);
        link.send_event(proto::encode_float3_command(proto::cmd::kMaxRotationSpeedChanged,
                                                     quad.settings().max_rotation_speed_dps, 10, 200));
      }
      if (in.max_altitude) {
        quad.settings().max_altitude_m = std::clamp<double>(*in.max_altitude, 0.5, 150);
        link.send_event(proto::encode_float3_command(proto::cmd::kMaxAltitudeChanged, quad.settings().max_altitude_m,
                                                     0.5, 150));
      }
      if (in.flat_trim) link.send_event(proto::encode_command(proto::cmd::kFlatTrimChanged));
      yolotag::vehicle::PilotInput pin;
      // A Bebop2 keeps the last PCMD; this one lets go after half a second without one, so a
      // dead controller leaves it hovering.
      if (in.pcmd && Clock::now() - in.pcmd_time < std::chrono::milliseconds(500)) {
        pin.flag = in.pcmd->flag != 0;
        pin.roll = in.pcmd->roll / 100.0;
        pin.pitch = in.pcmd->pitch / 100.0;
        pin.yaw = in.pcmd->yaw / 100.0;
        pin.gaz = in.pcmd->gaz / 100.0;
      }
      quad.set_input(pin);
      if (session_started.exchange(false)) {
        last_state = FlightState::kEmergency;  // force the state events out again
        next_battery = 0;
        const auto& st = quad.settings();
        link.send_event(proto::encode_float3_command(proto::cmd::kMaxTiltChanged, st.max_tilt_deg, 5, 35));
        link.send_event(proto::encode_float3_command(proto::cmd::kMaxVerticalSpeedChanged, st.max_vertical_speed_mps,
                                                     0.5, 6));
        link.send_event(proto::encode_float3_command(proto::cmd::kMaxRotationSpeedChanged, st.max_rotation_speed_dps,
                                                     10, 200));
        forced_idr_pending = true;
      }
      while (t_phys < target - 1e-12) {
        // Full steps, and a short last one that lands exactly on the frame time.
        const double h = std::min(dt, target - t_phys);
        if (!eight) quad.step(h);
        t_phys = h < dt ? target : t_phys + h;
        // About 25 minutes of flight on a full battery, as Parrot quotes for the Bebop2.
        const FlightState now_state = eight ? FlightState::kFlying : quad.state().state;
        if (now_state != FlightState::kLanded) battery = std::max(0.0, battery - h * 100.0 / 1500.0);
        if (t_phys + 1e-9 >= next_truth) {
          next_truth += 0.01;
          if (truth && std::abs(t_phys - next_frame) > 1e-9) {  // else the frame row below
            Eigen::Vector3d p, v;
            double yaw, roll, pitch;
            FlightState st;
            truth_at(t_phys, &p, &v, &yaw, &roll, &pitch, &st);
            truth << t_phys << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << yaw << ',' << v.x() << ','
                  << v.y() << ',' << v.z() << ',' << yolotag::vehicle::to_string(st) << '\n';
          }
        }
      }
      Eigen::Vector3d p, v;
      double yaw, roll, pitch;
      FlightState st;
      truth_at(t_phys, &p, &v, &yaw, &roll, &pitch, &st);
      if (link.connected()) {
        if (st != last_state) {
          last_state = st;
          link.send_event(proto::encode_enum_command(proto::cmd::kFlyingStateChanged, static_cast<int>(to_proto(st))));
        }
        if (t_phys >= next_nav) {  // the Bebop2 sends its navdata at 5 Hz
          next_nav = t_phys + 0.2;
          send_navdata(link, roll, pitch, yaw, v, p.z());  // the lab floor is the take-off height
        }
        if (t_phys >= next_pos) {  // no GPS indoors: 500 = unknown, as the drone reports
          next_pos = t_phys + 1.0;
          link.send_navdata(proto::encode_double3_command(proto::cmd::kPositionChanged, 500.0, 500.0, 500.0));
        }
        if (t_phys >= next_battery) {
          next_battery = t_phys + 10.0;
          link.send_event(proto::encode_u8_command(proto::cmd::kBatteryStateChanged,
                                                   static_cast<std::uint8_t>(std::lround(battery))));
        }
      }

      if (t_phys + 1e-9 >= next_frame) {
        const double t_frame = next_frame;
        if (truth) {  // a row at every frame time too, so poses pair with the truth exactly
          Eigen::Vector3d tp, tv;
          double tyaw, troll, tpitch;
          FlightState tst;
          truth_at(t_frame, &tp, &tv, &tyaw, &troll, &tpitch, &tst);
          truth << t_frame << ',' << tp.x() << ',' << tp.y() << ',' << tp.z() << ',' << tyaw << ',' << tv.x() << ','
                << tv.y() << ',' << tv.z() << ',' << yolotag::vehicle::to_string(tst) << '\n';
        }
        cv::Mat image;
        const bool streaming = link.video_enabled();  // nothing is rendered for nobody
        if (eight) {
          if (frame_k >= eight->frame_count()) break;  // the flight is over
          if (streaming) image = eight->frame(frame_k).image;
          ++frame_k;
          next_frame = frame_k < eight->frame_count() ? eight->nominal_index(frame_k) / fps : duration_s + 1.0;
        } else {
          const Eigen::Isometry3d pose = quad.state().world_from_body();
          ys::ExposurePoses poses;
          poses.mid = pose * body_from_camera;
          // Exposure: interpolate between the last frame's pose and this one (constant rates).
          const double half = 0.5e-3 * realism.exposure_ms * fps;
          Eigen::Isometry3d d = prev_pose.inverse() * pose;
          Eigen::AngleAxisd aa(d.linear());
          auto scaled = [&](double s) {
            Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
            x.linear() = Eigen::AngleAxisd(aa.angle() * s, aa.axis()).toRotationMatrix();
            x.translation() = d.translation() * s;
            return x;
          };
          poses.start = pose * scaled(-half) * body_from_camera;
          poses.end = pose * scaled(half) * body_from_camera;
          prev_pose = pose;
          if (streaming) image = live->render(poses, frame_k);
          ++frame_k;
          next_frame = frame_k / fps;
        }
        if (streaming) {
          const bool idr = forced_idr_pending;
          forced_idr_pending = false;
          const auto au = encoder.encode(image, idr);
          bool has_idr = false;
          for (const auto& [np, nn] : proto::split_annexb(au.data(), au.size()))
            if ((np[0] & 0x1f) == 5) has_idr = true;
          link.send_video(au, t_frame, has_idr);
        }
        continue;  // straight to the next step: rendering took time
      }
      // Sleep to the next physics tick or frame, whichever is first.
      const double wake = std::min(next_frame, t_phys + dt);
      const double now2 = std::chrono::duration<double>(Clock::now() - t0).count();
      if (wake > now2) std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wake - now2, 0.005)));
    }
    link.stop();
    const auto& c = link.counters();
    std::cerr << "yolotag-bebop-sim: stopped; sessions " << c.sessions << ", commands " << c.commands << ", video frames "
              << c.video_frames << ", datagrams sent " << c.sent << ", dropped " << c.dropped << ", event retries "
              << c.retries << ", v1 acks " << c.v1_acks << ", rtcp sender reports " << c.rtcp_sender_reports
              << ", receiver reports " << c.rtcp_receiver_reports << " (last: lost " << c.rtcp_reported_lost
              << ", jitter " << c.rtcp_reported_jitter << "), dropped by the cut link " << c.cut_dropped << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "yolotag-bebop-sim: " << e.what() << "\n";
    return 1;
  }
}
