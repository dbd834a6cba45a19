#!/usr/bin/env bash
# Map-guided tracking against the full-frame search, for both detectors, whole pipelines on the
# same frames, with the replay protocol of cli/bench/replay_loop.sh (the flights and bags of
# bench_pipelines.sh beside it, shared when present):
#   1. the held-out recorded flights (seeds 30001-30004: both presets, both eights);
#   2. each pipeline (pipelines/bench/replay_*.yaml: bag -> detector -> epnp -> butterworth ->
#      csv) replays every bag REPEAT times, the pipelines alternating run by run:
#      apriltag_d1 (full frame, decimate 1: the anchor), apriltag_track (track: true),
#      yolov8 (the network on every frame), yolov8_track (track: true, full_every 10);
#   3. the table (cli/bench/tracking_table.py): median FPS, CPU ms per frame (whole process) and
#      of the detector's thread, ratios to the anchor, detections, recall, valid poses, ATE; and
#      its figure (cli/bench/plot_tracking_bench.py; FIGURE, default OUT_DIR/yolov8_tracking_bench.png).
#
#   plugins/detectors/yolov8/tools/bench_tracking.sh [OUT_DIR] [REPEAT]   (default out/bench_pipelines 3)
#
# Environment: YOLOTAG_BIN (default build/bin), DURATION_S (seconds per flight, default 20),
# PIPES (default "apriltag_d1 apriltag_track yolov8 yolov8_track"), RESULTS (default
# OUT_DIR/yolov8_tracking_results.jsonl, overwritten).
set -euo pipefail
cd "$(dirname "$0")/../../../.."
out=${1:-out/bench_pipelines}
read -r -a pipes <<<"${PIPES:-apriltag_d1 apriltag_track yolov8 yolov8_track}"
source cli/bench/replay_loop.sh
bench_tracking "$out" "${YOLOTAG_BIN:-build/bin}" "${2:-3}" "${RESULTS:-$out/yolov8_tracking_results.jsonl}" \
  "${FIGURE:-$out/yolov8_tracking_bench.png}" "${pipes[@]}"
