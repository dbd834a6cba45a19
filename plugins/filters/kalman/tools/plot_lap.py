#!/usr/bin/python3
"""One lap, z against time: ground truth, raw EPnP, the causal Butterworth and the causal Kalman
(and the RTS smoother, and the causal Kalman with z free to move), from a yolotag-ab output folder (docs/filters.md).

    /usr/bin/python3 plugins/filters/kalman/tools/plot_lap.py out/ab_kalman/spiral_eight 1 docs/filters_lap_z.png
"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def load(path):
    t, z, gz, x, gx = [], [], [], [], []
    with open(path) as f:
        for r in csv.DictReader(f):
            if r["valid"] != "1" or not r.get("gt_z"):
                continue
            t.append(float(r["t"]))
            z.append(float(r["z"]))
            gz.append(float(r["gt_z"]))
    return t, z, gz


def main():
    folder, seed, out = sys.argv[1], sys.argv[2], sys.argv[3]
    runs = [("apriltag_none", "raw EPnP", "0.6", 0.8),
            ("apriltag_butterworth", "Butterworth causal (order 2, 5 Hz)", "tab:orange", 1.2),
            ("apriltag_kalman_zfree", "Kalman causal, process_z = process_xy", "tab:purple", 1.0),
            ("apriltag_kalman", "Kalman causal (tuned, gated)", "tab:blue", 1.4),
            ("apriltag_kalman_smoother", "Kalman RTS smoother (offline)", "tab:green", 1.0)]
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True,
                                 gridspec_kw={"height_ratios": [3, 2]})
    gt_drawn = False
    for name, label, colour, width in runs:
        t, z, gz = load("%s/runs/%s/seed%s/poses.csv" % (folder, name, seed))
        if not gt_drawn:
            ax.plot(t, [100 * v for v in gz], color="k", lw=1.6, label="ground truth")
            gt_drawn = True
        ax.plot(t, [100 * v for v in z], color=colour, lw=width, label=label)
        bx.plot(t, [100 * (a - b) for a, b in zip(z, gz)], color=colour, lw=width, label=label)
    ax.set_ylabel("z (cm)")
    ax.set_title("%s, seed %s, paper preset: height over one lap" % (folder.rstrip("/").split("/")[-1], seed))
    ax.legend(loc="upper right", fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    bx.set_ylabel("z error (cm)")
    bx.set_xlabel("t (s)")
    bx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
