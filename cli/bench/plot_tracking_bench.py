#!/usr/bin/env python3
"""The figure of both bench_tracking.sh (apriltag's variants; yolov8 against apriltag): per flight, each pipeline's CPU time per frame (whole
process, median over the repeats) and its detections as ratios to the full-frame decimate-1
anchor's, and its ATE. Wall-clock FPS is left to the table: on a shared machine it follows the
load of the moment more than the pipeline.

    plot_tracking_bench.py RESULTS.jsonl OUT.png
"""
import json
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

rows = [json.loads(l) for l in open(sys.argv[1])]
keys = sorted({(r["preset"], r["trajectory"]) for r in rows}, key=lambda k: (k[0] != "paper", k[1]))
pipes = [p for p in ["apriltag_d1", "apriltag_d2", "apriltag_track", "apriltag_track_nomiss", "yolov8", "yolov8_track"]
         if any(r["pipeline"] == p for r in rows)]
labels = {"apriltag_d1": "apriltag, full frame, decimate 1 (anchor)", "apriltag_d2": "apriltag, full frame, decimate 2",
          "apriltag_track": "apriltag, tracking", "apriltag_track_nomiss": "apriltag, tracking, no whole frame after a miss",
          "yolov8": "yolov8, full frame", "yolov8_track": "yolov8, tracking"}


def med(k, p, field):
    rs = [r[field] for r in rows if (r["preset"], r["trajectory"]) == k and r["pipeline"] == p]
    return statistics.median(rs) if rs else float("nan")


fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
width = 0.8 / len(pipes)
x = range(len(keys))
for i, p in enumerate(pipes):
    xs = [j + (i - (len(pipes) - 1) / 2) * width for j in x]
    axes[0].bar(xs, [med(k, "apriltag_d1", "cpu_ms_per_frame") / med(k, p, "cpu_ms_per_frame") for k in keys], width,
                label=labels[p])
    axes[1].bar(xs, [med(k, p, "detections") / med(k, "apriltag_d1", "detections") for k in keys], width,
                label=labels[p])
    axes[2].bar(xs, [1000 * med(k, p, "ate_3d") for k in keys], width, label=labels[p])
names = ["%s\n%s" % k for k in keys]
for ax, title in zip(axes, ["anchor's CPU ms per frame / CPU ms per frame", "detections / anchor's detections",
                            "ATE 3-D (mm)"]):
    ax.set_xticks(list(x))
    ax.set_xticklabels(names)
    ax.set_title(title)
    ax.grid(axis="y", alpha=0.3)
axes[0].axhline(1.0, color="k", lw=0.8)
axes[1].axhline(1.0, color="k", lw=0.8)
# The ratios are close to 1 unless a detector finds what the anchor cannot (yolov8, hard preset).
axes[1].set_ylim(0.9, max(1.05, 1.1 * axes[1].get_ylim()[1]))
axes[2].set_ylim(0, 1.6 * axes[2].get_ylim()[1])  # room for the legend above the bars
axes[2].legend(fontsize=8, loc="upper left")
fig.suptitle("Map-guided tracking against the full-frame search (whole pipeline, same recorded frames)")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
print("wrote " + sys.argv[2])
