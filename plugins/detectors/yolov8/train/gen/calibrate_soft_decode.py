#!/usr/bin/python3
"""Chooses the acceptance limits of the soft-decision code read (code_decode.soft_decode, C++
CodeReader::read_soft) per family on a generated validation chunk (never on a test set).

Per family it reads, through the true corners, every marker of that family (positives), and
counts what a limit would accept wrongly:
- random quads (10-200 px, any rotation, corners jittered 20 %) lying on no marker, 30 per image;
- each marker's true quad shifted by one cell along either edge (a corner guess a cell off);
- markers of the other families read as this family (the one-class network finds them all).
A limit (max_distance T, min_gap M) is usable when it accepts none of those and no positive with a
wrong id, and so does the next larger T at the same M (a step of room: the validation chunk is a
sample); of the usable ones it chooses the one with the most positives read (ties: the smaller T,
then the smaller M). Hard reads (Hamming <= 2) are listed for comparison.

    /usr/bin/python3 calibrate_soft_decode.py [CHUNK_DIR]   # default data/agnostic/val_0000000
"""
import csv
import os
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import code_decode as D  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", "..", "..", "..", ".."))
FAMILIES = ["tag36h11", "tag25h9", "tagStandard41h12", "tag16h5"]
TS = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 6.0]
MS = [1.0, 1.5, 2.0, 3.0]


def load(chunk):
    path = os.path.join(chunk, "markers_val.csv")
    if not os.path.exists(path):
        raise SystemExit(f"{chunk}: no markers_val.csv (a generated validation chunk holds markers_val.csv and images/val/)")
    by = {}
    for r in csv.DictReader(open(path)):
        r["corners"] = np.array([[float(r[f"x{i}"]), float(r[f"y{i}"])] for i in range(1, 5)])
        by.setdefault(r["image"], []).append(r)
    return by


def random_quads(rng, w, h, marker_boxes, n):
    out = []
    for _ in range(n):
        side = rng.uniform(10, 200)
        cx, cy = rng.uniform(side / 2, w - side / 2), rng.uniform(side / 2, h - side / 2)
        a = rng.uniform(0, 2 * np.pi)
        sq = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * side / 2 * (1 + rng.uniform(-0.2, 0.2, (4, 2)))
        q = sq @ np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]).T + [cx, cy]
        b = [q[:, 0].min(), q[:, 1].min(), q[:, 0].max(), q[:, 1].max()]
        if any(m[0] < b[2] and m[2] > b[0] and m[1] < b[3] and m[3] > b[1] for m in marker_boxes):
            continue
        out.append(q)
    return out


def main():
    chunk = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "data", "agnostic", "val_0000000")
    by = load(chunk)
    rng = np.random.default_rng(1)
    # per family: positives (id, hard ok, soft best id, distance, gap); negatives (distance, gap)
    pos = {f: [] for f in FAMILIES}
    neg = {f: [] for f in FAMILIES}
    for name in sorted(by):
        grey = cv2.imread(os.path.join(chunk, "images", "val", name), cv2.IMREAD_GRAYSCALE)
        if grey is None:
            raise SystemExit(f"{chunk}/images/val/{name}: cannot read the image markers_val.csv names")
        ms = by[name]
        for r in ms:
            c, fam = r["corners"], r["family"]
            for f in FAMILIES:
                s = D.soft_decode(grey, c, f, 1e9, 0.0)
                if f == fam:
                    h = D.decode(grey, c, f)
                    pos[f].append((int(r["id"]), h["ok"] and h["id"] == int(r["id"]), s["id"], s["distance"], s["gap"]))
                    wb = D.layout(f)["wb"]
                    for dv in ((c[1] - c[0]) / wb, (c[3] - c[0]) / wb):
                        # any id read through corners a cell off is wrong (the right id too: wrong corners)
                        s2 = D.soft_decode(grey, c + dv, f, 1e9, 0.0)
                        neg[f].append((s2["distance"], s2["gap"]))
                elif s["id"] >= 0:
                    neg[f].append((s["distance"], s["gap"]))
        boxes = [[r["corners"][:, 0].min(), r["corners"][:, 1].min(), r["corners"][:, 0].max(), r["corners"][:, 1].max()]
                 for r in ms]
        for q in random_quads(rng, grey.shape[1], grey.shape[0], boxes, 30):
            for f in FAMILIES:
                s = D.soft_decode(grey, q, f, 1e9, 0.0)
                if s["id"] >= 0:
                    neg[f].append((s["distance"], s["gap"]))
    print(f"{chunk}: {len(by)} images")
    for f in FAMILIES:
        P = np.array(pos[f], float).reshape(-1, 5)
        N = np.array(neg[f], float).reshape(-1, 2)
        if not len(P):
            print(f"{f}: no markers")
            continue
        hard = P[:, 1].mean()
        print(f"\n{f}: {len(P)} markers, hard read (Hamming <= 2) {hard:.3f}; {len(N)} negatives")
        print("| T | M | read | wrong ids | negatives accepted |")
        print("| --- | --- | --- | --- | --- |")
        def at(T, M):
            acc = (P[:, 3] <= T) & (P[:, 4] >= M)
            return (float(np.mean(acc & (P[:, 2] == P[:, 0]))), int(np.sum(acc & (P[:, 2] != P[:, 0]))),
                    int(np.sum((N[:, 0] <= T) & (N[:, 1] >= M))))

        best = None
        for j, T in enumerate(TS):
            for M in MS:
                right, wrong, nacc = at(T, M)
                _, wrong_next, nacc_next = at(TS[j + 1], M) if j + 1 < len(TS) else (0, 1, 1)
                usable = wrong == 0 and nacc == 0 and wrong_next == 0 and nacc_next == 0
                if usable and (best is None or right > best[0] + 1e-12):
                    best = (right, T, M)
                print(f"| {T:g} | {M:g} | {right:.3f} | {wrong} | {nacc} |")
        if best and best[0] > hard:
            print(f"chosen for {f}: max_distance {best[1]:g}, min_gap {best[2]:g}: reads {best[0]:.3f} (hard {hard:.3f})")
        else:
            print(f"chosen for {f}: none (no usable limit reads more than the hard read)")


if __name__ == "__main__":
    main()
