#!/bin/bash
# The closed loop over the drone's protocol, in real time on 127.0.0.1: yolotag-bebop-sim flies
# the Bebop2 flight model by the PCMDs it receives (--fly commands) and streams what its camera
# sees; yolotag-run with pipelines/closed_loop/bebop_sim_yolov8_butterworth.yaml localises it
# through the `bebop` source and steers it with the `controller` sink (output: bebop) along the
# spiral eight. Once the controller has landed the run is ended with SIGINT (a live source never
# ends by itself), the simulator with SIGTERM, and score_flight.py scores the simulator's truth
# CSV against the controller's reference (both on the drone's clock: docs/control.md).
#
# usage: run_bebop_loop.sh BUILD_DIR OUT_DIR [--set KEY=VALUE ...]
# environment:
#   LAPS (1)                 laps of the spiral eight
#   SEED (0), PRESET (paper) the simulator's noise seed and realism preset
#   VIDEO_LATENCY_MS (100)   the simulator's extra delay of every video packet (the real drone's
#                            encoder and Wi-Fi: docs/control.md, the latency model)
#   MAX_S (0)                give up after this many seconds of flight (0: laps x 60 + 60)
#   PORT_BASE                first of 6 consecutive loopback ports (default: from the pid)
# Writes OUT_DIR/{truth,poses,controller}.csv, stats.json, score.json, summary.json and the
# processes' logs; prints summary.json. Exit 0 when the flight was flown and scored (the tracking
# bounds are the caller's: tests/bebop_closed_loop.sh), 1 otherwise.
set -u
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd); out=$2; shift 2
mkdir -p "$out"; out=$(cd "$out" && pwd)
laps=${LAPS:-1}; seed=${SEED:-0}; preset=${PRESET:-paper}; vlat=${VIDEO_LATENCY_MS:-100}
max_s=${MAX_S:-0}
[ "$max_s" = 0 ] && max_s=$(/usr/bin/python3 -c "print(int($laps * 60 + 60))")
base=${PORT_BASE:-$(( 21000 + ($$ * 37) % 30000 / 10 * 10 ))}
# srv+1 is the simulator's RTCP port, vid+1 the source's
disc=$base c2d=$((base+1)) srv=$((base+2)) d2c=$((base+4)) vid=$((base+5))
sim_pid= run_pid=
cleanup() {
  [ -n "$run_pid" ] && kill -INT "$run_pid" 2>/dev/null
  [ -n "$sim_pid" ] && kill -TERM "$sim_pid" 2>/dev/null
  wait 2>/dev/null
}
trap cleanup EXIT
# Seconds of CPU (user + system) a live process has used so far.
cpu_of() { awk -v hz="$(getconf CLK_TCK)" '{print ($14 + $15) / hz}' "/proc/$1/stat" 2>/dev/null || echo nan; }

rm -f "$out"/{truth,poses,controller}.csv "$out"/{stats,score,summary}.json
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
t_sim0=$(date +%s.%N)
"$build/bin/yolotag-bebop-sim" --bind 127.0.0.1 --discovery-port $disc --c2d-port $c2d --stream-port $srv \
  --fly commands --preset "$preset" --seed "$seed" --video-latency-ms "$vlat" --truth-csv "$out/truth.csv" \
  ${SIM_ARGS:-} > "$out/sim.out" 2> "$out/sim.err" &
sim_pid=$!
for i in $(seq 300); do grep -q listening "$out/sim.out" 2>/dev/null && break; sleep 0.1; done
grep -q listening "$out/sim.out" || { echo "run_bebop_loop: the simulator did not start:"; cat "$out/sim.err"; exit 1; }
t_start=$(date +%s.%N)
"$build/bin/yolotag-run" "$here/bebop_sim_yolov8_butterworth.yaml" \
  --set source.discovery_port=$disc --set source.d2c_port=$d2c --set source.stream_port=$vid \
  --set source.control_port=$((vid+1)) --set source.stats_path="$out/link.json" \
  --set sinks.0.laps="$laps" --set sinks.0.log_path="$out/controller.csv" --set sinks.1.path="$out/poses.csv" \
  --stats-json "$out/stats.json" "$@" > "$out/run.out" 2>&1 &
run_pid=$!
# Until the drone has flown and stands on the floor again (the truth CSV's state column: the
# controller's log is buffered), the run has failed, or time is up.
landed=0 airborne=0
deadline=$(( $(date +%s) + max_s ))
while [ "$(date +%s)" -lt $deadline ]; do
  kill -0 $run_pid 2>/dev/null || break
  [ $airborne = 1 ] || { grep -m1 -q ",hovering$\|,flying$" "$out/truth.csv" 2>/dev/null && airborne=1; }
  if [ $airborne = 1 ] && tail -n 1 "$out/truth.csv" | grep -q ",landed$"; then landed=1; break; fi
  sleep 0.2
done
cpu_run=$(cpu_of $run_pid); cpu_sim=$(cpu_of $sim_pid)
t_end=$(date +%s.%N)
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
sleep 1  # the truth CSV shows the drone standing still on the floor
kill -INT $run_pid 2>/dev/null; wait $run_pid; rc=$?; run_pid=
t_sim1=$(date +%s.%N)
kill -TERM $sim_pid 2>/dev/null; wait $sim_pid; sim_pid=
tail -3 "$out/run.out"
[ $landed = 1 ] || echo "run_bebop_loop: the controller did not land (yolotag-run exit $rc, after $max_s s at most)"
/usr/bin/python3 "$here/score_flight.py" "$out/poses.csv" --controller-log "$out/controller.csv" \
  --truth-csv "$out/truth.csv" --eval "$build/bin/yolotag-eval" --json "$out/score.json" > /dev/null \
  || { echo "run_bebop_loop: scoring failed"; exit 1; }
/usr/bin/python3 - "$out" "$landed" "$rc" "$t_start" "$t_end" "$cpu_run" "$cpu_sim" "$load_before" "$load_after" "$vlat" \
  "$t_sim0" "$t_sim1" <<'PY'
import csv, json, os, sys
out, landed, rc, t0, t1, cpu_run, cpu_sim, lb, la, vlat, s0, s1 = sys.argv[1:]
with open(os.path.join(out, "truth.csv")) as f:
    drone_s = float(list(csv.DictReader(f))[-1]["t"])
score = json.load(open(os.path.join(out, "score.json")))
stats = json.load(open(os.path.join(out, "stats.json")))
wall = float(t1) - float(t0)
summary = {k: score.get(k) for k in ("tracking_hausdorff_m", "tracking_frechet_m", "tracking_ate_m", "tracking_max_m",
                                     "localisation_ate_m", "frames_followed", "failsafe", "completed")}
summary.update({
    "landed": landed == "1", "run_exit": int(rc), "video_latency_ms": float(vlat),
    "frames": stats["frames"], "dropped": stats["dropped"], "valid_poses": stats["valid_poses"],
    "latency_median_ms": stats["latency_median_ms"], "latency_p95_ms": stats["latency_p95_ms"],
    "wall_s": round(wall, 1), "cpu_s_pipeline": float(cpu_run), "cpu_s_simulator": float(cpu_sim),
    "cpu_cores_used": round((float(cpu_run) + float(cpu_sim)) / wall, 2) if wall > 0 else None,
    # Drone time the simulator flew over the wall time it ran: 1 = real time; below 1 its
    # rendering could not keep up and its clock (which the frames carry) fell behind.
    "realtime_factor": round(drone_s / (float(s1) - float(s0)), 3),
    "loadavg_before": lb, "loadavg_after": la, "cores": os.cpu_count(),
})
json.dump(summary, open(os.path.join(out, "summary.json"), "w"), indent=1)
print(json.dumps(summary, indent=1))
sys.exit(0 if landed == "1" and summary["frames_followed"] else 1)
PY
