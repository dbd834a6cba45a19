#!/bin/bash
# The link to the drone dies in flight (docs/control.md, "Link loss"), over 127.0.0.1 only:
# pipelines/closed_loop/bebop_sim_yolov8_butterworth.yaml flies yolotag-bebop-sim, whose radio
# dies for good 10 s (drone time) after the take-off command (--cut-link-s 10: nothing in or out,
# discovery unanswered) while its flight model flies on, with the failsafe set to land after 3 s
# without the controller (--link-lost-land-s 3). Checked:
#   - the drone's own failsafe: half a second after the cut it lets go of the last PCMD and
#     brakes to a stand (judged against its own speed at the cut), stays airborne and in place
#     until the failsafe, then lands by itself;
#   - the pipeline: the bebop source reports the loss, retries, and after reconnect_timeout_s
#     (3 s here) the run ends by itself with exit 1 and an error naming the drone;
#   - what was produced is kept: poses.csv and the controller's log hold the flight up to the
#     cut (their last rows within 1 s of it), the controller was airborne at its last frame.
# usage: link_loss_in_flight.sh BUILD_DIR SOURCE_DIR
set -u
build=$1; src=$2
work=$(mktemp -d); sim_pid=; run_pid=
trap 'kill $sim_pid $run_pid 2>/dev/null; [ -n "${KEEP_WORK:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
base=$(( 27000 + ($$ * 47) % 30000 / 10 * 10 ))
# srv+1 is the simulator's RTCP port, vid+1 the source's
disc=$base c2d=$((base+1)) srv=$((base+2)) d2c=$((base+4)) vid=$((base+5))
"$build/bin/yolotag-bebop-sim" --bind 127.0.0.1 --discovery-port $disc --c2d-port $c2d --stream-port $srv \
  --fly commands --preset paper --video-latency-ms 100 --cut-link-s 10 --link-lost-land-s 3 \
  --truth-csv "$work/truth.csv" > "$work/sim.out" 2> "$work/sim.err" &
sim_pid=$!
for i in $(seq 300); do grep -q listening "$work/sim.out" 2>/dev/null && break; sleep 0.1; done
grep -q listening "$work/sim.out" || { echo "FAIL: the simulator never said listening"; cat "$work/sim.err"; exit 1; }
"$build/bin/yolotag-run" "$src/pipelines/closed_loop/bebop_sim_yolov8_butterworth.yaml" \
  --set source.discovery_port=$disc --set source.d2c_port=$d2c --set source.stream_port=$vid \
  --set source.control_port=$((vid+1)) --set source.reconnect_timeout_s=3 \
  --set sinks.0.log_path="$work/controller.csv" --set sinks.1.path="$work/poses.csv" > "$work/run.out" 2>&1 &
run_pid=$!
# The run must end by itself (the error); 90 s of wall clock at most (a starved simulator's
# clock runs slow, and the cut comes 10 s of its time after the take-off).
for i in $(seq 900); do kill -0 $run_pid 2>/dev/null || break; sleep 0.1; done
if kill -0 $run_pid 2>/dev/null; then
  echo "FAIL: yolotag-run still running 90 s after the start"; kill -INT $run_pid; wait $run_pid; run_pid=
  tail -5 "$work/run.out"; exit 1
fi
wait $run_pid; rc=$?; run_pid=
t_end=$(date +%s.%N)
# Until the simulated drone stands on the floor again (its failsafe), 20 s at most.
for i in $(seq 200); do tail -n 1 "$work/truth.csv" | grep -q ",landed$" && break; sleep 0.1; done
sleep 0.5
kill -TERM $sim_pid; wait $sim_pid; sim_pid=
echo "yolotag-run exit $rc"; grep -E "link lost|error|Error|no Bebop2" "$work/run.out" | head -5
grep -E "cut|failsafe" "$work/sim.err"
/usr/bin/python3 - "$work" "$rc" <<'PY'
import csv, math, re, sys
work, rc = sys.argv[1], int(sys.argv[2])
run = open(work + "/run.out").read()
sim = open(work + "/sim.err").read()
fail = []
if rc != 1: fail.append("yolotag-run exit %d, expected 1 (the source's error)" % rc)
if "link lost" not in run: fail.append("no link-loss report from the source")
if "no Bebop2 reachable at 127.0.0.1" not in run: fail.append("no error naming the drone at the end of the run")
m = re.search(r"radio link cut at t = ([0-9.]+) s", sim)
if not m: sys.exit("FAIL: the simulator never cut the link:\n" + sim)
t_cut = float(m.group(1))
truth = [(float(r["t"]), r) for r in csv.DictReader(open(work + "/truth.csv"))]
def at(t): return min(truth, key=lambda p: abs(p[0] - t))[1]
def pos(r): return [float(r[c]) for c in ("x", "y", "z")]
def speed(r): return math.hypot(float(r["vx"]), float(r["vy"]))
c0 = at(t_cut)
print("at the cut (t = %.2f s): state %s, position %s, horizontal speed %.2f m/s" % (t_cut, c0["state"],
      [round(v, 3) for v in pos(c0)], speed(c0)))
if c0["state"] not in ("hovering", "flying"): fail.append("the drone was not airborne at the cut (%s)" % c0["state"])
# The last PCMD holds for 0.5 s (wall clock: at most that of drone time), then the drone brakes
# (hover_brake_gain 1.6/s + drag 0.55/s: its speed decays with a ~0.47 s time constant) and stands
# until the failsafe (cut + 3 s). How fast it flew at the cut varies (0.1-0.5 m/s seen: where the
# cut falls in the flight), so the braking is judged against its own speed, not a fixed figure.
hold = [r for t, r in truth if t_cut + 1.0 <= t <= t_cut + 2.9]
if not hold: fail.append("no truth after the cut")
else:
    def vmax_in(a, b): return max((speed(r) for t, r in truth if t_cut + a <= t <= t_cut + b), default=0.0)
    v_release = vmax_in(0.0, 0.6)   # the fastest it flew while the last PCMD still held
    v_1 = speed(hold[0])            # at cut + 1 s
    v_15 = vmax_in(1.5, 2.9)
    v_stand = vmax_in(2.4, 2.9)
    settled = [r for t, r in truth if t_cut + 1.5 <= t <= t_cut + 2.9]
    p15 = pos(settled[0]) if settled else pos(hold[0])
    drift = max((math.dist(pos(r), p15) for r in settled), default=0.0)
    print("speed: %.3f m/s at most while the last PCMD held, %.3f at cut + 1 s, %.3f at most from + 1.5 s, "
          "%.3f at most from + 2.4 s; moved %.3f m from + 1.5 s to + 2.9 s; states %s" % (
          v_release, v_1, v_15, v_stand, drift, sorted({r["state"] for r in hold})))
    # Expected from the model: v_1 ~0.35 v_release, v_15 ~0.35 v_1, v_stand < 0.02 v_release.
    if v_1 > max(0.6 * v_release, 0.05): fail.append("not braking after the cut: %.3f m/s at cut + 1 s, %.3f before" % (v_1, v_release))
    if v_15 > max(0.5 * v_1, 0.03): fail.append("not slowing after cut + 1 s: %.3f m/s after + 1.5 s, %.3f at + 1 s" % (v_15, v_1))
    if v_stand > 0.03: fail.append("not standing from cut + 2.4 s: %.3f m/s" % v_stand)
    if drift > 0.06: fail.append("drifted %.3f m while hovering" % drift)
    if any(r["state"] not in ("hovering", "flying") for r in hold): fail.append("left the air before the failsafe")
land = [t for t, r in truth if t > t_cut and r["state"] == "landing"]
if "failsafe landing" not in sim or not land: fail.append("the drone's failsafe never landed it")
elif not t_cut + 2.9 <= land[0] <= t_cut + 4.0: fail.append("failsafe landing at cut + %.2f s, expected ~3 s" % (land[0] - t_cut))
else: print("failsafe landing started at cut + %.2f s" % (land[0] - t_cut))
if truth[-1][1]["state"] != "landed": fail.append("the drone did not reach the floor (%s)" % truth[-1][1]["state"])
# What the run produced is kept, up to the cut.
for name in ("poses.csv", "controller.csv"):
    rows = list(csv.DictReader(open(work + "/" + name)))
    last = float(rows[-1]["t"]) if rows else -1
    print("%s: %d rows, last t = %.2f s" % (name, len(rows), last))
    if len(rows) < 100 or not t_cut - 1.0 <= last <= t_cut + 0.5:
        fail.append("%s does not hold the flight up to the cut (%d rows, last t %.2f)" % (name, len(rows), last))
log = list(csv.DictReader(open(work + "/controller.csv")))
airborne = [r for r in log if float(r["t"]) <= t_cut]
if not airborne or airborne[-1]["phase"] not in ("settling", "flying", "hover"):
    fail.append("the controller was not flying at the cut (%s)" % (airborne[-1]["phase"] if airborne else "no rows"))
for f in fail: print("FAIL:", f)
sys.exit(1 if fail else 0)
PY
