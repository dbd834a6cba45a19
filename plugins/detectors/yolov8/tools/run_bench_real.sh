#!/bin/bash
# Benchmark (c) of docs/model.md: the apriltag detector (decimate 1 and 2) and the yolov8
# detector side by side on the frozen set of real photographs (bench/real: 30 photographs of
# three sources, 141 tag36h11 markers labelled by libapriltag and checked by hand, never trained
# on; bench/real/README.md), scored by tools/yolov8_bench_images.cpp. The agnostic model runs at
# its sidecar's 448x256 and at larger inputs: these photographs are 640-1056 px wide, and how
# much of them the network sees decides what it finds.
#   plugins/detectors/yolov8/tools/run_bench_real.sh [OUT.jsonl] [LABEL] [-- extra yolov8-bench-images options]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../../.." && pwd)
OUT=${1:-$ROOT/plugins/detectors/yolov8/bench/results_real.jsonl}
LABEL=${2:-real_photographs}
shift $(( $# < 2 ? $# : 2 ))
[ "${1:-}" = "--" ] && shift
MODEL=${MODEL:-$ROOT/plugins/detectors/yolov8/models/yolotag_agnostic.onnx}
LAB=$ROOT/plugins/detectors/yolov8/models/yolotag_n.onnx
mkdir -p "$(dirname "$OUT")"
"$ROOT/build/bin/yolov8-bench-images" "$ROOT/plugins/detectors/yolov8/bench/real" --families tag36h11 \
  --json "$OUT" --label "$LABEL" "$@" \
  --detector "apriltag_d1={plugin: apriltag, family: FAMILY, decimate: 1, threads: 2}" \
  --detector "apriltag_d2={plugin: apriltag, family: FAMILY, decimate: 2, threads: 2}" \
  --detector "lab_320={plugin: yolov8, model: $LAB, keep_unknown_ids: true, threads: 2}" \
  --detector "agnostic_448={plugin: yolov8, model: $MODEL, family: FAMILY, threads: 2}" \
  --detector "agnostic_448_c02={plugin: yolov8, model: $MODEL, family: FAMILY, confidence: 0.2, threads: 2}" \
  --detector "agnostic_640={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [640, 384], threads: 2}" \
  --detector "agnostic_800={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [800, 544], threads: 2}" \
  --detector "agnostic_1056={plugin: yolov8, model: $MODEL, family: FAMILY, input_size: [1056, 800], threads: 2}" \
  --detector "agnostic_448_blurred={plugin: yolov8, model: $MODEL, family: FAMILY, blurred_read: true, threads: 2}"
