#!/bin/bash
# Accuracy of the classic path in the sim: every sim_apriltag pipeline variant, both eights,
# several seeds, scored by yolotag-eval against the sim's ground truth (no alignment: the
# world frame is known). Prints one line per run and the mean per variant.
#   plugins/detectors/apriltag/bench/eval_sim_accuracy.sh [BUILD_DIR] [SEEDS...]
# Needs the sim source plugin and yolotag-eval in BUILD_DIR (default build). VARIANTS and
# TRAJECTORIES (space-separated) narrow the runs, e.g. VARIANTS=_none TRAJECTORIES=rect_eight.
set -euo pipefail
root=$(cd "$(dirname "$0")/../../../.." && pwd)
build=${1:-$root/build}
shift || true
seeds=${*:-0 1 2}
out=$root/out/classic_accuracy
mkdir -p "$out"
summary=$out/summary.tsv
printf "pipeline\tseed\tframes\tvalid\tate3d_m\tate2d_m\tyaw_deg\thausdorff3d_m\tfrechet3d_m\trecall\tfps\n" > "$summary"
for variant in ${VARIANTS-"" _ippe _none}; do
  for traj in ${TRAJECTORIES:-spiral_eight rect_eight}; do
    name=sim_apriltag_${traj}${variant}
    for seed in $seeds; do
      dir=$out/$name/seed$seed
      mkdir -p "$dir"
      "$build/bin/yolotag-run" "$root/pipelines/$name.yaml" --set source.seed="$seed" \
        --set sinks.0.path="$dir/poses.csv" --set sinks.0.detections_path="$dir/detections.csv" \
        --set sinks.0.gt_markers_path="$dir/gt_markers.csv" --stats-json "$dir/stats.json" > "$dir/run.log" 2>&1
      "$build/bin/yolotag-eval" "$dir/poses.csv" --json --detections "$dir/detections.csv" \
        --gt-markers "$dir/gt_markers.csv" > "$dir/eval.json"
      /usr/bin/python3 - "$dir" "$name" "$seed" >> "$summary" <<'PY'
import json, sys
d, name, seed = sys.argv[1:]
e = json.load(open(d + "/eval.json"))
s = json.load(open(d + "/stats.json"))
r = lambda v: round(v, 4) if isinstance(v, float) else v
det = e.get("detection", {})
print("\t".join(str(r(v)) for v in [name, seed, s.get("frames"), e.get("availability"),
      e.get("ate_rmse_3d"), e.get("ate_rmse_2d"), e.get("yaw_rmse_deg"), e.get("hausdorff_3d"),
      e.get("frechet_3d"), det.get("recall"), round(s.get("fps", 0), 1)]))
PY
      tail -1 "$summary"
    done
  done
done
