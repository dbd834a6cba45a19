#!/usr/bin/python3
"""Checks that the generator's markers are what libapriltag 3.3 reads: right family, right id,
corners in the framework's order and pixel convention.

1. Every id of tag36h11, tag25h9 and tag16h5 and 600 ids of tagStandard41h12, each drawn by the
   generator's planar renderer at a random in-plane rotation (0-360 deg), a mild tilt and
   80-120 px on a plain grey background: libapriltag (decimate 1, refine_edges) must find it
   with the same id and its corners within 0.5 px of ours (median reported).
2. Generated scenes (the training profile): of the labelled markers that are big, sharp and
   little tilted, the share libapriltag decodes with the right id (reported, not required to be
   1: glare, shadows, occlusion), the corner error of those, and any libapriltag detection of a
   labelled marker (same family, quads overlapping by IoU > 0.5) with another id (must be none:
   a wrong label); other detections are libapriltag's false positives (reported; tag16h5's weak
   code also decodes inside other markers' bit patterns).

    /usr/bin/python3 check_tags.py [--scenes 60]
"""
import argparse
import math
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import apriltag_lib as A  # noqa: E402
import backgrounds as B  # noqa: E402
import generate as G  # noqa: E402


def quad_iou(a, b):
    inter, _ = cv2.intersectConvexConvex(a.astype(np.float32), b.astype(np.float32))
    ua = abs(cv2.contourArea(a.astype(np.float32))) + abs(cv2.contourArea(b.astype(np.float32))) - inter
    return inter / max(ua, 1e-9)


def single(fam, idx, rng):
    W, H = 320, 320
    img = np.full((H, W, 3), rng.uniform(0.3, 0.7), np.float32)
    bs, wb = A.border_square(fam)
    info = A.family(fam).contents
    px = rng.uniform(80, 120)
    cell_px = 16
    tex, origin = G.cells_texture(A.tag_cells(fam, idx), (1.5, 1.5), (1.5, 1.5), cell_px, np.zeros(3), np.ones(3))
    th, tw = tex.shape[:2]
    R, t, f, c, tilt, rot = G.plane_pose(rng, px, (W / 2 + rng.uniform(-20, 20), H / 2 + rng.uniform(-20, 20)),
                                         30.0, (500, 900), W, H)
    src = np.array([[-0.5, -0.5], [tw - 0.5, -0.5], [tw - 0.5, th - 0.5], [-0.5, th - 0.5]])
    centre = info.total_width / 2.0
    plane = ((src + 0.5 - np.array(origin)) / cell_px - centre) / wb
    q, _ = G.project(R, t, f, c, plane)
    G.paste_planar(img, tex, cv2.getPerspectiveTransform(src.astype(np.float32), q.astype(np.float32)))
    sq = np.array([[bs, bs], [bs + wb, bs], [bs + wb, bs + wb], [bs, bs + wb]], float)
    corners, _ = G.project(R, t, f, c, (sq - centre) / wb)
    grey = np.clip(img[..., 0] * 255 + 0.5, 0, 255).astype(np.uint8)
    return grey, corners


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenes", type=int, default=60)
    a = ap.parse_args()
    rng = np.random.default_rng(7)
    ok_all = True
    for fam in A.FAMILIES:
        det = A.Detector([fam])
        n = A.family(fam).contents.ncodes
        ids = range(n) if n <= 600 else sorted(rng.choice(n, 600, replace=False))
        found, wrong, errs, missed = 0, 0, [], []
        for idx in ids:
            grey, corners = single(fam, int(idx), rng)
            dets = det.detect(grey)
            hit = [d for d in dets if d[1] == idx]
            wrong += sum(1 for d in dets if d[1] != idx)
            if hit:
                found += 1
                errs.append(np.linalg.norm(hit[0][4] - corners, axis=1).max())
            else:
                missed.append(int(idx))
        errs = np.array(errs)
        good = found == len(ids) and wrong == 0 and errs.max() < 0.5
        ok_all &= good
        print(f"{fam:17s} {found}/{len(ids)} ids decoded, {wrong} wrong detections, corner error (worst corner "
              f"per tag) median {np.median(errs):.3f} px max {errs.max():.3f} px {'OK' if good else 'FAIL'}"
              + (f" missed {missed[:10]}" if missed else ""))
    # scenes
    bgs = B.load_backgrounds("train")
    det = A.Detector(A.FAMILIES)
    prof = G.PROFILES["train"]
    n_lab = n_easy = n_easy_found = n_found = 0
    extra, wrong_label = [], []
    errs = []
    for k in range(a.scenes):
        img, markers, fx = G.render(G.SPLIT_SEEDS["fixtures"] + k, prof, bgs)
        grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
        dets = det.detect(grey)
        used = set()
        for m in markers:
            n_lab += 1
            easy = m["side_px"] > 40 and m["tilt_deg"] < 50 and fx["motion_px"] < 2 and fx["defocus_px"] < 1 \
                and m["occluded"] == 0
            n_easy += easy
            for j, d in enumerate(dets):
                if d[0] == m["family"] and d[1] == m["id"] and quad_iou(d[4], m["corners"]) > 0.5:
                    used.add(j)
                    n_found += 1
                    n_easy_found += easy
                    errs.append(np.linalg.norm(d[4] - m["corners"], axis=1).mean())
                    break
        for j, d in enumerate(dets):
            if j in used:
                continue
            # a detection of a labelled marker (its quad overlapping the label's by IoU > 0.5) with
            # another family or id = a wrong label
            on = [m for m in markers if m["family"] == d[0] and quad_iou(d[4], m["corners"]) > 0.5]
            if on:
                wrong_label.append((k, d[0], d[1], d[2], [(m["family"], m["id"]) for m in on]))
            else:
                extra.append((k, d[0], d[1], d[2]))
    errs = np.array(errs)
    print(f"scenes: {a.scenes} images, {n_lab} labelled markers; libapriltag decoded {n_found} "
          f"({n_found / max(n_lab, 1):.2f}) with the right family and id; of the {n_easy} easy ones (side > 40 px, "
          f"tilt < 50 deg, motion < 2 px, defocus < 1 px, not occluded) {n_easy_found} "
          f"({n_easy_found / max(n_easy, 1):.2f}); mean corner error of the decoded {errs.mean():.3f} px "
          f"(median {np.median(errs):.3f}); detections of a labelled marker with another id: "
          f"{len(wrong_label)} {wrong_label[:5]}; detections away from every label (libapriltag's false "
          f"positives): {len(extra)}, by (family, corrected bits): "
          f"{sorted({(e[1], e[3]): sum(1 for x in extra if (x[1], x[3]) == (e[1], e[3])) for e in extra}.items())}")
    ok_all &= len(wrong_label) == 0
    print("ALL OK" if ok_all else "CHECK FAILED")
    return 0 if ok_all else 1


if __name__ == "__main__":
    sys.exit(main())
