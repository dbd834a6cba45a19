#!/usr/bin/python3
"""Puts the two yolotag-ab runs of run_table1.sh (OUT/spiral_eight, OUT/rect_eight) into the
layout of the paper's Table 1, next to the paper's own numbers.

    make_table1.py OUT > OUT/table1.md
"""
import json
import math
import sys
from pathlib import Path

# Table 1 of the paper (distances in metres; real flights, Vicon ground truth, i7 + Quadro P2200).
# Kept as text: the paper's own digits.
PAPER = [
    ("YoloTag (paper)", "0.2464", "0.4404", "2.16", "2.064", "55"),
    ("AprilTag, CPU C++ (paper)", "0.386", "0.384", "2.18", "2.10", "24"),
    ("DeepTag, SSD MobileNet (paper)", "0.968", "0.9177", "2.3832", "2.276", "3"),
]


def cell(summary, key, fmt):
    s = summary.get(key) or {}
    mean, std, n = s.get("mean"), s.get("std"), s.get("n", 0)
    if mean is None or n == 0:
        return "n/a"
    out = fmt.format(mean)
    if std is not None and n >= 2 and not math.isnan(std):
        out += " ± " + fmt.format(std)
    return out


def stage_ms(cfg, stage):
    """Median time per frame of one stage, mean over the configuration's runs."""
    vals = []
    for r in cfg["runs"]:
        for s in (r.get("stats") or {}).get("stages", []):
            if s.get("stage") == stage and s.get("median_ms") is not None:
                vals.append(s["median_ms"])
    return sum(vals) / len(vals) if vals else None


def main(out):
    out = Path(out)
    runs = {t: json.loads((out / t / "results.json").read_text()) for t in ("spiral_eight", "rect_eight")}
    names = [c["name"] for c in runs["spiral_eight"]["configurations"]]
    by = {t: {c["name"]: c["summary"] for c in r["configurations"]} for t, r in runs.items()}
    repeat = runs["spiral_eight"].get("repeat")
    print(f"Simulated lab, {repeat} seeds per configuration, mean ± std; align "
          f"{runs['spiral_eight']['align']}; x-y (2-D) curve distances, metres.\n")
    print("| pipeline | Hausdorff spiral | Hausdorff rect | Fréchet spiral | Fréchet rect | ATE spiral | ATE rect "
          "| availability spiral | availability rect | FPS spiral | FPS rect |")
    print("|---|" + "---:|" * 10)
    for n in names:
        s, r = by["spiral_eight"].get(n, {}), by["rect_eight"].get(n, {})
        print(f"| {n} | {cell(s, 'hausdorff_2d', '{:.4f}')} | {cell(r, 'hausdorff_2d', '{:.4f}')} "
              f"| {cell(s, 'frechet_2d', '{:.4f}')} | {cell(r, 'frechet_2d', '{:.4f}')} "
              f"| {cell(s, 'ate_rmse_2d', '{:.4f}')} | {cell(r, 'ate_rmse_2d', '{:.4f}')} "
              f"| {cell(s, 'availability', '{:.3f}')} | {cell(r, 'availability', '{:.3f}')} "
              f"| {cell(s, 'fps', '{:.1f}')} | {cell(r, 'fps', '{:.1f}')} |")
    for name, hs, hr, fs, fr, fps in PAPER:
        print(f"| {name} | {hs} | {hr} | {fs} | {fr} | — | — | — | — | {fps} | {fps} |")
    print("\nFPS above is the whole pipeline, simulator rendering included. Time per frame of the stages "
          "(median, mean over seeds; the paper's FPS is closest to 1000 / (detector + solver)):\n")
    print("| pipeline | trajectory | detector [ms] | solver [ms] | filter [ms] | 1000 / (detector + solver) |")
    print("|---|---|---:|---:|---:|---:|")
    for t, r in runs.items():
        for c in r["configurations"]:
            d, so, fi = stage_ms(c, "detector"), stage_ms(c, "solver"), stage_ms(c, "filter")
            rate = 1000.0 / (d + so) if d is not None and so is not None and d + so > 0 else None
            f = lambda v, p=3: "n/a" if v is None else f"{v:.{p}f}"
            print(f"| {c['name']} | {t} | {f(d, 2)} | {f(so, 2)} | {f(fi)} | {f(rate, 1)} |")
    print("\n3-D curve distances and ATE (metres):\n")
    print("| pipeline | Hausdorff 3-D spiral | Hausdorff 3-D rect | Fréchet 3-D spiral | Fréchet 3-D rect "
          "| ATE 3-D spiral | ATE 3-D rect | yaw RMSE spiral [deg] | yaw RMSE rect [deg] |")
    print("|---|" + "---:|" * 8)
    for n in names:
        s, r = by["spiral_eight"].get(n, {}), by["rect_eight"].get(n, {})
        print(f"| {n} | {cell(s, 'hausdorff_3d', '{:.4f}')} | {cell(r, 'hausdorff_3d', '{:.4f}')} "
              f"| {cell(s, 'frechet_3d', '{:.4f}')} | {cell(r, 'frechet_3d', '{:.4f}')} "
              f"| {cell(s, 'ate_rmse_3d', '{:.4f}')} | {cell(r, 'ate_rmse_3d', '{:.4f}')} "
              f"| {cell(s, 'yaw_rmse_deg', '{:.2f}')} | {cell(r, 'yaw_rmse_deg', '{:.2f}')} |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/ab/table1")
