#!/usr/bin/python3
"""Scores a class-agnostic checkpoint on the frozen generalisation set (bench/generalisation),
side by side with libapriltag 3.3 at decimate 1 and 2 on the same frames. Python reference of
benchmark (b): the network alone (letterboxed input, class-agnostic NMS), then the id read from
the network's corners by code_decode.py at full resolution. For reporting only: never select
or tune a model on it.

A ground-truth marker is found by a detection whose box (from its corners) has IoU >= 0.5 with
the marker's; "right id" also needs the right family and the decoded id. Corner error: mean
distance of the four corners (pixels of the 640x360 frame; the network alone, which knows no
rotation, under the best of the 4 cyclic orders; with decoding, in the decoded rotation).

    /usr/bin/python3 eval_generalisation.py CHECKPOINT [--conf 0.5] [--json OUT.json] [--set DIR]
"""
import argparse
import csv
import json
import os
import sys
import time

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
import cv2  # noqa: E402
import numpy as np  # noqa: E402
import torch  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
import apriltag_lib as A  # noqa: E402
import code_decode as D  # noqa: E402
from data import letterbox  # noqa: E402
from evaluate import box_iou_matrix, postprocess  # noqa: E402
from export import load_model  # noqa: E402
from model import decode  # noqa: E402

SET = os.path.normpath(os.path.join(HERE, "..", "..", "bench", "generalisation"))


def load_gt(set_dir=SET):
    for need in ("markers.csv", os.path.join("images", "test")):
        if not os.path.exists(os.path.join(set_dir, need)):
            raise SystemExit(f"{set_dir}: no {need} (a set holds markers.csv and images/test/)")
    rows = list(csv.DictReader(open(os.path.join(set_dir, "markers.csv"))))
    by = {}
    for r in rows:
        r["corners"] = np.array([[float(r[f"x{i}"]), float(r[f"y{i}"])] for i in range(1, 5)])
        by.setdefault(r["image"], []).append(r)
    images = sorted(os.listdir(os.path.join(set_dir, "images", "test")))
    return images, by


def boxes_of(corners):
    return np.array([[c[:, 0].min(), c[:, 1].min(), c[:, 0].max(), c[:, 1].max()] for c in corners]).reshape(-1, 4)


def match(det_corners, gt_corners):
    """Greedy by IoU: gt index per detection (-1: none)."""
    out = -np.ones(len(det_corners), int)
    if not len(det_corners) or not len(gt_corners):
        return out
    iou = box_iou_matrix(boxes_of(det_corners), boxes_of(gt_corners))
    used = set()
    for d in np.argsort(-iou.max(1)):
        for g in np.argsort(-iou[d]):
            if iou[d, g] >= 0.5 and g not in used:
                out[d] = g
                used.add(g)
                break
    return out


def bins(rows, key, edges):
    return np.digitize([float(r[key]) for r in rows], edges)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("checkpoint")
    ap.add_argument("--conf", type=float, default=0.5)
    ap.add_argument("--json")
    ap.add_argument("--no-apriltag", action="store_true")
    ap.add_argument("--set", default=SET, help="a set in the same layout (markers.csv, images/test/); "
                    "default: the frozen generalisation set")
    ap.add_argument("--families", help="comma-separated: score only these families' markers (the others "
                    "neither count nor count against), e.g. the families the checkpoint learned")
    a = ap.parse_args()
    torch.set_num_threads(2)
    model, cfg, _ = load_model(a.checkpoint)
    names = cfg.get("names") or A.FAMILIES
    w, h = cfg["imgsz"]
    images, gt = load_gt(a.set)
    decode_families = a.families.split(",") if a.families else A.FAMILIES
    if a.families:
        gt = {k: [r for r in v if r["family"] in decode_families] for k, v in gt.items()}
    dets = {"yolo": [], "yolo+decode": []}
    if not a.no_apriltag:
        dets["apriltag_d1"], dets["apriltag_d2"] = [], []
        at = {1: A.Detector(A.FAMILIES, decimate=1.0, nthreads=2), 2: A.Detector(A.FAMILIES, decimate=2.0, nthreads=2)}
    per_gt = {k: [] for k in dets}  # per ground-truth marker: (found, right_id, corner_err)
    fps = {k: 0 for k in dets}
    all_rows = []
    t_net = 0.0
    for name in images:
        img = cv2.imread(os.path.join(a.set, "images", "test", name))
        grey = cv2.cvtColor(img, cv2.COLOR_BGR2GRAY)
        rows = gt.get(name, [])
        all_rows += rows
        gtc = [r["corners"] for r in rows]
        lb, r, left, top = letterbox(img, w, h)
        x = torch.from_numpy(lb[None]).permute(0, 3, 1, 2).float().div_(255.0)
        t0 = time.time()
        with torch.no_grad():
            boxes, scores, kpts = decode(model(x), model.nc, model.reg_max, model.nkpt, model.strides)
        t_net += time.time() - t0
        det = postprocess(boxes[0].numpy(), scores[0].numpy(), kpts[0].numpy(), conf=a.conf, iou=0.5,
                          class_aware=False)
        corners = [((d[6:].reshape(4, 3)[:, :2] - [left, top]) / r) for d in det]
        # A one-class model ("marker") says no family: its code is read against each family in
        # turn, as the plugin does for a map of that family.
        fam = [names[int(d[5])] if names[0] in A.FAMILIES else None for d in det]
        ids, dcorners = [], []
        for j, (c, f) in enumerate(zip(corners, fam)):
            for f_try in ([f] if f else decode_families):
                res = D.decode(grey, c, f_try)
                if res["ok"]:
                    fam[j] = f_try
                    break
            ids.append(res["id"] if res["ok"] else -1)
            k = max(res["rotation"], 0)  # the network's corner order is image-based: the decode's
            dcorners.append(c[[(i + k) % 4 for i in range(4)]])  # rotation gives the tag's own
        results = {"yolo": [(f, None, c) for f, c in zip(fam, corners)],
                   "yolo+decode": [(f, i, c) for f, i, c in zip(fam, ids, dcorners)]}
        if not a.no_apriltag:
            for dec in (1, 2):
                results[f"apriltag_d{dec}"] = [(d[0], d[1], d[4]) for d in at[dec].detect(grey)]
        for k, res in results.items():
            if k == "yolo+decode":
                res_used = [x for x in res if x[1] >= 0]  # undecoded detections are dropped
            else:
                res_used = res
            m = match([x[2] for x in res_used], gtc)
            found = {}
            for d, g in enumerate(m):
                if g < 0:
                    fps[k] += 1
                    continue
                f, i, c = res_used[d]
                right = (f is None or f == rows[g]["family"]) and (i is None or i == int(rows[g]["id"]))
                if k != "yolo" and not right:
                    fps[k] += 1  # a wrong id is a false positive
                if k == "yolo":  # no id, no rotation: the best of the 4 cyclic orders
                    err = min(float(np.linalg.norm(np.roll(c, s, 0) - gtc[g], axis=1).mean()) for s in range(4))
                else:
                    err = float(np.linalg.norm(c - gtc[g], axis=1).mean())
                found[g] = (True, right, err)
            for g in range(len(rows)):
                per_gt[k].append(found.get(g, (False, False, float("nan"))))
    n = len(all_rows)
    side = bins(all_rows, "side_px", [20, 40, 80])
    motion = bins(all_rows, "motion_px", [0.5, 3, 6])
    tilt = bins(all_rows, "tilt_deg", [30, 50])
    out = {"checkpoint": a.checkpoint, "conf": a.conf, "images": len(images), "markers": n,
           "net_ms_per_image_torch": 1000 * t_net / len(images)}
    print(f"{len(images)} images, {n} markers; network {out['net_ms_per_image_torch']:.1f} ms/image (torch)")
    print(f"{'detector':14s} {'recall':>7s} {'right id':>8s} {'prec':>6s} {'corner px':>9s} | right-id recall by "
          f"side <20/20-40/40-80/>80 px | motion <0.5/0.5-3/3-6/>6 px | tilt <30/30-50/>50 deg")
    for k, v in per_gt.items():
        v = np.array(v, dtype=object)
        fnd = np.array([x[0] for x in v])
        rid = np.array([x[1] for x in v])
        ce = np.array([x[2] for x in v if x[0]])
        tp = int(rid.sum()) if k != "yolo" else int((fnd & rid).sum())
        prec = tp / max(tp + fps[k], 1)

        def by(b, nb):
            return "/".join(f"{rid[b == i].mean():.2f}" if (b == i).any() else "-" for i in range(nb))
        out[k] = dict(recall=float(fnd.mean()), right_id_recall=float(rid.mean()), precision=prec,
                      false_positives=fps[k], corner_err_mean=float(np.mean(ce)) if len(ce) else None,
                      corner_err_median=float(np.median(ce)) if len(ce) else None,
                      by_side=by(side, 4), by_motion=by(motion, 4), by_tilt=by(tilt, 3))
        print(f"{k:14s} {fnd.mean():7.3f} {rid.mean():8.3f} {prec:6.3f} {np.median(ce) if len(ce) else float('nan'):9.2f}"
              f" | {by(side, 4)} | {by(motion, 4)} | {by(tilt, 3)}")
    print("(yolo: right id = right family; yolo+decode keeps only detections whose code decodes)")
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
