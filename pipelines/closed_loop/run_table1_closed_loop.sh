#!/usr/bin/env bash
# Table 1 as the paper measured it: each method's pose steers the simulated Bebop2 (sim source,
# dynamics: closed_loop) along each eight through the `controller` sink, and the TRUE flown
# path is scored against the reference (score_flight.py: Hausdorff, discrete Frechet, ATE, max
# deviation, beside the localisation error). One table (OUT/table1_closed_loop.md) and one
# plot per configuration (flown vs reference, every seed: OUT/plots/).
#
#   pipelines/closed_loop/run_table1_closed_loop.sh [OUT]     (default OUT: out/closed_loop/table1)
#
# Environment (defaults: the whole grid):
#   YOLOTAG_CL_PIPELINES  names in pipelines/closed_loop/ (default: every *.yaml there)
#   YOLOTAG_CL_TRAJECTORIES  (default "spiral_eight rect_eight")
#   YOLOTAG_CL_SEEDS         (default "1 2 3")
#   YOLOTAG_CL_PRESETS       (default "paper hard")
#   YOLOTAG_BIN              folder of yolotag-run and yolotag-eval (default build/bin)
# A flight already scored in OUT is not flown again (delete its folder to redo it).
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-out/closed_loop/table1}
BIN=${YOLOTAG_BIN:-build/bin}
PLUGINS=$BIN/../lib/yolotag/plugins
if [ -n "${YOLOTAG_CL_PIPELINES:-}" ]; then
  read -r -a names <<<"$YOLOTAG_CL_PIPELINES"
else
  names=()
  # The sim-source flights only (bebop_sim_*.yaml flies yolotag-bebop-sim: run_bebop_loop.sh).
  for f in pipelines/closed_loop/*.yaml; do
    grep -q 'dynamics: closed_loop' "$f" && names+=("$(basename "$f" .yaml)")
  done
fi
read -r -a trajectories <<<"${YOLOTAG_CL_TRAJECTORIES:-spiral_eight rect_eight}"
read -r -a seeds <<<"${YOLOTAG_CL_SEEDS:-1 2 3}"
read -r -a presets <<<"${YOLOTAG_CL_PRESETS:-paper hard}"

mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)  # the pipelines resolve relative paths from their own folder
for name in "${names[@]}"; do
  if [[ $name == yolov8* ]] && [ ! -e "$PLUGINS/yolotag_detector_yolov8.so" ]; then
    echo "run_table1_closed_loop: no yolov8 detector plugin: $name skipped" >&2
    continue
  fi
  for preset in "${presets[@]}"; do
    for trajectory in "${trajectories[@]}"; do
      for seed in "${seeds[@]}"; do
        dir="$OUT/runs/$name/$preset/$trajectory/seed$seed"
        [ -e "$dir/score.json" ] && continue
        mkdir -p "$dir"
        echo "run_table1_closed_loop: $name $preset $trajectory seed $seed" >&2
        # A flight that fails (the drone leaves the room) is scored as far as it got.
        "$BIN/yolotag-run" "pipelines/closed_loop/$name.yaml" \
          --set "source.preset=$preset" --set "source.seed=$seed" --set "sinks.0.trajectory=$trajectory" \
          --set "sinks.0.log_path=$dir/controller.csv" --set "sinks.1.path=$dir/poses.csv" \
          --stats-json "$dir/stats.json" >"$dir/run.log" 2>&1 || echo "  (yolotag-run exit $?: see $dir/run.log)" >&2
        /usr/bin/python3 pipelines/closed_loop/score_flight.py "$dir/poses.csv" --controller-log "$dir/controller.csv" \
          --eval "$BIN/yolotag-eval" --json "$dir/score.json" >/dev/null
      done
    done
  done
done
/usr/bin/python3 pipelines/closed_loop/make_table1_closed_loop.py "$OUT" --paired "$BIN/yolotag-paired" >"$OUT/table1_closed_loop.md"
cat "$OUT/table1_closed_loop.md"
