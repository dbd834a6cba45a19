#!/usr/bin/env python3
"""How well the controller's commanded acceleration, shifted by K frames, explains the flown one.

An independent re-derivation of the controller sink's CommandedAccelerationModel (the sent tilt
through a first-order attitude lag, g tan(tilt) in the body frame turned into the world by the
pose's yaw, less drag * velocity) from a closed-loop run's controller log and poses CSV, against
the ground truth's acceleration; both smoothed over 9 frames (0.3 s), since second differences of
the ground truth are dominated by the sim's vibration. Prints, per K, the RMS of the flown
acceleration, the RMS of the residual and the correlations on x and y.

  check_commanded_acceleration.py RUN_DIR   (RUN_DIR/poses.csv, RUN_DIR/controller.csv)
"""
import argparse
import csv

import numpy as np


def moving_average(x, w=9):
    k = np.ones(w) / w
    return np.stack([np.convolve(x[:, j], k, mode="same") for j in range(x.shape[1])], 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--max-tilt-deg", type=float, default=20.0)
    ap.add_argument("--attitude-tau-s", type=float, default=0.12)
    ap.add_argument("--drag-per-s", type=float, default=0.55)
    ap.add_argument("--fps", type=float, default=30.0)
    args = ap.parse_args()
    poses = list(csv.DictReader(open(args.run_dir + "/poses.csv")))
    log = list(csv.DictReader(open(args.run_dir + "/controller.csv")))
    n = len(poses)
    t = np.array([float(r["t"]) for r in poses])
    gt = np.array([[float(r["gt_x"]), float(r["gt_y"])] for r in poses])
    yaw = np.array([float(r["yaw"]) for r in poses])
    g, dt, tau = 9.81, 1.0 / args.fps, args.attitude_tau_s
    mean_gain, end_gain = 1 - tau / dt * (1 - np.exp(-dt / tau)), 1 - np.exp(-dt / tau)
    u = np.zeros((n, 2))
    known = np.zeros(n, bool)
    roll_m = pitch_m = 0.0
    for i in range(n):
        if not int(log[i]["flag"]):
            roll_m = pitch_m = 0.0
            continue
        rc = float(log[i]["roll"]) * np.radians(args.max_tilt_deg)
        pc = float(log[i]["pitch"]) * np.radians(args.max_tilt_deg)
        r, p = roll_m + mean_gain * (rc - roll_m), pitch_m + mean_gain * (pc - pitch_m)
        roll_m += end_gain * (rc - roll_m)
        pitch_m += end_gain * (pc - pitch_m)
        ax, ay = g * np.tan(p), -g * np.tan(r)
        c, s = np.cos(yaw[i]), np.sin(yaw[i])
        u[i] = [c * ax - s * ay, s * ax + c * ay]
        known[i] = True
    v = np.gradient(gt, t, axis=0)
    flown = np.zeros((n, 2))
    flown[1:] = (v[1:] - v[:-1]) / dt
    flown = moving_average(flown)
    for k in range(0, 14):
        a = np.zeros((n, 2))
        ok = np.zeros(n, bool)
        for i in range(k + 1, n):
            if known[i - k]:
                a[i] = u[i - k] - args.drag_per_s * v[i - 1]
                ok[i] = True
        a = moving_average(a)
        idx = np.array([i for i in range(20, n - 20) if ok[i - 6:i + 6].all()])
        res = np.sqrt(np.mean((flown[idx] - a[idx]) ** 2))
        print("K %2d  flown %.3f  residual %.3f m/s^2  corr x %.3f  y %.3f" % (
            k, np.sqrt(np.mean(flown[idx] ** 2)), res, np.corrcoef(flown[idx, 0], a[idx, 0])[0, 1],
            np.corrcoef(flown[idx, 1], a[idx, 1])[0, 1]))


if __name__ == "__main__":
    main()
