#!/usr/bin/python3
"""Generates the reference values the evaluation tests compare against. Run once with
Debian's python3 (numpy, scipy); the outputs are committed:

  curve_cases.csv       case,set,x,y,z          the point sequences (A and B of each case)
  curve_reference.csv   case,dims,h_ab,h_ba,hausdorff,frechet

Hausdorff: scipy.spatial.distance.directed_hausdorff, both directions (2-D: x, y only).
Discrete Fréchet: an independent implementation here (the Eiter-Mannila table, filled
whole with numpy), since scipy has none.

    /usr/bin/python3 cli/eval/tests/data/make_reference.py cli/eval/tests/data
"""
import sys
from pathlib import Path

import numpy as np
from scipy.spatial.distance import cdist, directed_hausdorff


def frechet(a, b):
    d = cdist(a, b)
    n, m = d.shape
    c = np.empty_like(d)
    c[0, 0] = d[0, 0]
    for j in range(1, m):
        c[0, j] = max(c[0, j - 1], d[0, j])
    for i in range(1, n):
        c[i, 0] = max(c[i - 1, 0], d[i, 0])
        for j in range(1, m):
            c[i, j] = max(min(c[i - 1, j], c[i - 1, j - 1], c[i, j - 1]), d[i, j])
    return c[n - 1, m - 1]


def eight(n, noise, rng, phase=0.0, scale=1.0):
    s = np.linspace(0, 2 * np.pi, n) + phase
    p = np.stack([1.8 * np.sin(s), 1.5 * np.sin(s) * np.cos(s), 0.95 + 0.1 * np.sin(3 * s)], axis=1)
    return scale * p + noise * rng.standard_normal(p.shape)


def main(out_dir):
    rng = np.random.default_rng(20240611)
    cases = {
        "cloud_small": (rng.uniform(-1, 1, (7, 3)), rng.uniform(-1, 1, (5, 3))),
        "cloud_unequal": (rng.uniform(-2, 2, (60, 3)), rng.normal(0, 1, (90, 3))),
        "eight_noisy": (eight(300, 0.03, rng), eight(240, 0.0, rng)),
        "eight_shifted": (eight(200, 0.01, rng) + [0.25, -0.1, 0.05], eight(260, 0.0, rng)),
        "eight_lagged": (eight(180, 0.02, rng, phase=0.3), eight(180, 0.0, rng)),
        "one_vs_many": (np.array([[0.5, 0.2, 1.0]]), eight(50, 0.0, rng)),
        "duplicates": (np.repeat(rng.uniform(-1, 1, (4, 3)), 3, axis=0), rng.uniform(-1, 1, (6, 3))),
        "outlier": (np.vstack([eight(120, 0.01, rng), [[4.0, 4.0, 1.0]]]), eight(100, 0.0, rng)),
    }
    out = Path(out_dir)
    with open(out / "curve_cases.csv", "w") as f:
        f.write("case,set,x,y,z\n")
        for name, (a, b) in cases.items():
            for label, pts in (("A", a), ("B", b)):
                for p in pts:
                    f.write(f"{name},{label},{p[0]!r},{p[1]!r},{p[2]!r}\n")
    with open(out / "curve_reference.csv", "w") as f:
        f.write("case,dims,h_ab,h_ba,hausdorff,frechet\n")
        for name, (a, b) in cases.items():
            for dims in (3, 2):
                aa, bb = a[:, :dims], b[:, :dims]
                h_ab = directed_hausdorff(aa, bb)[0]
                h_ba = directed_hausdorff(bb, aa)[0]
                f.write(f"{name},{dims},{h_ab!r},{h_ba!r},{max(h_ab, h_ba)!r},{frechet(aa, bb)!r}\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).parent)
