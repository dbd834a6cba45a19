#!/usr/bin/python3
"""Plots of one yolotag-eval comparison: x-y overlay (xy.png) and error over time (error.png).

    plot_eval.py --pairs DIR/pairs.csv --curves DIR/curves.csv --out DIR [--map MAP.yaml] [--title T]
"""
import argparse
import os

import numpy as np

import yolotag_plots as yp


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", required=True)
    ap.add_argument("--curves", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--map")
    ap.add_argument("--title", default="")
    ap.add_argument("--align", default="none")
    a = ap.parse_args()
    curves = yp.read_curves(a.curves)
    pairs = yp.read_pairs(a.pairs)
    markers = yp.read_map(a.map)

    fig, ax = yp.plt.subplots(figsize=(7, 6))
    gt = curves["gt"][1]
    _, est = yp.break_gaps(*curves["est"])
    label = "estimate" if a.align == "none" else f"estimate ({a.align}-aligned)"
    ax.plot(gt[:, 0], gt[:, 1], **yp.GT_STYLE)
    ax.plot(est[:, 0], est[:, 1], color=yp.COLORS[0], lw=1.0, label=label, zorder=2)
    yp.draw_markers(ax, markers)
    yp.finish_xy(ax, f"x-y trajectory {a.title}")
    yp.save(fig, os.path.join(a.out, "xy.png"))

    fig, axes = yp.plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    t = pairs["t"]
    if np.all(np.isnan(t)):
        t = np.arange(len(pairs["err_3d"]))
        xlabel = "pair index"
    else:
        t = t - t[0]
        xlabel = "time [s]"
    series = np.stack([pairs["err_3d"], pairs["err_2d"], pairs["err_yaw_deg"]], axis=1)
    t, series = yp.break_gaps(t, series)
    axes[0].plot(t, series[:, 0], lw=0.9, label="3-D")
    axes[0].plot(t, series[:, 1], lw=0.9, label="x-y")
    axes[0].set_ylabel("position error [m]")
    axes[0].legend(fontsize=8)
    axes[0].grid(True, alpha=0.3)
    yaw = series[:, 2]
    if not np.all(np.isnan(yaw)):
        axes[1].plot(t, yaw, lw=0.9, color=yp.COLORS[2])
    else:
        axes[1].text(0.5, 0.5, "no yaw on one side", ha="center", va="center", transform=axes[1].transAxes)
    axes[1].set_ylabel("yaw error [deg]")
    axes[1].set_xlabel(xlabel)
    axes[1].grid(True, alpha=0.3)
    axes[0].set_title(f"error over time {a.title}")
    yp.save(fig, os.path.join(a.out, "error.png"))


if __name__ == "__main__":
    main()
