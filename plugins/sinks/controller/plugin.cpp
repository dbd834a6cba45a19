// The `controller` sink: flies a vehicle along a reference from the pipeline's (filtered)
// pose: feed-forward from the reference plus PID per axis, body-frame PCMD, clamped and rate
// limited, inside a safety sequence (arm, take-off, settle, fly, land; geofence, pose
// timeouts). docs/control.md describes it.
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>

#include "command_output.hpp"
#include "commanded_acceleration.hpp"
#include "controller.hpp"
#include "yolotag/errors.hpp"
#include "yolotag/plugin.hpp"
#include "yolotag/sink.hpp"
#include "yolotag/trajectory/path_params.hpp"
#include "yolotag/trajectory/reference_board.hpp"

namespace {

using namespace yolotag;
namespace yc = yolotag::control;
namespace yt = yolotag::trajectory;
namespace yv = yolotag::vehicle;
namespace vehicle = yolotag::vehicle;

constexpr double kDeg = M_PI / 180.0;

class ControllerSink final : public Sink {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    // One schema whether or not this build has ROS 1 (the README's table is the same everywhere);
    // output: ros in a build without it is refused at configure time.
    s.add_enum("output", {"sim", "bebop", "ros"}, "sim")
        .describe("sim: the `sim` source's simulated Bebop2 (its dynamics: closed_loop), in process; bebop: "
                  "PCMD through the link of the `bebop` source at vehicle_address; ros: "
                  "bebop_autonomy's Twist on <ros_namespace>/cmd_vel, Empty on /takeoff and /land (where ROS 1 "
                  "is built)");
    s.add_string("vehicle_address", "192.168.42.1").describe(
        "output bebop: the address the `bebop` source connects to (its link is shared under it)");
    s.add_string("ros_namespace", "/bebop").describe("output ros: the topics' namespace (bebop_autonomy's)");
    s.add_string("ros_node_name", "yolotag").describe("output ros: node name (the first ROS plugin's wins)");
    s.add_int("ros_wait_for_subscribers", 0).range(0, 1000).describe(
        "output ros: before the first command, wait for this many subscribers on each topic (tests)");
    s.add_double("ros_wait_timeout_s", 10.0).range(0, 3600).describe("output ros: how long to wait for them");
    s.add_bool("arm", false).describe(
        "false: nothing but hover is ever sent (no take-off); true: take off, settle, fly the reference, land");
    yt::add_path_params(&s, /*with_file=*/true);
    s.add("trajectory_file", ParamType::kPath).optional().describe(
        "for trajectory: file: CSV with the header t,x,y,z,yaw (seconds, metres, degrees)");
    s.add_double("yaw_deg", 90.0).range(-180, 180).describe(
        "heading of body x along the lab paths, degrees (90 = facing +y, the marker wall)");
    s.add_double("laps", 1.0).range(0.01, 1000).describe("closed references: laps to fly before landing");
    s.add_double("ramp_s", 2.0).range(0, 60).describe(
        "the reference's timing eases in and out over this long, so the flight starts and ends at rest on the path");
    const yc::ControlGains g;
    s.add_double("kp_xy", g.xy.kp).range(0, 100).describe("horizontal P: m/s^2 per m of position error");
    s.add_double("ki_xy", g.xy.ki).range(0, 100).describe("horizontal I: m/s^2 per m s");
    s.add_double("kd_xy", g.xy.kd).range(0, 100).describe(
        "horizontal D: m/s^2 per m/s of velocity error (derivative on measurement)");
    s.add_double("i_limit_xy", g.xy.i_limit).range(0, 10).describe("bound of the horizontal I term, m/s^2");
    s.add_double("kp_z", g.z.kp).range(0, 100).describe("vertical P: m/s per m");
    s.add_double("ki_z", g.z.ki).range(0, 100).describe("vertical I: m/s per m s");
    s.add_double("i_limit_z", g.z.i_limit).range(0, 5).describe("bound of the vertical I term, m/s");
    s.add_double("kp_yaw", g.yaw.kp).range(0, 100).describe("yaw P: rad/s per rad (error wrapped to +-180 degrees)");
    s.add_double("drag_per_s", g.drag_per_s).range(0, 10).describe(
        "feed-forward of the drag at the reference's velocity, 1/s (the Bebop2 model's)");
    const yc::ControlLimits l;
    s.add_double("max_tilt_deg", l.vehicle.max_tilt_deg).range(5, 35).describe(
        "the vehicle's max tilt setting, degrees: PCMD roll/pitch are fractions of it");
    s.add_double("max_vertical_speed_mps", l.vehicle.max_vertical_speed_mps).range(0.5, 6).describe(
        "the vehicle's max vertical speed setting: PCMD gaz is a fraction of it");
    s.add_double("max_rotation_speed_dps", l.vehicle.max_rotation_speed_dps).range(10, 200).describe(
        "the vehicle's max rotation speed setting: PCMD yaw is a fraction of it");
    s.add_double("tilt_limit_deg", l.tilt_deg).range(1, 35).describe("the controller never asks for more tilt");
    s.add_double("vertical_speed_limit_mps", l.vertical_speed_mps).range(0.05, 6).describe(
        "the controller never asks for more vertical speed");
    s.add_double("yaw_rate_limit_dps", l.yaw_rate_dps).range(1, 200).describe("nor for more rotation speed");
    s.add_double("tilt_rate_per_s", l.tilt_rate_per_s).range(0.1, 100).describe(
        "rate limit of the roll and pitch fractions, per second");
    s.add_double("gaz_rate_per_s", l.gaz_rate_per_s).range(0.1, 100).describe("rate limit of gaz, per second");
    s.add_double("yaw_rate_per_s", l.yaw_rate_per_s).range(0.1, 100).describe(
        "rate limit of the yaw fraction, per second");
    s.add_double("latency_ms", 0.0).range(0, 2000).describe(
        "latency compensation: state and reference are taken this far ahead (the loop's glass-to-command "
        "latency; the sim's defaults: see docs/control.md)");
    s.add_double("smoothing_ms", 800.0).range(0, 10000).describe(
        "the law follows the reference through a moving average this wide (rounds rect_eight's corners by about "
        "speed x width / 8; ref_* stays the reference itself)");
    s.add_double("attitude_lead_ms", 120.0).range(0, 1000).describe(
        "the acceleration feed-forward is taken this far further ahead (the attitude loop's lag)");
    s.add_double("velocity_filter_ms", 50.0).range(0, 2000).describe(
        "time constant of the low-pass on the velocity estimated from successive poses");
    const yc::SequenceSettings q;
    s.add_double("takeoff_s", q.takeoff_s).range(0, 60).describe("take-off phase: seconds after the command");
    s.add_double("settle_tolerance_m", q.settle_tolerance_m).range(0.001, 5).describe(
        "settle: within this distance of the reference's start ...");
    s.add_double("settle_hold_s", q.settle_hold_s).range(0, 60).describe("... for this long, then fly");
    s.add_double("settle_timeout_s", q.settle_timeout_s).range(0.1, 600).describe("not settled by then: land");
    s.add_int("pose_timeout_ms", static_cast<std::int64_t>(q.pose_timeout_s * 1000)).range(1, 60000).describe(
        "no valid pose for this long while settling or flying: hover (the reference waits)");
    s.add_int("land_timeout_ms", static_cast<std::int64_t>(q.land_timeout_s * 1000)).range(1, 600000).describe(
        "no valid pose for this long: land");
    s.add_double("landing_s", q.landing_s).range(0, 60).describe("landing phase: seconds after the land command");
    s.add_double_list("geofence_min", {0.0, 0.15, 0.0}).size(3).describe(
        "room corner with the smallest coordinates (default: the paper's lab, the sim's room_min)");
    s.add_double_list("geofence_max", {6.10, 6.00, 2.44}).size(3).describe(
        "room corner with the largest coordinates (the sim's room_max)");
    s.add_double("geofence_margin", 0.3).range(0, 5).describe(
        "an estimate closer than this to a wall or the ceiling (or this far below the floor): land");
    s.add("log_path", ParamType::kPath).optional().describe(
        "CSV of every frame: frame,t,phase,action,flag,roll,pitch,yaw,gaz,ref_x,ref_y,ref_z,ref_yaw,event");
    return s;
  }

  void configure(const Params& p, const StageContext& ctx) override {
    stage_ = ctx.stage;
    yc::ControllerSettings cs;
    cs.gains.xy = {p.get_double("kp_xy"), p.get_double("ki_xy"), p.get_double("kd_xy"), p.get_double("i_limit_xy")};
    cs.gains.z = {p.get_double("kp_z"), p.get_double("ki_z"), 0.0, p.get_double("i_limit_z")};
    cs.gains.yaw = {p.get_double("kp_yaw"), 0.0, 0.0, 0.0};
    cs.gains.drag_per_s = p.get_double("drag_per_s");
    cs.limits.vehicle.max_tilt_deg = p.get_double("max_tilt_deg");
    cs.limits.vehicle.max_vertical_speed_mps = p.get_double("max_vertical_speed_mps");
    cs.limits.vehicle.max_rotation_speed_dps = p.get_double("max_rotation_speed_dps");
    cs.limits.tilt_deg = p.get_double("tilt_limit_deg");
    cs.limits.vertical_speed_mps = p.get_double("vertical_speed_limit_mps");
    cs.limits.yaw_rate_dps = p.get_double("yaw_rate_limit_dps");
    cs.limits.tilt_rate_per_s = p.get_double("tilt_rate_per_s");
    cs.limits.gaz_rate_per_s = p.get_double("gaz_rate_per_s");
    cs.limits.yaw_rate_per_s = p.get_double("yaw_rate_per_s");
    cs.latency_s = p.get_double("latency_ms") * 1e-3;
    cs.velocity_filter_s = p.get_double("velocity_filter_ms") * 1e-3;
    yc::SequenceSettings& q = cs.sequence;
    q.arm = p.get_bool("arm");
    q.takeoff_s = p.get_double("takeoff_s");
    q.settle_tolerance_m = p.get_double("settle_tolerance_m");
    q.settle_hold_s = p.get_double("settle_hold_s");
    q.settle_timeout_s = p.get_double("settle_timeout_s");
    cs.laps = p.get_double("laps");
    cs.ramp_s = p.get_double("ramp_s");
    cs.smoothing_s = p.get_double("smoothing_ms") * 1e-3;
    cs.attitude_lead_s = p.get_double("attitude_lead_ms") * 1e-3;
    q.pose_timeout_s = static_cast<double>(p.get_int("pose_timeout_ms")) * 1e-3;
    q.land_timeout_s = static_cast<double>(p.get_int("land_timeout_ms")) * 1e-3;
    if (q.land_timeout_s < q.pose_timeout_s)
      throw ConfigError("land_timeout_ms", "must be at least pose_timeout_ms (hover first, then land)");
    q.landing_s = p.get_double("landing_s");
    const auto lo = p.get_double_list("geofence_min"), hi = p.get_double_list("geofence_max");
    const double margin = p.get_double("geofence_margin");
    // The margin keeps the vehicle off the walls and the ceiling. The floor is where it takes off
    // and lands: standing there, its estimates scatter by millimetres either side of the floor, so
    // at the bottom the margin lies below the floor and only an estimate that far under it (a
    // wrong pose) trips the fence.
    q.fence_min = Eigen::Vector3d(lo[0] + margin, lo[1] + margin, lo[2] - margin);
    q.fence_max = Eigen::Vector3d(hi[0], hi[1], hi[2]).array() - margin;
    if (((q.fence_max - q.fence_min).array() <= 0).any())
      throw ConfigError("geofence_margin", "leaves no room inside geofence_min .. geofence_max");

    std::unique_ptr<yt::Reference> reference = make_reference(p);
    for (double t = 0.0; t <= reference->duration() + 1e-9; t += 0.05) {
      const Eigen::Vector3d r = reference->at(t).position;
      if ((r.array() < q.fence_min.array()).any() || (r.array() > q.fence_max.array()).any())
        throw ConfigError("trajectory", "the reference leaves the geofence (less its margin) at t = " +
                                            std::to_string(t) + " s");
    }
    controller_ = std::make_unique<yc::Controller>(cs, std::move(reference));

    board_ = ctx.shared->get_or_create<yt::ReferenceBoard>(yt::kReferenceBoardName,
                                                           [] { return std::make_unique<yt::ReferenceBoard>(); });
    board_->set_producer(ctx.stage);
    // For a filter that uses the commands as a known input (kalman control_input); the filter is
    // configured after the sinks and finds the channel.
    accel_channel_ = ctx.shared->get_or_create<CommandedAccelerationChannel>(
        kCommandedAccelerationChannelName, [] { return std::make_unique<CommandedAccelerationChannel>(); });
    accel_model_ = std::make_unique<yc::CommandedAccelerationModel>(
        cs.limits.vehicle.max_tilt_deg, cs.gains.gravity, cs.gains.drag_per_s, cs.attitude_lead_s);
#ifdef YOLOTAG_CONTROLLER_ROS
    if (p.get_string("output") == "ros") {
      yc::RosOutputSettings ros;
      ros.ns = p.get_string("ros_namespace");
      ros.node_name = p.get_string("ros_node_name");
      ros.wait_for_subscribers = static_cast<int>(p.get_int("ros_wait_for_subscribers"));
      ros.wait_timeout_s = p.get_double("ros_wait_timeout_s");
      output_ = yc::make_ros_output(ros);
      open_log(p);
      return;
    }
#else
    if (p.get_string("output") == "ros")
      throw ConfigError("output", "ros: this build has no ROS 1 (install it with .ci/install-deps and rebuild; docs/ros.md)");
#endif
    if (p.get_string("output") == "bebop") {
      output_ = yc::make_bebop_output(ctx.shared, p.get_string("vehicle_address"));
      open_log(p);
      return;
    }
    // output: sim. The source (configured after the sinks) finds the channel and the start.
    auto channel = ctx.shared->get_or_create<yv::SimCommandChannel>(
        yv::kSimCommandChannelName, [] { return std::make_unique<yv::SimCommandChannel>(); });
    const yt::ReferenceSample start = controller_->start();
    channel->set_start({start.position, start.yaw});
    output_ = yc::make_sim_output(std::move(channel));
    open_log(p);
  }

  void open_log(const Params& p) {
    if (p.has("log_path")) {
      const auto path = p.get_path("log_path");
      std::error_code ec;
      if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
      log_.open(path, std::ios::out | std::ios::trunc | std::ios::binary);
      if (!log_) throw ConfigError("log_path", "cannot create " + path.string());
      log_ << "frame,t,phase,action,flag,roll,pitch,yaw,gaz,ref_x,ref_y,ref_z,ref_yaw,event\n";
    }
  }

  void write(const FrameResult& r) override {
    std::optional<Eigen::Isometry3d> pose;
    if (r.pose && r.pose->valid) pose = r.pose->world_from_body;
    // A live source counts its link losses on every frame: one more than the previous frame's
    // means the link was down in between (and the vehicle hovered on its own).
    const bool link_restored = seen_frame_ && r.frame.link_losses > last_link_losses_;
    seen_frame_ = true;
    last_link_losses_ = r.frame.link_losses;
    const yc::ControllerOutput out = controller_->on_frame(r.frame.t, pose, link_restored);
    output_->send(r.index, out.command);
    publish_acceleration(r, out.command.input);
    board_->publish(r.index, out.step.following ? std::optional<yt::ReferenceSample>(out.reference) : std::nullopt);
    last_t_ = r.frame.t;
    next_index_ = r.index + 1;
    if (log_.is_open()) {
      char buf[256];
      const auto& in = out.command.input;
      std::snprintf(buf, sizeof buf, "%llu,%.6f,%s,%d,%d,%.5f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.6f,",
                    static_cast<unsigned long long>(r.index), r.frame.t, yc::to_string(out.step.phase),
                    static_cast<int>(out.command.action), in.flag ? 1 : 0, in.roll, in.pitch, in.yaw, in.gaz,
                    out.reference.position.x(), out.reference.position.y(), out.reference.position.z(),
                    out.reference.yaw);
      log_ << buf << (out.step.transition ? controller_->sequence().event() : "") << "\n";
      if (!log_) throw StageError("", "write to the controller log failed (disk full?)");
    }
  }

  void close() override {
    if (controller_ && controller_->sequence().airborne()) {
      controller_->abort(last_t_, "run ended: land");
      // The input has ended: tell a live vehicle to land (hover input, land action).
      if (output_) output_->send(next_index_, {vehicle::PilotInput{}, vehicle::VehicleAction::kLand, true});
    }
    if (output_) output_->close();
    if (log_.is_open()) {
      log_.close();
      if (log_.fail()) throw StageError("", "closing the controller log failed");
    }
  }

 private:
  static std::unique_ptr<yt::Reference> make_reference(const Params& p) {
    std::unique_ptr<yt::Path> path = yt::path_from_params(p);
    if (path) return yt::make_path_reference(std::move(path), p.get_double("yaw_deg") * kDeg);
    if (!p.has("trajectory_file"))
      throw ConfigError("trajectory_file", "trajectory: file needs trajectory_file: FILE.csv");
    try {
      return yt::load_trajectory_csv(p.get_path("trajectory_file"));
    } catch (const std::exception& e) {
      throw ConfigError("trajectory_file", e.what());
    }
  }

  void publish_acceleration(const FrameResult& r, const vehicle::PilotInput& sent) {
    if (r.pose && r.pose->valid) yaw_ = r.pose->xyz_yaw().yaw;
    const double dt = r.index > 0 ? r.frame.t - last_t_ : 0.0;
    accel_channel_->publish(r.index, accel_model_->on_command(sent, yaw_, dt));
  }

  std::string stage_;
  std::shared_ptr<CommandedAccelerationChannel> accel_channel_;
  std::unique_ptr<yc::CommandedAccelerationModel> accel_model_;
  double yaw_ = 0.0;
  std::unique_ptr<yc::Controller> controller_;
  std::unique_ptr<yc::CommandOutput> output_;
  std::shared_ptr<yt::ReferenceBoard> board_;
  std::ofstream log_;
  double last_t_ = 0.0;
  std::uint64_t next_index_ = 0;
  bool seen_frame_ = false;
  std::uint32_t last_link_losses_ = 0;
};

}  // namespace

YOLOTAG_PLUGIN(ControllerSink, "controller", yolotag::PluginKind::kSink, "1.0.0",
               "Flies a vehicle along a reference from the pose: feed-forward + PID, safety sequence",
               yolotag::kNeedsNothing)
