#!/bin/bash
# Benchmark (b) of docs/model.md: the apriltag detector (decimate 1 and 2) and the yolov8
# detector with the class-agnostic model side by side on the frozen generalisation set
# (bench/generalisation: 200 images, 541 markers of four families, never trained on), family by
# family and pooled (tools/yolov8_bench_images.cpp).
#   plugins/detectors/yolov8/tools/run_bench_generalisation.sh [OUT.jsonl] [LABEL]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../../.." && pwd)
OUT=${1:-$ROOT/plugins/detectors/yolov8/bench/results_generalisation.jsonl}
LABEL=${2:-generalisation}
MODEL=${MODEL:-$ROOT/plugins/detectors/yolov8/models/yolotag_agnostic.onnx}
mkdir -p "$(dirname "$OUT")"
"$ROOT/build/bin/yolov8-bench-images" "$ROOT/plugins/detectors/yolov8/bench/generalisation" --json "$OUT" --label "$LABEL" \
  --detector "apriltag_d1={plugin: apriltag, family: FAMILY, decimate: 1, threads: 2}" \
  --detector "apriltag_d2={plugin: apriltag, family: FAMILY, decimate: 2, threads: 2}" \
  --detector "agnostic_448={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [448, 256], threads: 2}" \
  --detector "agnostic_448_c02={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [448, 256], confidence: 0.2, threads: 2}" \
  --detector "agnostic_448_c05={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [448, 256], confidence: 0.5, fallback_confidence: 0.5, threads: 2}" \
  --detector "agnostic_640={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [640, 384], threads: 2}" \
  --detector "agnostic_448_nocode={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [448, 256], read_code: false, threads: 2}" \
  --detector "agnostic_448_bitread={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [448, 256], soft_read: false, threads: 2}" \
  --detector "agnostic_448_blurred={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [448, 256], blurred_read: true, threads: 2}"
