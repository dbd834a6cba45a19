#!/usr/bin/env python3
"""Table 1, closed loop: collects run_table1_closed_loop.sh's scored flights (OUT/runs/<pipeline>/
<preset>/<trajectory>/seed<N>/score.json) into one Markdown table (mean and worst over the seeds)
and draws, per configuration, the true flown paths of every seed over the reference (x-y, like
the paper's Fig. 3) into OUT/plots/.

  make_table1_closed_loop.py OUT [--paired build/bin/yolotag-paired]
                                     (prints the table; writes OUT/plots/*.png)

The last column compares each pipeline with the same detector's butterworth pipeline (the
paper's filter): the difference of the RMS per-frame tracking error (3-D distance of the flown
position from the reference at the same frame), with its 95 % interval and p, by yolotag-ab's
paired moving-block bootstrap (yolotag-paired; one series per seed). The k-th frame of one
flight's reference-following part is paired with the k-th of the other's, on the frames both
followed; a flight that did not complete is left out of the comparison.
"""
import argparse
import csv
import glob
import json
import math
import os
import subprocess
import sys

# The controller's default geofence: the lab room less 0.3 m (walls, ceiling).
FENCE_MIN = (0.3, 0.45, 0.0)
FENCE_MAX = (5.8, 5.7, 2.14)


def flown(poses):
    with open(poses) as f:
        rows = list(csv.DictReader(f))
    path = [(float(r["gt_x"]), float(r["gt_y"]), float(r["gt_z"])) for r in rows if r["gt_x"]]
    ref = [(float(r["ref_x"]), float(r["ref_y"])) for r in rows if r["ref_x"]]
    follow = [(float(r["gt_x"]), float(r["gt_y"])) for r in rows if r["ref_x"]]
    errors = [math.dist((float(r["gt_x"]), float(r["gt_y"]), float(r["gt_z"])),
                        (float(r["ref_x"]), float(r["ref_y"]), float(r["ref_z"]))) for r in rows if r["ref_x"]]
    return path, follow, ref, errors


def baseline_of(name):
    """The pipeline a row is compared with: the same detector behind the butterworth filter."""
    detector = name.split("_")[0]
    return f"{detector}_butterworth"


def paired_delta(paired, out, preset, trajectory, name, base, runs):
    """yolotag-paired over the seeds both pipelines completed; a table cell."""
    a_runs = {s["_seed"]: s for s in runs.get((preset, trajectory, base), []) if s.get("completed")}
    b_runs = {s["_seed"]: s for s in runs.get((preset, trajectory, name), []) if s.get("completed")}
    seeds = sorted(set(a_runs) & set(b_runs))
    if not seeds:
        return "—"
    args = [paired]
    for seed in seeds:
        ea, eb = a_runs[seed]["_errors"], b_runs[seed]["_errors"]
        n = min(len(ea), len(eb))
        for tag, e, who in (("a", ea, base), ("b", eb, name)):
            path = os.path.join(out, "runs", who, preset, trajectory, seed, "tracking_error.txt")
            with open(path, "w") as f:
                f.write("# per-frame tracking error (m), the first %d followed frames\n" % n)
                f.writelines(f"{v:.6f}\n" for v in e[:n])
            args += [f"--{tag}", path]
    r = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    verdict = "**significant**" if r["significant"] else "not significant"
    p = "p < 0.001" if r["p_value"] < 0.001 else f"p = {r['p_value']:.3f}"
    return (f"{100 * r['diff']:+.2f} [{100 * r['ci_low']:+.2f}, {100 * r['ci_high']:+.2f}], {p}, {verdict}"
            + ("" if len(seeds) == 3 else f" (seeds {','.join(x[4:] for x in seeds)})"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--paired", default=os.path.join(os.path.dirname(__file__), "../../build/bin/yolotag-paired"))
    a = ap.parse_args()
    out = a.out
    runs = {}
    for js in sorted(glob.glob(os.path.join(out, "runs", "*", "*", "*", "seed*", "score.json"))):
        parts = js.split(os.sep)
        name, preset, trajectory, seed = parts[-5], parts[-4], parts[-3], parts[-2]
        with open(js) as f:
            score = json.load(f)
        path, follow, ref, errors = flown(os.path.join(os.path.dirname(js), "poses.csv"))
        score["left_fence"] = any(not all(lo <= p[i] <= hi for i, (lo, hi) in enumerate(zip(FENCE_MIN, FENCE_MAX)))
                                  for p in path)
        score["_follow"], score["_ref"], score["_seed"], score["_errors"] = follow, ref, seed, errors
        runs.setdefault((preset, trajectory, name), []).append(score)

    print("Table 1, closed loop: the true flown path against the reference, simulated Bebop2 "
          "(sim source, dynamics: closed_loop), per configuration mean over the seeds (worst in "
          "brackets), centimetres.\n")
    print("| preset | trajectory | pipeline | seeds | tracking Hausdorff | tracking Fréchet | tracking ATE | "
          "max deviation | localisation ATE | completed | failsafe landings | left geofence | "
          "Δ tracking RMSE vs the detector's butterworth (95 % CI) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (preset, trajectory, name), scores in sorted(runs.items()):
        def cell(key):
            vals = [100 * s[key] for s in scores if s[key] is not None]
            if not vals:
                return "—"
            return f"{sum(vals) / len(vals):.1f} ({max(vals):.1f})" + ("" if len(vals) == len(scores) else f" [{len(vals)} flew]")
        completed = sum(1 for s in scores if s.get("completed"))
        failsafes = [s["failsafe"] for s in scores if s.get("failsafe")]
        left = sum(1 for s in scores if s["left_fence"])
        print(f"| {preset} | {trajectory} | {name} | {','.join(s['_seed'][4:] for s in scores)} | "
              f"{cell('tracking_hausdorff_m')} | {cell('tracking_frechet_m')} | {cell('tracking_ate_m')} | "
              f"{cell('tracking_max_m')} | {cell('localisation_ate_m')} | {completed}/{len(scores)} | "
              f"{len(failsafes)}{' (' + failsafes[0] + ')' if failsafes else ''} | {left} | "
              f"{'reference' if name == baseline_of(name) else paired_delta(a.paired, out, preset, trajectory, name, baseline_of(name), runs)} |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plots = os.path.join(out, "plots")
    os.makedirs(plots, exist_ok=True)
    for (preset, trajectory, name), scores in sorted(runs.items()):
        if not any(s["_follow"] for s in scores):
            continue  # no seed flew the reference (a failsafe before it): the table says which
        fig, ax = plt.subplots(figsize=(5.2, 5.4))
        ref = next((s["_ref"] for s in scores if s["_ref"]), [])
        ax.plot([p[0] for p in ref], [p[1] for p in ref], "k--", lw=1.2, label="reference")
        for s in scores:
            f = s["_follow"]
            h = s["tracking_hausdorff_m"]
            ax.plot([p[0] for p in f], [p[1] for p in f], lw=0.9,
                    label=f"flown, {s['_seed']} " + (f"(H {100 * h:.1f} cm)" if h is not None else f"(did not fly: {s.get('failsafe')})"))
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m), marker wall at y = 6")
        ax.set_title(f"{name}, {trajectory}, {preset}", fontsize=10)
        ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, frameon=False)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(plots, f"{preset}_{trajectory}_{name}.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
