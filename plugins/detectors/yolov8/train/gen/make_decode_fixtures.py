#!/usr/bin/python3
"""Writes the fixtures of the homography code decode (code_decode.py) for a later C++ test:
tests/data/code_decode/*.png (grey crops, lossless) and tests/data/code_decode/reference.txt,
one line per crop:

    file family expected_id expected_rotation x1 y1 x2 y2 x3 y3 x4 y4 | ok id rotation hamming

(corners as given to the decoder, TL TR BR BL in OpenCV pixels of the crop; expected_id -1 =
must be rejected; after `|` the Python reference's result with max_hamming 2). Clean and
blurred crops of the four families, a small one, one with the corners handed over a quarter
turn off (rotation 1), and a wrong-code crop (a tag36h11-layout square whose bits are at least
6 bits from every code under every rotation).

    /usr/bin/python3 make_decode_fixtures.py
"""
import math
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import apriltag_lib as A  # noqa: E402
import code_decode as D  # noqa: E402
import generate as G  # noqa: E402

OUT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "data",
                                    "code_decode"))
MAX_HAMMING = 2


def render(cells, fam, px, rot_deg, tilt_deg, rng, size=128, bg=0.55):
    img = np.full((size, size, 3), bg, np.float32)
    img += (rng.random((size, size, 1)).astype(np.float32) - 0.5) * 0.1
    bs, wb = A.border_square(fam)
    tw = A.family(fam).contents.total_width
    cell_px = 16
    tex, origin = G.cells_texture(cells, (1.0, 1.0), (1.0, 1.0), cell_px, np.full(3, 0.08), np.full(3, 0.92))
    th, tww = tex.shape[:2]
    f = 700.0
    c = np.array([(size - 1) / 2, (size - 1) / 2])
    R = G.rot_axis((math.cos(0.6), math.sin(0.6), 0), math.radians(tilt_deg)) @ G.rot_axis((0, 0, 1),
                                                                                         math.radians(rot_deg))
    t = np.array([rng.uniform(-3, 3) / px, rng.uniform(-3, 3) / px, f / px])
    src = np.array([[-0.5, -0.5], [tww - 0.5, -0.5], [tww - 0.5, th - 0.5], [-0.5, th - 0.5]])
    plane = ((src + 0.5 - np.array(origin)) / cell_px - tw / 2.0) / wb
    q, _ = G.project(R, t, f, c, plane)
    G.paste_planar(img, tex, cv2.getPerspectiveTransform(src.astype(np.float32), q.astype(np.float32)))
    sq = np.array([[bs, bs], [bs + wb, bs], [bs + wb, bs + wb], [bs, bs + wb]], float)
    corners, _ = G.project(R, t, f, c, (sq - tw / 2.0) / wb)
    return img[..., 0], corners


def finish(grey, motion=0.0, sigma=0.0, noise=0.0, rng=None):
    if motion:
        grey = cv2.filter2D(grey, -1, G.motion_kernel(motion, 0.5), borderType=cv2.BORDER_REFLECT)
    if sigma:
        grey = cv2.GaussianBlur(grey, (0, 0), sigma)
    if noise:
        grey = grey + rng.standard_normal(grey.shape).astype(np.float32) * noise / 255
    return np.clip(grey * 255 + 0.5, 0, 255).astype(np.uint8)


def wrong_code_cells(rng):
    fam = "tag36h11"
    L = D.layout(fam)
    base = A.tag_cells(fam, 0).copy()
    while True:
        bits = rng.integers(0, 2, L["info"]["nbits"]).astype(np.uint8)
        dmin = min(int((L["code_bits"] != bits[L["perms"][k]][None]).sum(1).min()) for k in range(4))
        if dmin >= 6:
            break
    cells = base.copy()
    for i, (x, y) in enumerate(zip(L["bx"], L["by"])):
        cells[y, x] = 255 if bits[i] else 0
    return cells, dmin


def main():
    os.makedirs(OUT, exist_ok=True)
    rng = np.random.default_rng(4_000_123)
    cases = [  # name, family, id, px, rot, tilt, motion, sigma, noise, roll
        ("clean_36h11_7", "tag36h11", 7, 70, 12, 10, 0, 0, 0, 0),
        ("clean_36h11_300_rot130_tilt40", "tag36h11", 300, 70, 130, 40, 0, 0, 0, 0),
        ("clean_25h9_12", "tag25h9", 12, 60, 250, 25, 0, 0, 0, 0),
        ("clean_16h5_20", "tag16h5", 20, 55, 75, 30, 0, 0, 0, 0),
        ("clean_41h12_1500", "tagStandard41h12", 1500, 48, 300, 20, 0, 0, 0, 0),
        ("motion4_36h11_42", "tag36h11", 42, 64, 200, 15, 4.0, 0, 2, 0),
        ("gauss1.2_noise_41h12_77", "tagStandard41h12", 77, 46, 45, 35, 0, 1.2, 6, 0),
        ("small24_36h11_5", "tag36h11", 5, 24, 160, 20, 0, 0.6, 0, 0),
        ("rolled_36h11_100", "tag36h11", 100, 64, 20, 10, 0, 0, 0, 1),
    ]
    lines = []
    for name, fam, idx, px, rot, tilt, motion, sigma, noise, roll in cases:
        grey, corners = render(A.tag_cells(fam, idx), fam, px, rot, tilt, rng)
        grey = finish(grey, motion, sigma, noise, rng)
        given = np.roll(corners, -roll, axis=0)  # given[i] = true[(i + roll) % 4]
        res = D.decode(grey, given, fam, MAX_HAMMING)
        exp_rot = (4 - roll) % 4  # true[i] = given[(i + k) % 4]
        cv2.imwrite(os.path.join(OUT, name + ".png"), grey)
        lines.append((name + ".png", fam, idx, exp_rot, given, res))
    cells, dmin = wrong_code_cells(rng)
    grey, corners = render(cells, "tag36h11", 70, 33, 15, rng)
    grey = finish(grey)
    res = D.decode(grey, corners, "tag36h11", MAX_HAMMING)
    cv2.imwrite(os.path.join(OUT, "wrong_code_36h11.png"), grey)
    lines.append(("wrong_code_36h11.png", "tag36h11", -1, -1, corners, res))
    with open(os.path.join(OUT, "reference.txt"), "w") as f:
        f.write("# file family expected_id expected_rotation x1 y1 x2 y2 x3 y3 x4 y4 | ok id rotation hamming\n")
        f.write(f"# code_decode.py, max_hamming {MAX_HAMMING}; corners TL TR BR BL as handed to the decoder "
                "(OpenCV pixels); true corners = given[(i + rotation) % 4]; the wrong code is "
                f"{dmin} bits from every tag36h11 code under every rotation\n")
        bad = 0
        for file, fam, idx, rot, c, r in lines:
            f.write(f"{file} {fam} {idx} {rot} " + " ".join(f"{v:.4f}" for v in c.reshape(-1)) +
                    f" | {int(r['ok'])} {r['id']} {r['rotation']} {r['hamming']}\n")
            good = (r["id"] == idx and r["rotation"] == rot) if idx >= 0 else not r["ok"]
            bad += not good
            print(f"{file:36s} expected id {idx:5d} rot {rot:2d} -> ok {int(r['ok'])} id {r['id']:5d} "
                  f"rot {r['rotation']:2d} hamming {r['hamming']} margin {r['margin']:.2f} {'OK' if good else 'FAIL'}")
    print(f"wrote {len(lines)} fixtures to {OUT}; {bad} differ from what is expected")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
