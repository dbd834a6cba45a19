#!/bin/bash
# The closed loop over the drone's protocol, short (issue 16 point 5's CTest): run_bebop_loop.sh
# flies a quarter lap of the spiral eight (take-off, settle, fly, land: about 20 s of drone time)
# with pipelines/closed_loop/bebop_sim_yolov8_butterworth.yaml against yolotag-bebop-sim on
# 127.0.0.1, then checks the flight:
#   - the drone took off, the controller settled and followed the reference for at least 3 s of
#     drone time (60 followed frames at least) with no failsafe: a link that does not carry the
#     commands never gets there;
#   - tracking Hausdorff (true flown path vs reference, 3-D) <= 0.25 m: a controller with a wrong
#     sign or frame diverges by metres (or trips the geofence), one without feed-forward lags
#     the eight by more than that;
#   - if the reference was completed in the time given, the drone landed (or was landing at the
#     cut, for less time than a landing takes).
# Why the bounds hold on a loaded 2-core machine: the simulator's clock is the frames' clock and
# falls behind the wall clock when its rendering is starved (docs/bebop.md), so the whole loop
# slows down together instead of seeing late frames; what load changes is the loop's latency in
# drone time, which is then shorter than the controller's latency_ms compensation. Measured: a
# half lap at load average 14-17 on 2 cores (real-time factor 0.27) gave Hausdorff 0.185 m over
# 18 s of flight, with at most 0.06 m in its first quarter; idle, a whole lap: docs/control.md.
# The flight is cut at 53 s of wall clock (a starved simulator may not finish the quarter lap):
# what was flown by then is scored. With the default take-off and settle, at load average 18
# (real-time factor 0.24) that was 6.1 s of the reference in 139 frames, Hausdorff 0.068 m; at
# load average 25 (factor 0.23) 5.2 s, Hausdorff 0.053 m. Below a factor of about 0.18 the
# loop cannot reach 3 s of flying in the time and the test fails saying so.
# usage: closed_loop_over_loopback.sh BUILD_DIR SOURCE_DIR
set -u
build=$1; src=$2
work=$(mktemp -d); trap '[ -n "${KEEP_WORK:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
# take-off 2.5 s (the model is up in 1.7 s) and a 0.5 s settle: more of the wall clock for flying.
LAPS=0.25 MAX_S=53 PORT_BASE=$(( 25000 + ($$ * 43) % 30000 / 10 * 10 )) \
  bash "$src/pipelines/closed_loop/run_bebop_loop.sh" "$build" "$work" --set sinks.0.takeoff_s=2.5 \
  --set sinks.0.settle_hold_s=0.5 > "$work/loop.out" 2>&1
rc=$?
cat "$work/loop.out"
[ -s "$work/summary.json" ] || { echo "FAIL: no summary (run_bebop_loop.sh exit $rc)"; tail -20 "$work/run.out" "$work/sim.err"; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import csv, json, sys
work = sys.argv[1]
s = json.load(open(work + "/summary.json"))
log = list(csv.DictReader(open(work + "/controller.csv")))
flying = [float(r["t"]) for r in log if r["phase"] == "flying"]
flown_s = (max(flying) - min(flying)) if flying else 0.0
fail = []
if s["failsafe"]: fail.append("failsafe: %s" % s["failsafe"])
if s["frames_followed"] < 60 or flown_s < 3.0:
    fail.append("followed the reference for %.1f s (%d frames): the loop never got flying" % (flown_s, s["frames_followed"]))
h = s["tracking_hausdorff_m"]
if h is None or h > 0.25: fail.append("tracking Hausdorff %s m > 0.25 m" % h)
# A reference completed just before the wall-clock cut leaves no time to come down (from the
# eight's 1-1.5 m at the model's 0.5 m/s, slowing near the floor: about 4 s of drone time): the
# landing must have begun, and it fails only if it went on for twice that without touching down.
landing = [float(r["t"]) for r in log if r["phase"] == "landing"]
landing_s = (max(landing) - min(landing)) if landing else 0.0
if s["completed"] and not s["landed"]:
    if not landing: fail.append("the reference was done but the controller never began to land")
    elif landing_s >= 8.0: fail.append("the reference was done but the drone did not land in %.1f s" % landing_s)
    else: print("landing under way at the cut (%.1f s of it flown)" % landing_s)
print("flew %.1f s of the reference; Hausdorff %.3f m, Frechet %.3f m, ATE %.3f m; completed %s, landed %s; "
      "real-time factor %s, load %s" % (flown_s, h or -1, s["tracking_frechet_m"] or -1, s["tracking_ate_m"] or -1,
                                         s["completed"], s["landed"], s["realtime_factor"], s["loadavg_after"]))
for f in fail: print("FAIL:", f)
sys.exit(1 if fail else 0)
PY
