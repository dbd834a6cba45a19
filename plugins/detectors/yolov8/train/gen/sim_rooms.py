#!/usr/bin/python3
"""Class-agnostic training chunks rendered in the sim's rooms (issue 14, point 1): the sim source
(plugins/sources/sim, through build/bin/yolov8-dataset) flies its lab — its walls, floor, lighting,
presets clean / paper / hard, noise, motion blur, occluders — past a random map written for each
flight: 4-10 markers of one family (tag36h11 45 %, tag25h9 15 %, tag16h5 15 %, tagStandard41h12
25 %, as generate.py), ids drawn from the whole family, 0.06-0.30 m, turned 0-360 deg in their plane
and tilted up to 40 deg out of the wall, on the wall the sim's flights face. The flights are those
of train/make_sim_data.py (spiral eight, rectangular eight, random min-snap; speed, altitude,
heading), with their own seeds.

Each chunk is a YOLO data root like generate.py's (`OUT/sim_train_NNNNNNN/images/train`,
`labels/train`, `data.yaml`), written under `.tmp` and renamed when complete, existing chunks
skipped; the label's class is rewritten from the map's id order to the family's index in
apriltag_lib.FAMILIES (class = family, as the class-agnostic training wants), and
`markers_train.csv` keeps the family and id of every label. Seeds: chunk c, flight f uses
5,000,000 + 100 c + f (train 1,000,000+, val 2,000,000+ and the generalisation set 3,000,000+ are
generate.py's). `--check` decodes every frame with libapriltag (decimate 1) and reports how many
labelled markers it reads with the label's family, id and corners (within 1 px).

    /usr/bin/python3 sim_rooms.py --out ../../../../../data/agnostic --chunks 8 [--flights 10] [--frames 50]

To train on them, add OUT/sim_train_* to the config's data_glob (the running training reads
train_* only).
"""
import argparse
import csv
import math
import os
import random
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
import apriltag_lib as A  # noqa: E402
import make_sim_data as S  # noqa: E402

WEIGHTS = [("tag36h11", 0.45), ("tag25h9", 0.15), ("tag16h5", 0.15), ("tagStandard41h12", 0.25)]
WALL_Y = 6.0          # the lab's marker wall (pipelines/config/lab_wall_map.yaml), markers face -y
WALL_X = (0.35, 5.75)
WALL_Z = (0.25, 2.2)
SEED_BASE = 5_000_000


def random_map(rng, path):
    """4-10 non-overlapping markers of one family on the wall; returns (family, sorted ids)."""
    fam = S.pick(rng, WEIGHTS)
    n = rng.randint(4, 10)
    ncodes = A.family(fam).contents.ncodes
    ids = rng.sample(range(ncodes), min(n, ncodes))
    placed = []
    for idx in ids:
        for _ in range(50):
            size = round(rng.uniform(0.06, 0.30), 3)
            r = 0.75 * size + 0.05  # the marker with its white margin, turned any way
            x, z = rng.uniform(WALL_X[0] + r, WALL_X[1] - r), rng.uniform(WALL_Z[0] + r, WALL_Z[1] - r)
            if all((x - px) ** 2 + (z - pz) ** 2 > (r + pr) ** 2 for px, pz, pr, *_ in placed):
                tilt_ud, tilt_lr = rng.uniform(-40, 40), rng.uniform(-40, 40)
                if rng.random() < 0.4:
                    tilt_ud, tilt_lr = tilt_ud * 0.25, tilt_lr * 0.25
                # In front of the wall however it is tilted (the sim draws markers as planes).
                # (corner at half a diagonal, plus the sim's white margin, 0.05 m by default).
                tilt = math.radians(math.hypot(tilt_ud, tilt_lr))
                y = WALL_Y - (0.71 * size + 0.05) * math.sin(min(tilt, math.pi / 2)) - 0.01
                placed.append((x, z, r, idx, size, y, tilt_ud, rng.uniform(0, 360), tilt_lr))
                break
    with open(path, "w") as f:
        f.write(f"family: {fam}\nmarkers:\n")
        # rpy [90, p, y]: roll 90 stands the marker on the wall (marker z -> world -y); pitch is then
        # about the wall's normal (the in-plane turn), yaw and the roll's offset tilt it out of the wall.
        for x, z, _, idx, size, y, tud, rot, tlr in placed:
            f.write(f"  - {{id: {idx}, size: {size}, position: [{x:.3f}, {y:.3f}, {z:.3f}], "
                    f"rpy_deg: [{90 + tud:.1f}, {rot:.1f}, {tlr:.1f}]}}\n")
    return fam, sorted(p[3] for p in placed)


def relabel(tmp, prefix, fam, ids, rows):
    """Class k of the tool (k-th id of the map, ascending) -> the family's class; records the ids."""
    cls = A.FAMILIES.index(fam)
    lab_dir = os.path.join(tmp, "labels", "train")
    for name in sorted(os.listdir(lab_dir)):
        if not name.startswith(prefix + "_"):
            continue
        p = os.path.join(lab_dir, name)
        out = []
        for line in open(p):
            v = line.split()
            if not v:
                continue
            rows.append((name[:-4], fam, ids[int(v[0])]))
            out.append(" ".join([str(cls)] + v[1:]))
        with open(p, "w") as f:
            f.write("".join(x + "\n" for x in out))


def check(tmp, rows):
    import cv2
    import numpy as np
    by = {}
    for image, fam, idx in rows:
        by.setdefault(image, []).append((fam, idx))
    dets = {f: A.Detector([f], decimate=1.0, max_hamming=1) for f in A.FAMILIES}
    read = total = wrong = 0
    for image, marks in by.items():
        img = cv2.imread(os.path.join(tmp, "images", "train", image + ".jpg"), cv2.IMREAD_GRAYSCALE)
        h, w = img.shape
        labels = [list(map(float, l.split())) for l in open(os.path.join(tmp, "labels", "train", image + ".txt"))]
        for (fam, idx), lab in zip(marks, labels):
            total += 1
            corners = np.array(lab[5:17]).reshape(4, 3)
            if (corners[:, 2] <= 0).any():
                continue
            c = corners[:, :2] * [w, h] - 0.5
            for f, i, _, _, dc in dets[fam].detect(img):
                if np.linalg.norm(dc - c, axis=1).max() < 1.0:
                    read += i == idx
                    wrong += i != idx
    return read, wrong, total


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--chunks", type=int, default=8)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--flights", type=int, default=10, help="flights per chunk")
    ap.add_argument("--frames", type=int, default=50, help="frames per flight")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--tool", default=os.path.join(HERE, "../../../../../build/bin/yolov8-dataset"))
    a = ap.parse_args()
    for c in range(a.first, a.first + a.chunks):
        final = os.path.join(a.out, f"sim_train_{c:07d}")
        if os.path.isdir(final):
            continue
        tmp = final + ".tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        os.makedirs(os.path.join(tmp, "flights"))
        rows = []
        for fl in range(a.flights):
            seed = SEED_BASE + 100 * c + fl
            rng = random.Random(seed)
            map_path = os.path.join(tmp, "flights", f"map_{fl}.yaml")
            fam, ids = random_map(rng, map_path)
            name, sets = S.flight_args(rng, "train", fl, os.path.join(tmp, "flights"), a.frames)
            sets = [x for x in sets if not x.startswith(("source.seed=", "source.texture_seed="))]
            sets += [f"source.seed={seed}", f"source.texture_seed={seed}", f"map={map_path}",
                     f"source.color={'false' if rng.random() < 0.3 else 'true'}"]
            prefix = f"sim{c:04d}_{fl:02d}_{fam}"
            cmd = [a.tool, S.PIPELINE, "--out", tmp, "--split", "train", "--prefix", prefix, "--max", str(a.frames),
                   "--ids", ",".join(map(str, ids))]
            for x in sets:
                cmd += ["--set", x]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0 and "cannot simulate this pipeline" in r.stderr:
                # a random flight the sim refuses (it leaves the room): its seed always does, so
                # the chunk has one flight fewer, the same on every machine
                print(f"flight {prefix} skipped: {r.stderr.strip()}", flush=True)
                continue
            if r.returncode != 0:
                raise SystemExit(f"flight {prefix} failed ({r.returncode}): {r.stderr.strip()}")
            relabel(tmp, prefix, fam, ids, rows)
            print(f"chunk {c} flight {fl}: {fam} ids {ids[:4]}... {r.stdout.strip()}", flush=True)
        with open(os.path.join(tmp, "markers_train.csv"), "w", newline="") as f:
            wr = csv.writer(f)
            wr.writerow(["image", "family", "id"])
            wr.writerows(rows)
        with open(os.path.join(tmp, "data.yaml"), "w") as f:
            f.write(f"path: .\ntrain: images/train\nnc: {len(A.FAMILIES)}\nnames: {A.FAMILIES}\nkpt_shape: [4, 3]\n")
        if a.check:
            read, wrong, total = check(tmp, rows)
            print(f"chunk {c}: libapriltag (decimate 1) reads {read} of {total} labelled markers with the label's "
                  f"family, id and corners (within 1 px); {wrong} with another id", flush=True)
        os.rename(tmp, final)


if __name__ == "__main__":
    main()
