#!/usr/bin/python3
"""The blurred read (docs/model.md, "the likelihood read") as pictures: recall on the frozen
generalisation set (b) by blur, apriltag decimate 1 against the agnostic model without and with
`blurred_read: true` (with what decoding reads through the true corners on the blurred frames),
and the hard lab bag flights' poses: valid poses and ATE per pipeline, with each one's frame rate
against apriltag decimate 1.

    /usr/bin/python3 plugins/detectors/yolov8/tools/plot_blurred_read.py \\
        [bench/results_blurred_read.jsonl] [bench/results_pipelines_blurred_read.jsonl] [OUT.png]
"""
import json
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
BENCH = os.path.join(HERE, "..", "bench")
ROOT = os.path.join(HERE, "..", "..", "..", "..")
# Through the true corners of (b)'s 224 blurred markers (train/gen/blurred_read.py).
TRUE_CORNERS = {"soft read": 0.612, "likelihood": 0.879}
BINS = ["motion<0.5", "motion0.5-3", "motion3-6", "motion>6", "defocus<1", "defocus>=1", "blurred"]
DETECTORS = {"apriltag_d1": "apriltag decimate 1", "agnostic_448": "agnostic (default)",
             "agnostic_448_blurred": "agnostic, blurred_read: true"}
PIPES = {"apriltag_d1": "apriltag d1", "yolov8_agnostic": "agnostic", "yolov8_agnostic_blurred": "agnostic, blurred read"}


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else os.path.join(BENCH, "results_blurred_read.jsonl")
    pipes = sys.argv[2] if len(sys.argv) > 2 else os.path.join(BENCH, "results_pipelines_blurred_read.jsonl")
    out = sys.argv[3] if len(sys.argv) > 3 else os.path.join(ROOT, "docs", "images", "yolov8_blurred_read.png")
    rows = [json.loads(line) for line in open(results)]
    gen = {r["detector"]: r for r in rows if r.get("label") == "blurred_read" and r.get("gt") == 541}
    missing = [d for d in DETECTORS if d not in gen]
    if missing:
        raise SystemExit(f"{results}: no (b) rows (label blurred_read, 541 markers) for {', '.join(missing)}")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.8), gridspec_kw={"width_ratios": [1.25, 1]})
    w = 0.26
    for k, (det, name) in enumerate(DETECTORS.items()):
        by = gen[det]["recall_by"]
        vals = [by[b]["tp"] / by[b]["gt"] for b in BINS]
        xs = [i + (k - 1) * w for i in range(len(BINS))]
        ax1.bar(xs, vals, w, label=name)
    i_bl = BINS.index("blurred")
    for (name, v), style in zip(TRUE_CORNERS.items(), ["--", ":"]):
        ax1.hlines(v, i_bl - 1.5 * w, i_bl + 1.5 * w, colors="k", linestyles=style)
        ax1.text(i_bl + 1.6 * w, v, f"{name}\nthrough true corners", va="center", fontsize=7)
    n = {b: gen["agnostic_448"]["recall_by"][b]["gt"] for b in BINS}
    ax1.set_xticks(range(len(BINS)))
    ax1.set_xticklabels([f"{b}\n({n[b]})" for b in BINS], fontsize=8)
    ax1.set_xlim(-0.6, len(BINS) + 0.4)
    ax1.set_ylim(0, 1.05)
    ax1.set_ylabel("recall (right id)")
    ax1.set_title("(b) generalisation set by blur (px; markers)")
    ax1.legend(fontsize=8, loc="upper left", ncol=3)

    prow = [json.loads(line) for line in open(pipes)]
    flights = [("hard", "spiral_eight"), ("hard", "rect_eight")]
    med = {}
    for f in flights:
        for p in PIPES:
            rs = [r for r in prow if (r["preset"], r["trajectory"]) == f and r["pipeline"] == p]
            if not rs:
                raise SystemExit(f"{pipes}: no rows for {p} on {f[0]} {f[1]}")
            med[f, p] = (statistics.median(r["fps"] for r in rs), rs[0]["valid_poses"], 100 * rs[0]["ate_3d"])
    for k, p in enumerate(PIPES):
        xs = [i + (k - 1) * w for i in range(len(flights))]
        ates = [med[f, p][2] for f in flights]
        ax2.bar(xs, ates, w, label=PIPES[p])
        for x, f in zip(xs, flights):
            fps, poses, ate = med[f, p]
            ratio = fps / med[f, "apriltag_d1"][0]
            ax2.text(x, ate + 0.2, f"{poses} poses\n{ratio:.2f}x FPS", ha="center", fontsize=7)
    ax2.set_xticks(range(len(flights)))
    ax2.set_xticklabels([f"{a} {b.replace('_', ' ')}" for a, b in flights])
    ax2.set_ylabel("ATE 3-D (cm)")
    ax2.set_ylim(0, 15.5)
    ax2.set_title("hard lab bag flights: whole pipelines")
    ax2.legend(fontsize=8, loc="upper center", ncol=3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
