#!/bin/bash
# End to end over 127.0.0.1: yolotag-bebop-sim flies the spiral eight, yolotag-run localises
# it through the `bebop` source (pipelines/bebop_sim_apriltag.yaml), yolotag-eval scores the
# poses against the simulator's truth CSV; the same flight through the `sim` source is the
# reference (ATE within 1 cm). Then Ctrl-C: yolotag-run with the bebop source must exit within
# 1 s of SIGINT while streaming and while the simulator is gone.
# usage: pipeline_over_loopback.sh BUILD_DIR SOURCE_DIR [apriltag|yolov8] [DURATION_S]
#   apriltag (default): the ATE comparison and the Ctrl-C checks; yolov8: the ATE comparison of
#   pipelines/bebop_sim_yolov8.yaml with sim_yolov8_spiral_eight.yaml only (the Ctrl-C checks do
#   not depend on the detector).
set -u
build=$1; src=$2; detector=${3:-apriltag}; duration=${4:-14}
case $detector in apriltag|yolov8) ;; *) echo "unknown detector $detector"; exit 2;; esac
work=$(mktemp -d); trap 'kill $sim_pid 2>/dev/null; [ -n "${KEEP_WORK:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
sim_pid=
base=$(( 21000 + ($$ * 37) % 30000 / 10 * 10 ))
# srv+1 is the simulator's RTCP port, vid+1 the source's
disc=$base c2d=$((base+1)) srv=$((base+2)) d2c=$((base+4)) vid=$((base+5))
ports="--set source.address=127.0.0.1 --set source.discovery_port=$disc --set source.d2c_port=$d2c --set source.stream_port=$vid --set source.control_port=$((vid+1))"
fail=0
# Waits (up to 30 s) for a pattern in a file: the run has got that far.
wait_for() { for i in $(seq 300); do grep -q "$1" "$2" 2>/dev/null && return 0; sleep 0.1; done; return 1; }

"$build/bin/yolotag-bebop-sim" --bind 127.0.0.1 --discovery-port $disc --c2d-port $c2d --stream-port $srv \
  --fly spiral_eight --preset paper --duration-s $duration --truth-csv "$work/truth.csv" > "$work/sim.out" 2> "$work/sim.err" &
sim_pid=$!
for i in $(seq 200); do grep -q listening "$work/sim.out" 2>/dev/null && break; sleep 0.1; done
"$build/bin/yolotag-run" "$src/pipelines/bebop_sim_$detector.yaml" $ports --set source.reconnect_timeout_s=1 \
  --set sinks.0.path="$work/bebop/poses.csv" --set sinks.0.detections_path="$work/bebop/det.csv" \
  --stats-json "$work/bebop/stats.json" > "$work/run.out" 2>&1 &
run=$!
# A live source never ends by itself: when the simulator is gone the source reports the link
# loss and, after reconnect_timeout_s (1 s here), ends the run with an error naming the drone;
# the frames before it are written.
wait $sim_pid; sim_pid=; wait $run; rc=$?
echo "yolotag-run (bebop) exit $rc"; tail -3 "$work/run.out"
grep -q "link lost" "$work/run.out" || { echo "FAIL: no link-loss report after the simulator ended"; fail=1; }
[ $rc -eq 1 ] && grep -q "no Bebop2 reachable at 127.0.0.1" "$work/run.out" \
  || { echo "FAIL: yolotag-run with the bebop source did not end as expected"; fail=1; }
"$build/bin/yolotag-run" "$src/pipelines/sim_${detector}_spiral_eight.yaml" --set source.duration_s=$duration \
  --set sinks.0.path="$work/sim/poses.csv" --set sinks.0.detections_path="$work/sim/det.csv" \
  --set sinks.0.gt_markers_path="$work/sim/gt.csv" > "$work/runsim.out" 2>&1 || { echo "sim source run failed"; fail=1; }
ate() {
  "$build/bin/yolotag-eval" "$@" --json | python3 -c '
import json, sys
def find(d):
    if isinstance(d, dict):
        if "ate_rmse_3d" in d: return d["ate_rmse_3d"]
        for v in d.values():
            r = find(v)
            if r is not None: return r
    return None
print(find(json.load(sys.stdin)))'
}
a_bebop=$(ate "$work/bebop/poses.csv" "$work/truth.csv") || { echo "eval of the bebop run failed"; fail=1; }
# The same time window: the bebop run starts when it has connected and ends with the stream.
python3 - "$work/bebop/poses.csv" "$work/sim/poses.csv" "$work/sim/window.csv" <<'PY'
import csv, sys
t = [float(r["t"]) for r in csv.DictReader(open(sys.argv[1]))]
rows = list(csv.DictReader(open(sys.argv[2])))
with open(sys.argv[3], "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=rows[0].keys())
    w.writeheader()
    w.writerows(r for r in rows if min(t) - 1e-6 <= float(r["t"]) <= max(t) + 1e-6)
PY
a_sim=$(ate "$work/sim/window.csv") || { echo "eval of the sim run failed"; fail=1; }
n=$(($(wc -l < "$work/bebop/poses.csv") - 1))
lat=$(python3 -c "import json; s=json.load(open('$work/bebop/stats.json')); print('%.1f %.1f %d %d' % (s['latency_median_ms'], s['latency_p95_ms'], s['frames'], s['dropped']))")
echo "$detector: ATE 3-D: bebop source $a_bebop m over $n poses, sim source $a_sim m over the same time window"
echo "$detector: last RTP packet -> pose at the sinks: median p95 (ms), frames, dropped: $lat"
python3 -c "import sys; b,s=float('$a_bebop'),float('$a_sim'); sys.exit(0 if (abs(b-s) <= 0.01 and $n >= 40) else 1)" \
  || { echo "FAIL: bebop ATE not within 1 cm of the sim source's (or too few poses)"; fail=1; }
[ "$detector" = apriltag ] || exit $fail

# Ctrl-C with the simulator gone (the source is in its reconnect backoff).
"$build/bin/yolotag-run" "$src/pipelines/bebop_sim_apriltag.yaml" $ports --set sinks.0.path="$work/c/poses.csv" \
  --set sinks.0.detections_path="$work/c/det.csv" > "$work/c.out" 2>&1 &
run=$!; wait_for "Connection refused" "$work/c.out"; sleep 1; t0=$(date +%s.%N); kill -INT $run; wait $run; rc=$?; t1=$(date +%s.%N)
dt=$(python3 -c "print(round($t1-$t0,3))"); echo "Ctrl-C with no simulator: exit $rc after $dt s"
python3 -c "import sys; sys.exit(0 if $dt < 1.0 and $rc == 0 else 1)" || { echo "FAIL: Ctrl-C took too long"; fail=1; }

# Ctrl-C while streaming: the run ends within 1 s with exit 0; one still running 3 s after the
# signal is a failure (and is killed, so that the test itself ends).
"$build/bin/yolotag-bebop-sim" --bind 127.0.0.1 --discovery-port $disc --c2d-port $c2d --stream-port $srv \
  --fly spiral_eight --preset clean > "$work/sim2.out" 2>/dev/null &
sim_pid=$!
wait_for listening "$work/sim2.out"
"$build/bin/yolotag-run" "$src/pipelines/bebop_sim_apriltag.yaml" $ports --set sinks.0.path="$work/d/poses.csv" \
  --set sinks.0.detections_path="$work/d/det.csv" > "$work/d.out" 2>&1 &
run=$!; wait_for "connected to" "$work/d.out"; sleep 3; t0=$(date +%s.%N); kill -INT $run
for i in $(seq 30); do kill -0 $run 2>/dev/null || break; sleep 0.1; done
if kill -0 $run 2>/dev/null; then
  echo "FAIL: yolotag-run still running 3 s after SIGINT while streaming"; fail=1
  kill -KILL $run; wait $run || true
else
  wait $run; rc=$?; t1=$(date +%s.%N); dt=$(python3 -c "print(round($t1-$t0,3))")
  echo "Ctrl-C while streaming: exit $rc after $dt s"
  python3 -c "import sys; sys.exit(0 if $dt < 1.0 and $rc == 0 else 1)" || { echo "FAIL: Ctrl-C while streaming"; fail=1; }
fi
exit $fail
