// bench_bebop: a timing program (not a test) for the two speed figures of the bebop source.
//  1. H.264 decode of 856x480 frames on one core (decoder threads = 1, the process pinned
//     to one CPU): median and p95 per frame, luma-only (color: false) and BGR.
//  2. Latency from the last RTP packet of a frame to its pose, in process on one thread:
//     depacketise + decode + apriltag + EPnP, the work the pipeline does between the packet's
//     arrival and the sinks (queues and the network excluded; yolotag-run reports those).
// The frames are the sim's own (spiral eight, --preset, colour), encoded as yolotag-bebop-sim
// encodes them (libx264 ultrafast, zerolatency, crf 20, IDR every 30 frames).
//   build/bin/bench_bebop [--frames N] [--preset clean|paper|hard] [--cpu K]
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <string>

#include "bebop/codec/h264.hpp"
#include "bebop/protocol/rtp.hpp"
#include "frame_generator.hpp"
#include "paths.hpp"
#include "yolotag/pipeline_config.hpp"
#include "yolotag/testkit.hpp"

namespace {
using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
struct Summary {
  double median, p95, mean;
};
Summary summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += x;
  return {v[v.size() / 2], v[static_cast<std::size_t>(0.95 * (v.size() - 1))], sum / v.size()};
}
void print(const char* what, const Summary& s, std::size_t n) {
  std::cout << std::left << std::setw(44) << what << " median " << std::fixed << std::setprecision(2) << s.median
            << " ms, p95 " << s.p95 << " ms, mean " << s.mean << " ms (" << n << " frames)\n";
}
}  // namespace

int main(int argc, char** argv) {
  int frames = 300, cpu = 0;
  std::string preset = "paper";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames")) frames = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--preset")) preset = argv[i + 1];
    else if (!std::strcmp(argv[i], "--cpu")) cpu = std::stoi(argv[i + 1]);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (sched_setaffinity(0, sizeof set, &set) != 0) std::cerr << "warning: cannot pin to CPU " << cpu << "\n";

  namespace ys = yolotag::sim;
  auto cam = std::make_shared<yolotag::CameraModel>(
      yolotag::CameraModel::load_yaml(YOLOTAG_SOURCE_DIR "/pipelines/config/bebop2_camera.yaml"));
  auto map = std::make_shared<yolotag::LandmarkMap>(
      yolotag::LandmarkMap::load_yaml(YOLOTAG_SOURCE_DIR "/pipelines/config/lab_wall_map.yaml"));
  yolotag::CameraMount mount;
  mount.xyz = Eigen::Vector3d(0.09, 0, 0);
  ys::SimSettings s;
  s.realism = ys::make_preset(preset);
  s.realism.jpeg_quality = 0;
  s.realism.drop_probability = 0;
  s.color = true;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& l : map->landmarks()) c += l.world_from_marker.translation();
  s.flight.look_at = c / static_cast<double>(map->size());
  ys::FrameGenerator gen(*cam, *map, mount.body_from_camera(), ys::make_spiral_eight(ys::EightShape{}, 0.4), s);
  frames = std::min<int>(frames, static_cast<int>(gen.frame_count()));

  std::cerr << "rendering and encoding " << frames << " frames (" << preset << ")...\n";
  bebop::codec::EncoderOptions eo;
  bebop::codec::H264Encoder enc(eo);
  bebop::proto::RtpPacketizer pk(1, 1500);
  std::vector<std::vector<bebop::proto::Bytes>> packets;
  std::size_t bytes = 0;
  for (int k = 0; k < frames; ++k) {
    const auto au = enc.encode(gen.frame(static_cast<std::size_t>(k)).image);
    bytes += au.size();
    packets.push_back(pk.packetize(au.data(), au.size(), 3000u * static_cast<std::uint32_t>(k)));
  }
  std::cout << "stream: " << frames << " frames of 856x480, " << std::setprecision(0) << std::fixed
            << bytes * 8.0 * 30 / frames / 1000 << " kbit/s at 30 fps\n";

  // 1. Decode alone.
  for (const bool color : {false, true}) {
    bebop::codec::H264Decoder dec(1);
    bebop::proto::RtpDepacketizer dp;
    std::vector<double> t;
    for (const auto& frame_packets : packets) {
      std::vector<bebop::proto::AccessUnit> units;
      for (const auto& p : frame_packets) dp.push(p.data(), p.size(), &units);
      for (const auto& u : units) {
        cv::Mat img;
        const auto t0 = Clock::now();
        if (dec.decode(u.annexb.data(), u.annexb.size(), color, &img)) t.push_back(ms(t0, Clock::now()));
      }
    }
    print(color ? "H.264 decode 856x480 -> BGR, 1 core" : "H.264 decode 856x480 -> luma, 1 core", summarise(t),
          t.size());
  }

  // 2. Last RTP packet -> pose, with the pipeline's own detector and solver plugins.
  yolotag::testkit::HarnessOptions ho;
  ho.plugin_path = {YOLOTAG_BINARY_DIR "/lib/yolotag/plugins"};
  ho.camera = cam;
  ho.map = map;
  ho.body_from_camera = mount.body_from_camera();
  yolotag::testkit::PluginHarness det("plugin: apriltag\nfamily: tag36h11\ndecimate: 2\nthreads: 1",
                                      yolotag::PluginKind::kDetector, ho);
  yolotag::testkit::PluginHarness solver("plugin: epnp", yolotag::PluginKind::kSolver, ho);
  bebop::codec::H264Decoder dec(1);
  bebop::proto::RtpDepacketizer dp;
  std::vector<double> lat, lat_decode;
  int valid = 0;
  for (const auto& frame_packets : packets) {
    std::vector<bebop::proto::AccessUnit> units;
    for (std::size_t i = 0; i + 1 < frame_packets.size(); ++i) dp.push(frame_packets[i].data(), frame_packets[i].size(), &units);
    const auto t0 = Clock::now();  // the last packet arrives
    dp.push(frame_packets.back().data(), frame_packets.back().size(), &units);
    for (const auto& u : units) {
      yolotag::Frame f;
      f.t = u.rtp_timestamp / 90000.0;
      if (!dec.decode(u.annexb.data(), u.annexb.size(), false, &f.image)) continue;
      const auto t1 = Clock::now();
      const auto d = det.detect(f);
      const auto pose = solver.solve(f, d);
      const auto t2 = Clock::now();
      lat.push_back(ms(t0, t2));
      lat_decode.push_back(ms(t0, t1));
      if (pose.valid) ++valid;
    }
  }
  print("last RTP packet -> decoded frame (luma)", summarise(lat_decode), lat_decode.size());
  print("last RTP packet -> pose (apriltag + epnp)", summarise(lat), lat.size());
  std::cout << "valid poses " << valid << " of " << lat.size() << "\n";
  return 0;
}
