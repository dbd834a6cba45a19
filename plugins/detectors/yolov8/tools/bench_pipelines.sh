#!/usr/bin/env bash
# Whole pipelines side by side on the same frames (issue: "the yolov8 pipeline at least as fast
# as the apriltag decimate-1 pipeline on the same frames, while finding more markers"), with the
# replay protocol of cli/bench/replay_loop.sh:
#   1. the sim renders held-out test flights (seeds 3000x, never used in training) into ROS
#      bags, once: raw colour frames, camera_info, ground truth;
#   2. each pipeline (pipelines/bench/replay_*.yaml: bag -> detector -> epnp -> butterworth ->
#      csv) replays every bag, REPEAT times, the pipelines interleaved run by run;
#   3. a table: median FPS over the repeats, detections, valid poses, ATE against the bag's
#      ground truth.
#
#   plugins/detectors/yolov8/tools/bench_pipelines.sh [OUT_DIR] [REPEAT]   (default out/bench_pipelines 3)
#
# Environment: YOLOTAG_BIN (default build/bin), DURATION_S (seconds per flight, default 20),
# PIPELINES (pipelines/bench/replay_NAME.yaml names, default "apriltag_d1 yolov8"; e.g.
# "apriltag_d1 yolov8 yolov8_agnostic"; each is compared with apriltag_d1's FPS).
# The bags are kept in OUT_DIR and reused.
set -euo pipefail
cd "$(dirname "$0")/../../../.."
OUT=${1:-out/bench_pipelines}
REPEAT=${2:-3}
BIN=${YOLOTAG_BIN:-build/bin}
source cli/bench/replay_loop.sh
bench_record "$OUT" "$BIN"
results="$OUT/results.jsonl"
read -r -a PIPES <<<"${PIPELINES:-apriltag_d1 yolov8}"
bench_replay "$OUT" "$BIN" "$REPEAT" "$results" "${PIPES[@]}"

/usr/bin/python3 - "$results" "${PIPES[@]}" <<'PY'
import json, statistics, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
keys = sorted({(r["preset"], r["trajectory"]) for r in rows}, key=lambda k: (k[0] != "paper", k[1]))
print("| flight | pipeline | frames | FPS (median of %d) | detector ms (median) | detections | valid poses | ATE 3-D cm |"
      % max(r["repeat"] for r in rows))
print("| --- | --- | --- | --- | --- | --- | --- | --- |")
pipes = sys.argv[2:]
ratios = {p: [] for p in pipes if p != "apriltag_d1"}
for k in keys:
    fps = {}
    for p in pipes:
        rs = [r for r in rows if (r["preset"], r["trajectory"]) == k and r["pipeline"] == p]
        if not rs:
            continue
        fps[p] = statistics.median(r["fps"] for r in rs)
        print("| %s %s | %s | %d | %.1f | %.1f | %d | %d | %.2f |" % (
            k[0], k[1], p, rs[0]["frames"], fps[p], statistics.median(r["detector_median_ms"] for r in rs),
            rs[0]["detections"], rs[0]["valid_poses"], 100 * rs[0]["ate_3d"]))
    for p in ratios:
        if p in fps and "apriltag_d1" in fps:
            ratios[p].append(fps[p] / fps["apriltag_d1"])
for p, r in ratios.items():
    if r:
        print("\n%s / apriltag_d1 FPS per flight: " % p + ", ".join("%.2f" % x for x in r))
PY
