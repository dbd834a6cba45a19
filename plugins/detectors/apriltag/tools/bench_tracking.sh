#!/usr/bin/env bash
# apriltag's map-guided tracking against its full-frame search, whole pipelines on the same
# frames, with the replay protocol of cli/bench/replay_loop.sh (the flights and bags of
# plugins/detectors/yolov8/tools/bench_pipelines.sh, shared when present):
#   1. the held-out recorded flights (seeds 30001-30004: both presets, both eights);
#   2. each pipeline replays every bag REPEAT times, the pipelines alternating run by run:
#      apriltag_d1 (full frame, decimate 1: the anchor), apriltag_d2 (decimate 2),
#      apriltag_track (track: true, decimate 1 where it searches the whole frame);
#   3. a table (cli/bench/tracking_table.py: median FPS and CPU ms per frame over the repeats, ratios to
#      the anchor, detections, valid poses, recall, ATE, frames tracked), the JSON lines behind
#      it, and a figure (plot_tracking_bench.py).
# The yolov8 detector's tracking is benchmarked by plugins/detectors/yolov8/tools/bench_tracking.sh.
#
#   plugins/detectors/apriltag/tools/bench_tracking.sh [OUT_DIR] [REPEAT]   (default out/bench_pipelines 3)
#
# Environment: YOLOTAG_BIN (default build/bin), DURATION_S (seconds per flight, default 20),
# PIPES (default "apriltag_d1 apriltag_d2 apriltag_track"; also apriltag_track_nomiss: tracking
# without the whole-frame search after a miss), RESULTS (default OUT_DIR/tracking_results.jsonl,
# overwritten), FIGURE (default OUT_DIR/tracking_bench.png).
set -euo pipefail
cd "$(dirname "$0")/../../../.."
out=${1:-out/bench_pipelines}
read -r -a pipes <<<"${PIPES:-apriltag_d1 apriltag_d2 apriltag_track}"
source cli/bench/replay_loop.sh
bench_tracking "$out" "${YOLOTAG_BIN:-build/bin}" "${2:-3}" "${RESULTS:-$out/tracking_results.jsonl}" \
  "${FIGURE:-$out/tracking_bench.png}" "${pipes[@]}"
