"""Shared helpers of the evaluation plots (run by /usr/bin/python3: numpy, scipy, matplotlib).

The C++ tools write the numbers; these scripts only draw them. Each figure is a PNG.
"""
import csv
import math

import matplotlib

matplotlib.use("Agg")  # no display: files only
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]
GT_STYLE = dict(color="black", lw=1.6, label="ground truth", zorder=1)


def read_columns(path):
    """CSV with a header -> dict of column name -> list of strings."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise SystemExit(f"{path}: empty file")
    header, body = rows[0], rows[1:]
    return {name: [r[i] for r in body] for i, name in enumerate(header)}


def floats(values):
    return np.array([float(v) if v not in ("", "nan") else math.nan for v in values])


def read_curves(path):
    """curves.csv (which,t,x,y,z) -> {'gt': (t, xyz), 'est': (t, xyz)}."""
    cols = read_columns(path)
    which = np.array(cols["which"])
    t, x, y, z = (floats(cols[k]) for k in ("t", "x", "y", "z"))
    out = {}
    for name in ("gt", "est"):
        m = which == name
        out[name] = (t[m], np.stack([x[m], y[m], z[m]], axis=1))
    return out


def read_pairs(path):
    cols = read_columns(path)
    return {k: floats(v) for k, v in cols.items()}


def break_gaps(t, values):
    """Inserts NaN rows where the time step exceeds twice the median step, so lines do not
    bridge frames without a pose. values: array (n,) or (n, k). Returns (t, values)."""
    t = np.asarray(t, dtype=float)
    v = np.asarray(values, dtype=float)
    if len(t) < 3 or np.any(np.isnan(t)):
        return t, v
    dt = np.diff(t)
    gaps = np.where(dt > 2 * np.median(dt))[0]
    if len(gaps) == 0:
        return t, v
    nan_row = np.full((1,) + v.shape[1:], np.nan)
    ts, vs, start = [], [], 0
    for g in gaps:
        ts += [t[start:g + 1], [np.nan]]
        vs += [v[start:g + 1], nan_row]
        start = g + 1
    ts.append(t[start:])
    vs.append(v[start:])
    return np.concatenate(ts), np.concatenate(vs)


def read_map(path):
    """Landmark map YAML (markers: [{id, size, position: [x, y, z], ...}]) -> [(id, x, y, z)]."""
    if not path:
        return []
    try:
        import yaml
    except ImportError:
        return []
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    out = []
    for m in doc.get("markers", []) or []:
        p = m.get("position")
        if p and len(p) == 3:
            out.append((m.get("id"), float(p[0]), float(p[1]), float(p[2])))
    return out


def draw_markers(ax, markers):
    if not markers:
        return
    xs = [m[1] for m in markers]
    ys = [m[2] for m in markers]
    ax.scatter(xs, ys, marker="s", s=40, color="tab:gray", edgecolor="black", zorder=3, label="markers")
    for mid, x, y, _ in markers:
        ax.annotate(str(mid), (x, y), textcoords="offset points", xytext=(0, 6), ha="center", fontsize=7)


def finish_xy(ax, title):
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(path)
