#!/usr/bin/python3
"""Writes the fixtures of the soft-decision code read (code_decode.soft_decode) for the C++ test
(test_yolov8_code_reader): blurred crops that the bit-by-bit read rejects through their true
corners and the soft read reads (motion blur and defocus, tag36h11 and tagStandard41h12), and
tests/data/code_decode/soft_reference.txt, one line per crop (these and those of
make_decode_fixtures.py):

    file family expected_id expected_rotation x1 y1 x2 y2 x3 y3 x4 y4 | ok id rotation distance gap

(after `|` the Python reference's result at the family's default limits; tag16h5 has none and is
listed with limits 0 / 0, which accept only a perfect, unambiguous read).

    /usr/bin/python3 make_soft_decode_fixtures.py
"""
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import apriltag_lib as A  # noqa: E402
import code_decode as D  # noqa: E402
import make_decode_fixtures as F  # noqa: E402

OUT = F.OUT
# The family's default limits; tag16h5, which has none, at 0 / 0.
LIMITS = {**D.DEFAULT_SOFT_LIMITS, "tag16h5": (0.0, 0.0)}


def main():
    rng = np.random.default_rng(5_000_321)
    cases = [  # name, family, id, px, rot, tilt, motion sweep, sigma sweep, noise
        ("motionblur_36h11_211", "tag36h11", 211, 30, 70, 20, [6, 7, 8, 9, 10], [0], 3),
        ("defocus_36h11_9", "tag36h11", 9, 40, 300, 30, [0], [2.0, 2.25, 2.5, 2.75], 3),
        ("defocus_41h12_333", "tagStandard41h12", 333, 24, 120, 25, [0], [1.0, 1.25, 1.5, 1.75, 2.0, 2.5], 3),
    ]
    made = []
    for name, fam, idx, px, rot, tilt, motions, sigmas, noise in cases:
        found = None
        for motion in motions:
            for sigma in sigmas:
                state = rng.bit_generator.state
                grey, corners = F.render(A.tag_cells(fam, idx), fam, px, rot, tilt, rng)
                grey = F.finish(grey, motion, sigma, noise, rng)
                hard = D.decode(grey, corners, fam)
                soft = D.soft_decode(grey, corners, fam, *LIMITS[fam])
                if not (hard["ok"] and hard["id"] == idx) and soft["ok"] and soft["id"] == idx and soft["rotation"] == 0:
                    found = (grey, corners, motion, sigma, hard["hamming"])
                    break
                rng.bit_generator.state = state
                rng.random()  # the next try draws other noise
            if found:
                break
        if not found:
            print(f"{name}: no blur in the sweep that the bit read rejects and the soft read reads")
            return 1
        grey, corners, motion, sigma, ham = found
        cv2.imwrite(os.path.join(OUT, name + ".png"), grey)
        print(f"{name}: motion {motion} px, defocus sigma {sigma}: bit read Hamming {ham} (rejected), soft read ok")
        made.append((name + ".png", fam, idx, 0, corners))
    rows = []
    for line in open(os.path.join(OUT, "reference.txt")):
        if line.startswith("#"):
            continue
        f = line.split("|")[0].split()
        rows.append((f[0], f[1], int(f[2]), int(f[3]), np.array([float(v) for v in f[4:12]]).reshape(4, 2)))
    rows += made
    with open(os.path.join(OUT, "soft_reference.txt"), "w") as out:
        out.write("# file family expected_id expected_rotation x1 y1 x2 y2 x3 y3 x4 y4 | ok id rotation distance gap\n")
        out.write("# code_decode.py soft_decode at the family's default limits (tag36h11 2.5/2, tag25h9 1/2, "
                  "tagStandard41h12 2.5/1.5; tag16h5 0/0); the motionblur_/defocus_ crops are rejected by the "
                  "bit-by-bit read (max_hamming 2)\n")
        for file, fam, idx, rot, c in rows:
            grey = cv2.imread(os.path.join(OUT, file), cv2.IMREAD_GRAYSCALE)
            r = D.soft_decode(grey, c, fam, *LIMITS[fam])
            out.write(f"{file} {fam} {idx} {rot} " + " ".join(f"{v:.4f}" for v in c.reshape(-1)) +
                      f" | {int(r['ok'])} {r['id']} {r['rotation']} {r['distance']:.6f} {r['gap']:.6f}\n")
            print(f"{file:36s} expected {idx:5d}/{rot} -> ok {int(r['ok'])} id {r['id']:5d} rot {r['rotation']:2d} "
                  f"distance {r['distance']:.3f} gap {r['gap']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
