#!/usr/bin/env python3
"""Scores one closed-loop flight: the TRUE flown path (gt_*) against the reference (ref_*),
over the frames where the controller followed the reference, with yolotag-eval's metrics
(the one implementation of Hausdorff, discrete Frechet and ATE): a temporary CSV gives the
flown path as the "estimate" and the reference as the "ground truth", no alignment. Beside it,
the localisation error (estimate vs true pose) over the same frames.

  score_flight.py POSES.csv [--controller-log LOG.csv] [--truth-csv TRUTH.csv] [--eval build/bin/yolotag-eval]
                  [--json OUT.json]

--truth-csv: the flown path is not in POSES.csv (a live source has no gt_* columns) but in
yolotag-bebop-sim's truth CSV (t,x,y,z,yaw,...). Both carry the drone's clock: a frame's t is
its RTP timestamp / 90 kHz and the simulator stamps each frame with the drone time it rendered
it at, and it writes a truth row at every frame time; so each followed row takes the truth row
of the same t (within 1 ms; otherwise linear interpolation between the 100 Hz rows around it).

Prints one JSON object: tracking_{hausdorff,frechet,ate,max}_m (3-D), localisation_ate_m,
frames_followed, failsafe (the controller's first event that is not part of the normal
sequence, or null), completed (the reference was flown to its end).
"""
import argparse
import bisect
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

NORMAL = ("armed: take-off", "take-off done", "settled at the start", "reference done", "landed", "run ended")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("poses")
    ap.add_argument("--controller-log")
    ap.add_argument("--eval", default=os.path.join(os.path.dirname(__file__), "../../build/bin/yolotag-eval"))
    ap.add_argument("--json")
    ap.add_argument("--truth-csv")
    a = ap.parse_args()
    with open(a.poses) as f:
        rows = list(csv.DictReader(f))
    if not rows or "ref_x" not in rows[0]:
        sys.exit(f"{a.poses}: no ref_* columns (not a closed-loop run with a controller sink before the csv sink)")
    followed = [r for r in rows if r["ref_x"] != ""]
    if a.truth_csv:
        attach_truth(a.truth_csv, followed)
    elif rows and "gt_x" not in rows[0]:
        sys.exit(f"{a.poses}: no gt_* columns (a live source): give the flown path with --truth-csv")
    result = {"poses": a.poses, "frames_followed": len(followed)}
    if len(followed) >= 2:
        result.update(score(a, followed))
    else:  # never flew the reference (a failsafe before it): nothing to score
        for k in ("tracking_hausdorff_m", "tracking_frechet_m", "tracking_ate_m", "tracking_max_m",
                  "localisation_ate_m", "localisation_availability"):
            result[k] = None
    finish(a, result)


def attach_truth(path, followed):
    """Sets gt_x, gt_y, gt_z, gt_yaw of each row from the truth CSV at the row's t."""
    with open(path) as f:
        truth = sorted(((float(r["t"]), r) for r in csv.DictReader(f)), key=lambda p: p[0])
    if len(truth) < 2:
        sys.exit(f"{path}: fewer than 2 truth rows")
    times = [p[0] for p in truth]
    for r in followed:
        t = float(r["t"])
        k = bisect.bisect_left(times, t)
        near = [j for j in (k - 1, k) if 0 <= j < len(times)]
        j = min(near, key=lambda j: abs(times[j] - t))
        if abs(times[j] - t) <= 1e-3:
            v = [float(truth[j][1][c]) for c in ("x", "y", "z", "yaw")]
        elif 0 < k < len(times) and times[k] - times[k - 1] <= 0.05:
            w = (t - times[k - 1]) / (times[k] - times[k - 1])
            lo, hi = truth[k - 1][1], truth[k][1]
            v = [(1 - w) * float(lo[c]) + w * float(hi[c]) for c in ("x", "y", "z")]
            dyaw = math.remainder(float(hi["yaw"]) - float(lo["yaw"]), 2 * math.pi)
            v.append(math.remainder(float(lo["yaw"]) + w * dyaw, 2 * math.pi))
        else:
            sys.exit(f"{path}: no truth near t = {t:.6f} s (its rows span {times[0]:.3f} .. {times[-1]:.3f} s); "
                     "truth and poses must come from the same simulator run")
        r["gt_x"], r["gt_y"], r["gt_z"], r["gt_yaw"] = (f"{x:.6f}" for x in v)


def score(a, followed):
    with tempfile.TemporaryDirectory() as tmp:
        track = os.path.join(tmp, "track.csv")
        loc = os.path.join(tmp, "loc.csv")
        with open(track, "w") as f:
            f.write("frame,t,valid,x,y,z,yaw,gt_x,gt_y,gt_z,gt_yaw\n")
            for r in followed:
                f.write(",".join([r["frame"], r["t"], "1", r["gt_x"], r["gt_y"], r["gt_z"], r["gt_yaw"],
                                  r["ref_x"], r["ref_y"], r["ref_z"], r["ref_yaw"]]) + "\n")
        with open(loc, "w") as f:
            f.write("frame,t,valid,x,y,z,yaw,gt_x,gt_y,gt_z,gt_yaw\n")
            for r in followed:
                f.write(",".join([r["frame"], r["t"], r["valid"], r["x"], r["y"], r["z"], r["yaw"],
                                  r["gt_x"], r["gt_y"], r["gt_z"], r["gt_yaw"]]) + "\n")
        out = {}
        for name, path in (("tracking", track), ("localisation", loc)):
            run = subprocess.run([a.eval, path, "--json"], check=True, stdout=subprocess.PIPE, text=True)
            out[name] = json.loads(run.stdout)
    t, l = out["tracking"], out["localisation"]
    dev = max(math.dist((float(r["gt_x"]), float(r["gt_y"]), float(r["gt_z"])),
                        (float(r["ref_x"]), float(r["ref_y"]), float(r["ref_z"]))) for r in followed)
    return {
        "tracking_hausdorff_m": t["hausdorff_3d"],
        "tracking_frechet_m": t["frechet_3d"],
        "tracking_ate_m": t["ate_rmse_3d"],
        "tracking_max_m": dev,
        "localisation_ate_m": l["ate_rmse_3d"],
        "localisation_availability": l["availability"],
    }


def finish(a, result):
    if a.controller_log:
        events = []
        with open(a.controller_log) as f:
            for r in csv.DictReader(f):
                if r["event"]:
                    events.append(r["event"])
        bad = [e for e in events if not e.startswith(NORMAL)]
        result["failsafe"] = bad[0] if bad else None
        result["completed"] = any(e.startswith("reference done") for e in events)
        result["events"] = events
    text = json.dumps(result, indent=1)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
