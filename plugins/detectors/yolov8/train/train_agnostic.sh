#!/bin/bash
# Starts, or resumes, the class-agnostic detector's training in the background: one command
# for both (train.py resumes from OUT/last.pt when it exists). The run: configs/agnostic1_w0125_448.yaml
# (one "marker" class, started from the four-class run's best weights) in models/training_agnostic1;
# RUN=agnostic2_w0125_448 the second one-class run (fine-tuned from the first on more tagStandard41h12,
# models/training_agnostic2), RUN=agnostic3_relu_w0125_448 the ReLU run fine-tuned from that one
# (models/training_agnostic3_relu); RUN=agnostic_w0125_448 resumes the four-class run (models/training_agnostic). It first makes the validation
# chunk and the first training chunk if they are missing (deterministic: the same seeds give
# the same images on any machine), then starts in the background, each at low priority,
#   - the generator, adding training chunks of 500 images to data/agnostic/ (existing chunks
#     are skipped), then chunks in the sim's rooms (gen/sim_rooms.py, when build/bin/yolov8-dataset
#     is built), which the training picks up at each epoch's start, and
#   - the training (torch, 2 threads), checkpointing to the run folder's last.pt every 50
#     iterations / 5 minutes.
# Logs: data/train_agnostic.stdout, data/gen_train.log; progress in the run folder's progress.log.
#
#   bash plugins/detectors/yolov8/train/train_agnostic.sh            # start or resume
#   CHUNKS=40 SIM_CHUNKS=8 bash plugins/detectors/yolov8/train/train_agnostic.sh  # how many chunks to make
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../../../.." && pwd)"
PY=/usr/bin/python3
DATA="$ROOT/data/agnostic"
RUN="${RUN:-agnostic1_w0125_448}"
case "$RUN" in
  agnostic1_w0125_448) OUT="$ROOT/plugins/detectors/yolov8/models/training_agnostic1" ;;
  agnostic2_w0125_448) OUT="$ROOT/plugins/detectors/yolov8/models/training_agnostic2" ;;
  agnostic3_relu_w0125_448) OUT="$ROOT/plugins/detectors/yolov8/models/training_agnostic3_relu" ;;
  agnostic4_cut_w0125_448) OUT="$ROOT/plugins/detectors/yolov8/models/training_agnostic4_cut" ;;
  agnostic_w0125_448) OUT="$ROOT/plugins/detectors/yolov8/models/training_agnostic" ;;
  *) echo "RUN=$RUN: not a run of this script (agnostic1_w0125_448, agnostic2_w0125_448,
     agnostic3_relu_w0125_448, agnostic4_cut_w0125_448 or agnostic_w0125_448)" >&2
     exit 2 ;;
esac
CHUNKS="${CHUNKS:-24}"
SIM_CHUNKS="${SIM_CHUNKS:-8}"
mkdir -p "$DATA" "$OUT"
if pgrep -f "train.py --config $HERE/configs/$RUN.yaml" > /dev/null; then
  echo "training already running"; exit 0
fi
cd "$HERE/gen"
"$PY" generate.py --out "$DATA" --split val --count 300 > "$ROOT/data/gen_val.log" 2>&1
if pgrep -f "generate.py --out $DATA --split train" > /dev/null; then
  while [ ! -d "$DATA/train_0000000" ]; do sleep 10; done  # a generator is making the first chunk
else
  "$PY" generate.py --out "$DATA" --split train --start 0 --count 500 > "$ROOT/data/gen_train0.log" 2>&1
  # the sim's rooms need the C++ build (build/bin/yolov8-dataset); without it only generate.py runs
  SIM="true"
  if [ -x "$ROOT/build/bin/yolov8-dataset" ] && [ "$SIM_CHUNKS" -gt 0 ]; then
    SIM="\"$PY\" sim_rooms.py --out \"$DATA\" --chunks $SIM_CHUNKS"
  fi
  # the second one-class run also has 8 chunks with more tagStandard41h12 (profile train_41h12)
  MORE="true"
  [ "$RUN" = agnostic2_w0125_448 ] || [ "$RUN" = agnostic3_relu_w0125_448 ] || [ "$RUN" = agnostic4_cut_w0125_448 ] && \
    MORE="\"$PY\" generate.py --out \"$DATA\" --split train --start 12000 --count 4000 --chunk 500 --profile train_41h12"
  nohup nice -n 10 bash -c "\"$PY\" generate.py --out \"$DATA\" --split train --start 0 --count $((CHUNKS * 500)) --chunk 500; $MORE; $SIM" \
    >> "$ROOT/data/gen_train.log" 2>&1 &
fi
cd "$HERE"
GLOB="[\"$DATA/train_*\"]"
[ "$RUN" != agnostic_w0125_448 ] && GLOB="[\"$DATA/train_*\", \"$DATA/sim_train_*\"]"
nohup nice -n 5 "$PY" train.py --config "$HERE/configs/$RUN.yaml" --out "$OUT" \
  --set "data_glob=$GLOB" --set "val_data=[\"$DATA/val_0000000\"]" \
  >> "$ROOT/data/train_$RUN.stdout" 2>&1 &
echo "training started (pid $!): tail -f $OUT/progress.log"
