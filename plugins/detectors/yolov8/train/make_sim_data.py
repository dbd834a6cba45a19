#!/usr/bin/python3
"""Renders the training, validation and test sets with the sim source, through yolov8-dataset.

    /usr/bin/python3 make_sim_data.py --out data/sim [--splits train val test] [--scale 1.0]

Every flight is one lap of the spiral eight, the rectangular eight, or a random closed
min-snap flight through the room, at one of the presets (clean, paper, hard), with its own
seeds (noise, textures, occluders), speed, altitude, centre, size and heading (fixed, jittered
or looking at the markers). The frame rate of each flight is chosen so that it gives about
`frames_per_flight` images: consecutive 30 FPS frames are near-duplicates, distinct flights
are not. Seeds are disjoint between splits (train 1000+, val 2000+, test 3000+).
Sizes default to the paper's: 9,128 train / 5,016 val / 3,148 test images.
"""
import argparse
import os
import random
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PIPELINE = os.path.join(HERE, "sim_dataset.yaml")
SIZES = dict(train=9128, val=5016, test=3148)
SEED_BASE = dict(train=1000, val=2000, test=3000)
PRESETS = [("clean", 0.2), ("paper", 0.45), ("hard", 0.35)]
TRAJ = [("spiral_eight", 0.4), ("rect_eight", 0.4), ("waypoints", 0.2)]
LAP_S = dict(spiral_eight=37.0, rect_eight=48.0)  # one lap at 0.4 m/s and the default size (measured)


def pick(rng, table):
    r, acc = rng.random(), 0.0
    for name, p in table:
        acc += p
        if r < acc:
            return name
    return table[-1][0]


def random_waypoints(rng, path):
    """A closed random flight inside the flight area, facing the wall (look_at yaw)."""
    n = rng.randint(5, 9)
    pts = []
    for _ in range(n):
        pts.append([round(rng.uniform(0.8, 5.3), 3), round(rng.uniform(1.0, 4.8), 3), round(rng.uniform(0.5, 1.8), 3)])
    with open(path, "w") as f:
        f.write("closed: true\nwaypoints:\n")
        for p in pts:
            f.write(f"  - [{p[0]}, {p[1]}, {p[2]}]\n")
    length = sum(((pts[i][0] - pts[i - 1][0]) ** 2 + (pts[i][1] - pts[i - 1][1]) ** 2) ** 0.5 for i in range(n))
    return length


def flight_args(rng, split, k, tmpdir, frames):
    preset, traj = pick(rng, PRESETS), pick(rng, TRAJ)
    seed = SEED_BASE[split] * 10 + k
    speed = round(rng.uniform(0.3, 1.0), 3)
    s = [f"source.preset={preset}", f"source.trajectory={traj}", f"source.seed={seed}",
         f"source.texture_seed={seed}", f"source.speed={speed}"]
    if traj == "waypoints":
        wp = os.path.join(tmpdir, f"{split}_{k}_waypoints.yaml")
        length = random_waypoints(rng, wp)
        s += [f"source.waypoints_file={wp}", "source.yaw_mode=look_at"]
        lap = 1.15 * length / speed
    else:
        sx, sy = round(rng.uniform(2.6, 4.2), 2), round(rng.uniform(2.2, 3.4), 2)
        cx, cy = round(rng.uniform(2.65, 3.45), 2), round(rng.uniform(2.6, 3.2), 2)
        alt = round(rng.uniform(0.6, 1.5), 2)
        s += [f"source.size=[{sx}, {sy}]", f"source.center=[{cx}, {cy}]", f"source.altitude={alt}"]
        if traj == "spiral_eight":
            s.append(f"source.altitude_amplitude={round(rng.uniform(0.0, min(0.3, alt - 0.4)), 2)}")
        mode = rng.random()
        if mode < 0.4:
            s.append("source.yaw_mode=look_at")
        else:
            s.append(f"source.yaw_deg={round(rng.uniform(75, 105), 1)}")
        lap = LAP_S[traj] * (0.4 / speed) * (sx + sy) / 6.6
    fps = max(1.0, min(30.0, frames / lap))  # the sim accepts 1..1000
    s.append(f"source.fps={round(fps, 3)}")
    return f"{preset}_{traj}_s{seed}", s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--splits", nargs="+", default=["train", "val", "test"])
    ap.add_argument("--scale", type=float, default=1.0, help="multiply the paper's sizes by this")
    ap.add_argument("--frames-per-flight", type=int, default=150)
    ap.add_argument("--tool", default=os.path.join(HERE, "../../../../build/bin/yolov8-dataset"))
    a = ap.parse_args()
    tmpdir = os.path.join(a.out, "flights")
    os.makedirs(tmpdir, exist_ok=True)
    for split in a.splits:
        target = int(SIZES[split] * a.scale)
        rng = random.Random(SEED_BASE[split])
        done, k, t0 = 0, 0, time.time()
        img_dir = os.path.join(a.out, "images", split)
        while done < target:
            name, sets = flight_args(rng, split, k, tmpdir, a.frames_per_flight)
            k += 1
            want = min(a.frames_per_flight, target - done)
            if os.path.isdir(img_dir) and any(f.startswith(name + "_") for f in os.listdir(img_dir)):
                done += sum(1 for f in os.listdir(img_dir) if f.startswith(name + "_"))
                continue  # rendered by an earlier, interrupted run
            cmd = [a.tool, PIPELINE, "--out", a.out, "--split", split, "--prefix", name, "--max", str(want)]
            for x in sets:
                cmd += ["--set", x]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                print(f"flight {name} failed ({r.returncode}): {r.stderr.strip()}", file=sys.stderr, flush=True)
                continue
            n = int(r.stdout.split(":")[1].split()[0])
            done += n
            print(f"{split}: {done}/{target} ({r.stdout.strip()}) {time.time() - t0:.0f} s", flush=True)


if __name__ == "__main__":
    main()
