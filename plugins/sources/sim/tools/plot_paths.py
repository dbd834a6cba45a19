#!/usr/bin/python3
"""Top-down plot of the sim's two eights in the lab, with the marker wall and the markers.

  build/bin/sim_snapshot --paths-csv /tmp/paths.csv
  /usr/bin/python3 plugins/sources/sim/tools/plot_paths.py /tmp/paths.csv pipelines/config/lab_wall_map.yaml docs/images/sim_paths.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

ROOM = (0.0, 0.15, 6.10, 6.00)  # x0, y0, x1, y1: the sim's default room


def main(paths_csv, map_yaml, out_png):
    paths = {}
    with open(paths_csv) as f:
        for row in csv.DictReader(f):
            paths.setdefault(row["trajectory"], []).append((float(row["x"]), float(row["y"])))
    markers = yaml.safe_load(open(map_yaml))["markers"]

    fig, axes = plt.subplots(1, 2, figsize=(11, 6.0), sharey=True)
    titles = {"spiral_eight": "spiral_eight (minimum snap)", "rect_eight": "rect_eight (constant speed)"}
    for ax, name in zip(axes, ["spiral_eight", "rect_eight"]):
        x0, y0, x1, y1 = ROOM
        ax.plot([x0, x1, x1, x0, x0], [y0, y0, y1, y1, y0], color="0.5", lw=1)
        ax.plot([x0, x1], [y1, y1], color="k", lw=4, solid_capstyle="butt", label="marker wall (y = 6.0)")
        for m in markers:
            mx, my = m["position"][0], m["position"][1]
            s = m["size"] / 2
            ax.plot([mx - s, mx + s], [my - 0.04, my - 0.04], color="tab:red", lw=5, solid_capstyle="butt")
            ax.annotate(str(m["id"]), (mx, my - 0.22), ha="center", fontsize=8, color="tab:red")
        xs = [p[0] for p in paths[name]]
        ys = [p[1] for p in paths[name]]
        ax.plot(xs, ys, color="tab:blue", lw=1.8, label="flight path")
        ax.plot(xs[0], ys[0], "o", color="tab:green", label="start")
        for k in range(0, len(xs) - 8, max(1, len(xs) // 14)):  # direction of flight
            ax.annotate("", xy=(xs[k + 8], ys[k + 8]), xytext=(xs[k], ys[k]),
                        arrowprops=dict(arrowstyle="->", color="tab:blue", lw=1.2))
        ax.annotate("camera faces +y (yaw 90 deg)", (0.3, 0.4), fontsize=8, color="0.3")
        ax.set_title(titles[name])
        ax.set_aspect("equal")
        ax.set_xlim(-0.2, 6.3)
        ax.set_ylim(-0.1, 6.3)
        ax.set_xlabel("x (m)")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("y (m)")
    axes[0].legend(loc="lower right", fontsize=8)
    fig.suptitle("Simulated lab, top view: 3.6 m x 3.0 m eights at 0.95 m in front of the marker wall")
    fig.tight_layout(rect=(0, 0.05, 1, 0.95))
    fig.savefig(out_png, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
