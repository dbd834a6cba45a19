#!/bin/bash
# The measurements behind docs/model.md: the apriltag detector and the yolov8 detector (hybrid
# and pure network, at several input sizes) side by side on the same rendered frames of the
# held-out test flights (seeds 3000x, never used in training or validation), for the paper and
# the hard preset on both eights.
#   plugins/detectors/yolov8/tools/run_benchmarks.sh [OUT.jsonl] [FRAMES_PER_FLIGHT] [SPLIT]
# SPLIT: test (default, seeds 30001..) or val (seeds 20001.., for choosing thresholds).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../../.." && pwd)
OUT=${1:-$ROOT/plugins/detectors/yolov8/bench/results.jsonl}
N=${2:-100}
SPLIT=${3:-test}
BASE=$([ "$SPLIT" = val ] && echo 20001 || echo 30001)
MODEL=${MODEL:-$ROOT/plugins/detectors/yolov8/models/yolotag_n.onnx}
AGNOSTIC=${AGNOSTIC:-$ROOT/plugins/detectors/yolov8/models/yolotag_agnostic.onnx}
# DETSET=agnostic: the class-agnostic model beside apriltag and the lab model's default (hybrid, 320x192).
DETSET=${DETSET:-lab}
BENCH=$ROOT/build/bin/yolov8-bench
PIPE=$ROOT/plugins/detectors/yolov8/train/sim_dataset.yaml
mkdir -p "$(dirname "$OUT")"
DETS=(
  --detector "apriltag_d1={plugin: apriltag, decimate: 1, threads: 2}"
  --detector "apriltag_d2={plugin: apriltag, decimate: 2, threads: 2}"
  --detector "yolov8_hybrid_448={plugin: yolov8, model: $MODEL, input_size: [448, 256], threads: 2}"
  --detector "yolov8_hybrid_384={plugin: yolov8, model: $MODEL, input_size: [384, 224], threads: 2}"
  --detector "yolov8_hybrid_352={plugin: yolov8, model: $MODEL, input_size: [352, 224], threads: 2}"
  --detector "yolov8_hybrid_320={plugin: yolov8, model: $MODEL, input_size: [320, 192], threads: 2}"
  --detector "yolov8_pure_448={plugin: yolov8, model: $MODEL, input_size: [448, 256], decode: false, threads: 2}"
  --detector "yolov8_pure_384={plugin: yolov8, model: $MODEL, input_size: [384, 224], decode: false, threads: 2}"
  --detector "yolov8_pure_320={plugin: yolov8, model: $MODEL, input_size: [320, 192], decode: false, threads: 2}"
  --detector "yolov8_boxcorners_384={plugin: yolov8, model: $MODEL, input_size: [384, 224], decode: false, refine: false, corners: box, threads: 2}"
)
if [ "$DETSET" = agnostic ]; then
  DETS=(
    --detector "apriltag_d1={plugin: apriltag, decimate: 1, threads: 2}"
    --detector "apriltag_d2={plugin: apriltag, decimate: 2, threads: 2}"
    --detector "yolov8_hybrid_320={plugin: yolov8, model: $MODEL, input_size: [320, 192], threads: 2}"
    --detector "agnostic_448={plugin: yolov8, model: $AGNOSTIC, input_size: [448, 256], threads: 2}"
    --detector "agnostic_448_c02={plugin: yolov8, model: $AGNOSTIC, input_size: [448, 256], confidence: 0.2, threads: 2}"
    --detector "agnostic_320={plugin: yolov8, model: $AGNOSTIC, input_size: [320, 192], threads: 2}"
    --detector "agnostic_448_bitread={plugin: yolov8, model: $AGNOSTIC, input_size: [448, 256], soft_read: false, threads: 2}"
    --detector "agnostic_448_map={plugin: yolov8, model: $AGNOSTIC, input_size: [448, 256], read_map_codes: true, threads: 2}"
    --detector "agnostic_448_blurred={plugin: yolov8, model: $AGNOSTIC, input_size: [448, 256], blurred_read: true, threads: 2}"
    --detector "agnostic_448_map_blurred={plugin: yolov8, model: $AGNOSTIC, input_size: [448, 256], read_map_codes: true, blurred_read: true, threads: 2}"
  )
fi
i=0
for preset in paper hard; do
  for traj in spiral_eight rect_eight; do
    seed=$((BASE + i)); i=$((i + 1))
    # One lap at a rate that gives about N frames (spiral 37 s, rect 48 s per lap at 0.4 m/s).
    lap=$([ $traj = spiral_eight ] && echo 37 || echo 48)
    fps=$(python3 -c "print(max(1.0, round($N / $lap, 3)))")
    echo "== $SPLIT $preset $traj seed $seed fps $fps" >&2
    "$BENCH" "$PIPE" --set source.preset=$preset --set source.trajectory=$traj --set source.seed=$seed \
      --set source.texture_seed=$seed --set source.fps=$fps --frames "$N" --label "$SPLIT/$preset/$traj" \
      --json "$OUT" "${DETS[@]}"
  done
done
