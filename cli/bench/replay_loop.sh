#!/usr/bin/env bash
# The replay protocol the whole-pipeline benchmarks share (sourced, not run):
#   plugins/detectors/yolov8/tools/bench_pipelines.sh   (apriltag d1 against yolov8)
#   plugins/detectors/yolov8/tools/bench_tracking.sh    (full frame against map-guided tracking)
#   plugins/detectors/apriltag/tools/bench_tracking.sh  (apriltag's tracking variants)
#
#   bench_record OUT BIN
#       records the held-out test flights (seeds 30001-30004, never used in training: paper and
#       hard preset, spiral and rectangular eight; DURATION_S seconds, default 20) once into
#       OUT/<preset>_<trajectory>.bag (raw colour frames, camera_info, ground truth) with the
#       sim's true marker corners beside them (<...>_gt_markers.csv, for recall); kept and reused.
#   bench_replay OUT BIN REPEAT RESULTS PIPE...
#       replays every bag through pipelines/bench/replay_<PIPE>.yaml, REPEAT times, the
#       pipelines alternating run by run (A B C A B C ... on each flight, so that a change of
#       the machine's load falls on all of them alike); one JSON line per run into RESULTS
#       (overwritten): FPS, CPU ms per frame (whole process) and per stage (each stage's
#       thread), detections, valid poses, recall against the true corners, ATE against the
#       bag's ground truth, and the tracking counts a detector printed at close. BENCH_END
#       (seconds, default: the whole bag): replay only the bag's first BENCH_END seconds
#       (recall then counts the true markers of those frames only).
#   bench_tracking OUT BIN REPEAT RESULTS FIGURE PIPE...
#       both tracking benchmarks' whole run: bench_record, bench_replay, then the table
#       (cli/bench/tracking_table.py) and the figure (cli/bench/plot_tracking_bench.py, FIGURE).
BENCH_FLIGHTS=(paper:spiral_eight:30001 paper:rect_eight:30002 hard:spiral_eight:30003 hard:rect_eight:30004)

# A folder made absolute (the pipelines resolve their paths from their own folder, so every
# path handed to them must be absolute; OUT may be given either way).
bench_abs_dir() { mkdir -p "$1" && (cd "$1" && pwd); }

bench_record() {
  local out bin=$2 f preset traj seed bag
  out=$(bench_abs_dir "$1")
  for f in "${BENCH_FLIGHTS[@]}"; do
    IFS=: read -r preset traj seed <<<"$f"
    bag="$out/${preset}_${traj}.bag"
    if [ ! -s "$bag" ] || [ ! -s "${bag%.bag}_gt_markers.csv" ]; then
      echo "bench: recording $bag" >&2
      "$bin/yolotag-run" pipelines/bench/record_flight.yaml --set source.preset="$preset" \
        --set source.trajectory="$traj" --set source.seed="$seed" --set source.texture_seed="$seed" \
        --set source.duration_s="${DURATION_S:-20}" --set sinks.0.path="$bag" \
        --set sinks.1.path="${bag%.bag}_frames.csv" \
        --set sinks.1.gt_markers_path="${bag%.bag}_gt_markers.csv" >/dev/null
    fi
  done
}

bench_replay() {
  local out bin=$2 repeat=$3 results=$4
  out=$(bench_abs_dir "$1")
  shift 4
  local pipes=("$@") rep f preset traj seed bag p run end=()
  [ -n "${BENCH_END:-}" ] && end=(--set source.end="$BENCH_END")
  : >"$results"
  for rep in $(seq 1 "$repeat"); do
    for f in "${BENCH_FLIGHTS[@]}"; do
      IFS=: read -r preset traj seed <<<"$f"
      bag="$out/${preset}_${traj}.bag"
      for p in "${pipes[@]}"; do
        run="$out/runs/$p/${preset}_${traj}_$rep"
        mkdir -p "$run"
        "$bin/yolotag-run" "pipelines/bench/replay_$p.yaml" --set source.path="$bag" \
          --set sinks.0.path="$run/poses.csv" --set sinks.0.detections_path="$run/detections.csv" \
          "${end[@]}" --stats-json "$run/stats.json" >/dev/null 2>"$run/stderr.txt"
        # The true corners of the frames replayed (frame numbers are the same from 0 on).
        awk -F, -v n="$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["frames"])' "$run/stats.json")" \
          'NR == 1 || $1 < n' "${bag%.bag}_gt_markers.csv" >"$run/gt_markers.csv"
        "$bin/yolotag-eval" "$run/poses.csv" --detections "$run/detections.csv" \
          --gt-markers "$run/gt_markers.csv" --json >"$run/eval.json"
        /usr/bin/python3 - "$p" "$preset" "$traj" "$rep" "$run" >>"$results" <<'PY'
import json, re, sys
p, preset, traj, rep, run = sys.argv[1:]
s = json.load(open(run + "/stats.json")); e = json.load(open(run + "/eval.json"))
log = open(run + "/stderr.txt").read()
row = {"pipeline": p, "preset": preset, "trajectory": traj, "repeat": int(rep),
       "frames": s["frames"], "fps": s["fps"], "cpu_ms_per_frame": s["cpu_ms_per_frame"],
       "stage_cpu_ms": {k: v.get("cpu_ms_per_item") for k, v in s["stages"].items()},
       "detections": s["detections"], "valid_poses": s["valid_poses"],
       "detector_median_ms": s["stages"]["detector"]["median_ms"],
       "recall": e.get("detection", {}).get("recall"), "ate_3d": e["ate_rmse_3d"],
       "availability": e["availability"]}
# The tracking counts the detectors print at close (apriltag, yolov8).
m = re.search(r"tracking: (\d+) frames searched in the predicted regions, (\d+) whole .*?, (\d+) whole after", log)
if m:
    row.update(tracked_frames=int(m.group(1)), full_no_prediction=int(m.group(2)), full_after_miss=int(m.group(3)))
m = re.search(r"tracking: (\d+) frames decoded in the predicted regions only \((\d+) markers by the code.*?, "
              r"(\d+) by libapriltag.*?the network on (\d+) frames \((\d+) no good prediction, (\d+) every full_every, "
              r"(\d+) a marker entering, (\d+) a predicted marker not confirmed\); (\d+) decodes dropped", log)
if m:
    v = [int(x) for x in m.groups()]
    row.update(tracked_frames=v[0], by_code=v[1], by_apriltag=v[2], network_frames=v[3], full_no_prediction=v[4],
               full_periodic=v[5], full_entering=v[6], full_after_miss=v[7], dropped=v[8])
print(json.dumps(row))
PY
        echo "bench: $p $preset $traj run $rep: $(tail -1 "$results")" >&2
      done
    done
  done
}

bench_tracking() {
  local out=$1 bin=$2 repeat=$3 results=$4 figure=$5
  shift 5
  bench_record "$out" "$bin"
  bench_replay "$out" "$bin" "$repeat" "$results" "$@"
  /usr/bin/python3 cli/bench/tracking_table.py "$results"
  /usr/bin/python3 cli/bench/plot_tracking_bench.py "$results" "$figure"
}
