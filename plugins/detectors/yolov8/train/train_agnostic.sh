#!/bin/bash
# Starts, or resumes, the class-agnostic detector's training in the background: one command
# for both (train.py resumes from OUT/last.pt when it exists). It first makes the validation
# chunk and the first training chunk if they are missing (deterministic: the same seeds give
# the same images on any machine), then starts in the background, each at low priority,
#   - the generator, adding training chunks of 500 images to data/agnostic/ (existing chunks
#     are skipped), which the training picks up at each epoch's start, and
#   - the training (torch, 2 threads), checkpointing to
#     plugins/detectors/yolov8/models/training_agnostic/last.pt every 50 iterations / 5 minutes.
# Logs: data/train_agnostic.stdout, data/gen_train.log; progress in the run folder's progress.log.
#
#   bash plugins/detectors/yolov8/train/train_agnostic.sh            # start or resume
#   CHUNKS=40 bash plugins/detectors/yolov8/train/train_agnostic.sh  # how many chunks to make
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../../../.." && pwd)"
PY=/usr/bin/python3
DATA="$ROOT/data/agnostic"
OUT="$ROOT/plugins/detectors/yolov8/models/training_agnostic"
CHUNKS="${CHUNKS:-80}"
mkdir -p "$DATA" "$OUT"
if pgrep -f "train.py --config $HERE/configs/agnostic_w0125_448.yaml" > /dev/null; then
  echo "training already running"; exit 0
fi
cd "$HERE/gen"
"$PY" generate.py --out "$DATA" --split val --count 300 > "$ROOT/data/gen_val.log" 2>&1
if pgrep -f "generate.py --out $DATA --split train" > /dev/null; then
  while [ ! -d "$DATA/train_0000000" ]; do sleep 10; done  # a generator is making the first chunk
else
  "$PY" generate.py --out "$DATA" --split train --start 0 --count 500 > "$ROOT/data/gen_train0.log" 2>&1
  nohup nice -n 10 "$PY" generate.py --out "$DATA" --split train --start 0 --count $((CHUNKS * 500)) --chunk 500 \
    >> "$ROOT/data/gen_train.log" 2>&1 &
fi
cd "$HERE"
nohup nice -n 5 "$PY" train.py --config "$HERE/configs/agnostic_w0125_448.yaml" --out "$OUT" \
  --set "data_glob=[\"$DATA/train_*\"]" --set "val_data=[\"$DATA/val_0000000\"]" \
  >> "$ROOT/data/train_agnostic.stdout" 2>&1 &
echo "training started (pid $!): tail -f $OUT/progress.log"
