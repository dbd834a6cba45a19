#!/usr/bin/env bash
# Fits the closed-loop pipelines' `kalman` block (kalman_tune, maximum likelihood of the
# innovations) on closed-loop flights of seed 0 only: both eights, take-off to landing, flown by
# apriltag_kalman.yaml with the filter's default noise. Seeds 1-3 (the table) are never used.
#
#   pipelines/closed_loop/tune_kalman.sh [OUT]      (default OUT: out/closed_loop/tune)
#
# Prints the filter block (also OUT/kalman_block.yaml) and its seed-0 ATE / Hausdorff of the
# filtered pose against the flown truth.
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-out/closed_loop/tune}
BIN=${YOLOTAG_BIN:-build/bin}
mkdir -p "$OUT"
OUT=$(realpath "$OUT")
records=() gts=()
for trajectory in spiral_eight rect_eight; do
  # The filter's defaults (not the block being fitted) fly the recording.
  "$BIN/yolotag-run" pipelines/closed_loop/apriltag_kalman.yaml --quiet \
    --set source.seed=0 --set "sinks.0.trajectory=$trajectory" \
    --set filter.process_xy=0.5 --set filter.process_z=0.5 --set filter.process_yaw_deg=30 \
    --set filter.covariance_scale=1 \
    --set "filter.record_path=$OUT/$trajectory.rec.csv" \
    --set "sinks.0.log_path=$OUT/$trajectory.controller.csv" \
    --set "sinks.1.path=$OUT/$trajectory.poses.csv" >"$OUT/$trajectory.log" 2>&1
  records+=("$OUT/$trajectory.rec.csv")
  gts+=(--gt "$OUT/$trajectory.poses.csv")
done
"$BIN/kalman_tune" "${records[@]}" "${gts[@]}" --out "$OUT/kalman_block.yaml"
