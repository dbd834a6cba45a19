#!/usr/bin/python3
"""Plots a training run's learning curve: the logged training loss (and its parts) against
iterations from RUN/progress.log, and the validations (mAP50, mAP50-95, precision, recall,
corner error) from RUN/metrics.jsonl. Writes RUN/learning_curve.png.

    /usr/bin/python3 plot_progress.py ../models/training_agnostic
"""
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    run = sys.argv[1]
    its, loss, parts, ips = [], [], {}, []
    offset, last_it, per_epoch = 0, -1, None
    for line in open(os.path.join(run, "progress.log")):
        m = re.search(r"epoch (\d+) it (\d+)/(\d+) lr \S+ loss (\S+) (.*?) (\S+) img/s", line)
        if not m:
            continue
        ep, it, n = int(m.group(1)), int(m.group(2)), int(m.group(3))
        g = ep * n + it
        its.append(g)
        loss.append(float(m.group(4)))
        ips.append(float(m.group(6)))
        kv = m.group(5).split()
        for k, v in zip(kv[::2], kv[1::2]):
            parts.setdefault(k, []).append(float(v))
    vals = [json.loads(l) for l in open(os.path.join(run, "metrics.jsonl"))] if os.path.exists(
        os.path.join(run, "metrics.jsonl")) else []
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.6))
    ax[0].plot(its, loss, lw=0.8, label="total")
    for k, v in parts.items():
        ax[0].plot(its, v, lw=0.6, label=k)
    ax[0].set_xlabel("iteration (batch 16)")
    ax[0].set_ylabel("training loss (per image)")
    ax[0].set_title("training loss")
    ax[0].legend(fontsize=8)
    ax[0].grid(alpha=0.3)
    if vals:
        vi = [v["it"] for v in vals]
        for k in ("map50", "map", "precision", "recall"):
            ax[1].plot(vi, [v[k] for v in vals], "o-", ms=3, label=k)
        ax[1].set_ylim(0, 1)
        ax[1].set_xlabel("iteration")
        ax[1].set_title(f"validation ({vals[-1]['images']} val images, EMA weights, conf 0.5)")
        ax[1].legend(fontsize=8)
        ax[1].grid(alpha=0.3)
        ce = [(v["it"], v["corner_err_px"]) for v in vals if v["corner_err_px"] == v["corner_err_px"]]
        if ce:
            ax[2].plot([c[0] for c in ce], [c[1] for c in ce], "o-", ms=3, label="mean")
            ce95 = [(v["it"], v["corner_err_p95_px"]) for v in vals
                    if v["corner_err_p95_px"] == v["corner_err_p95_px"]]
            ax[2].plot([c[0] for c in ce95], [c[1] for c in ce95], "s-", ms=3, label="p95")
            ax[2].set_yscale("log")
        ax[2].set_xlabel("iteration")
        ax[2].set_ylabel("px (original image)")
        ax[2].set_title("corner error of matched markers")
        ax[2].legend(fontsize=8)
        ax[2].grid(alpha=0.3, which="both")
    fig.suptitle(f"{os.path.basename(os.path.abspath(run))}: {its[-1] if its else 0} iterations, "
                 f"median {sorted(ips)[len(ips) // 2] if ips else 0:.1f} img/s")
    fig.tight_layout()
    out = os.path.join(run, "learning_curve.png")
    fig.savefig(out, dpi=80)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
