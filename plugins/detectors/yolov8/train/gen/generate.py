#!/usr/bin/python3
"""Synthetic training data for a class-agnostic marker detector: printed AprilTag markers
(libapriltag's own code books and images) of several families on photographic and texture
backgrounds, with distractors and camera degradations. Writes YOLO pose data (the format
train/data.py reads and the yolo_dataset sink writes):

    OUT/images/SPLIT/NAME.jpg
    OUT/labels/SPLIT/NAME.txt   class cx cy w h x1 y1 v1 ... x4 y4 v4 (normalised; TL TR BR BL;
                                v = 2 inside the image, 0 outside, with the true position)
    OUT/markers_SPLIT.csv       per marker: family, id, corners in pixels, size, tilt, blur ...
    OUT/data.yaml               nc, names (class = family), kpt_shape

class = index of the marker's family in apriltag_lib.FAMILIES; the id is not a class (it is
read from the code). Image k of a split is drawn from a generator seeded by
(seed, k) only, so any range of images can be (re)made in any order: `--start`/`--count`
make chunks, and a chunk already on disk is skipped.

    /usr/bin/python3 generate.py --out DATA --split train --start 0 --count 20000 --chunk 500
    /usr/bin/python3 generate.py --out DATA --split val --count 300

Each chunk is its own data root DATA/SPLIT_START/ (written as SPLIT_START.tmp and renamed when
complete, so a training run that rescans DATA/train_* never reads half a chunk).

Splits use disjoint seed ranges (SPLIT_SEEDS); the generalisation set (make_generalisation_set.py)
uses its own seeds, held-out backgrounds and its own settings (PROFILES['generalisation']).
"""
import argparse
import csv
import math
import os
import shutil
import string
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import apriltag_lib as A  # noqa: E402
import backgrounds as B  # noqa: E402

SPLIT_SEEDS = {"train": 1_000_000, "val": 2_000_000, "generalisation": 3_000_000, "fixtures": 4_000_000}

PROFILES = {
    # the training distribution
    "train": dict(
        size=(856, 480), family_weights=[0.45, 0.15, 0.15, 0.25], markers=(1, 8), empty_p=0.04,
        marker_px=(8, 400), tilt_max=70.0, focal=(350, 1400), margin_cells=(0.0, 3.0), tight_margin_p=0.1,
        partial_p=0.1, distractors=(0, 6), neg_family_p=0.3, photo_p=0.62, pattern_p=0.2,
        grey_p=0.3, gradient_p=0.7, shadow_p=0.35, glare_p=0.25, motion_p=0.35, motion_px=(1.0, 16.0),
        defocus_p=0.3, defocus_px=(0.4, 3.0), noise_p=0.75, noise_sigma=(1.0, 14.0), jpeg_q=(35, 95),
        occlusion_p=0.15, occlusion_frac=(0.05, 0.3), contrast=(0.25, 1.0),
    ),
}
# More tagStandard41h12, the family the one-class model found least (docs/model.md): training
# chunks 12000 on of the second one-class run (configs/agnostic2_w0125_448.yaml).
PROFILES["train_41h12"] = dict(PROFILES["train"], family_weights=[0.25, 0.15, 0.15, 0.45])
# The frozen generalisation set: other backgrounds (held-out pool), other camera, other mix.
PROFILES["generalisation"] = dict(
    PROFILES["train"], size=(640, 360), family_weights=[0.4, 0.2, 0.2, 0.2], markers=(1, 6), marker_px=(10, 300),
    focal=(300, 900), margin_cells=(0.2, 2.0), photo_p=0.75, pattern_p=0.25, motion_px=(1.0, 12.0),
    motion_p=0.4, defocus_p=0.35, noise_sigma=(2.0, 12.0), jpeg_q=(50, 92), distractors=(0, 4), empty_p=0.03,
    grey_p=0.4, glare_p=0.2, shadow_p=0.4, occlusion_p=0.1,
)


# ---- geometry --------------------------------------------------------------------------------

def rot_axis(axis, angle):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def plane_pose(rng, px, centre, tilt_max, focal, W, H):
    """Camera-from-plane transform for a plane point (x, y) in units of the marker's side
    (x right, y down on the printed sheet): R, t, f, c. The marker of side 1 at the centre
    appears about `px` pixels wide when seen face-on."""
    f = rng.uniform(*focal)
    c = np.array([(W - 1) / 2.0, (H - 1) / 2.0])
    rot = rng.uniform(0, 2 * math.pi)
    # tilt: uniform in cos over [cos(tilt_max), 1] is "uniform on the sphere cap"; mix with uniform angle
    if rng.random() < 0.5:
        tilt = math.acos(rng.uniform(math.cos(math.radians(tilt_max)), 1.0))
    else:
        tilt = rng.uniform(0, math.radians(tilt_max))
    az = rng.uniform(0, 2 * math.pi)
    R = rot_axis((math.cos(az), math.sin(az), 0.0), tilt) @ rot_axis((0, 0, 1), rot)
    Z = f / px
    t = np.array([(centre[0] - c[0]) * Z / f, (centre[1] - c[1]) * Z / f, Z])
    return R, t, f, c, math.degrees(tilt), math.degrees(rot)


def project(R, t, f, c, pts):
    P = np.c_[pts, np.zeros(len(pts))] @ R.T + t
    return np.c_[f * P[:, 0] / P[:, 2] + c[0], f * P[:, 1] / P[:, 2] + c[1]], P[:, 2]


# ---- rendering of planar things ---------------------------------------------------------------

def paste_planar(img, tex, H_tex2img, alpha_tex=None):
    """Draws texture `tex` (float32 HxWxC in [0, 1] or HxW) through the homography into img
    (float32 HxWx3, in place), anti-aliased by 2x supersampling. OpenCV pixel convention on
    both sides. Returns the pasted alpha's ROI and position, or None."""
    th, tw = tex.shape[:2]
    corners = np.array([[-0.5, -0.5], [tw - 0.5, -0.5], [tw - 0.5, th - 0.5], [-0.5, th - 0.5]], np.float64)
    q = cv2.perspectiveTransform(corners[None], H_tex2img)[0]
    Hh, Ww = img.shape[:2]
    x0, y0 = max(int(math.floor(q[:, 0].min())) - 1, 0), max(int(math.floor(q[:, 1].min())) - 1, 0)
    x1, y1 = min(int(math.ceil(q[:, 0].max())) + 2, Ww), min(int(math.ceil(q[:, 1].max())) + 2, Hh)
    if x1 <= x0 or y1 <= y0:
        return None
    w, h = x1 - x0, y1 - y0
    # out pixel j <-> supersampled 2j + 0.5
    S = np.array([[2.0, 0, 0.5 - 2 * x0], [0, 2.0, 0.5 - 2 * y0], [0, 0, 1]])
    M = S @ H_tex2img
    if tex.ndim == 2:
        tex = tex[..., None]
    tex3 = np.ascontiguousarray(np.broadcast_to(tex, (th, tw, 3)) if tex.shape[2] == 1 else tex, np.float32)
    a = np.ones((th, tw), np.float32) if alpha_tex is None else alpha_tex.astype(np.float32)
    big = cv2.warpPerspective(tex3, M, (2 * w, 2 * h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    abig = cv2.warpPerspective(a, M, (2 * w, 2 * h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)
    col = cv2.resize(big, (w, h), interpolation=cv2.INTER_AREA)
    al = cv2.resize(abig, (w, h), interpolation=cv2.INTER_AREA)[..., None]
    roi = img[y0:y1, x0:x1]
    roi *= (1 - al)
    roi += col * al
    return al[..., 0], (x0, y0)


def cells_texture(cells, margin_lo, margin_hi, cell_px, ink, paper):
    """Texture of a family image (cells, 0/255) on a white sheet with margins (in cells) on
    each side (left, top) = margin_lo, (right, bottom) = margin_hi (negative cuts into the
    image). Returns tex float32 [0,1] HxWx3 and the texture pixel coordinates of the cells'
    origin (x, y of the edge of cell (0, 0))."""
    n = cells.shape[0]
    k = np.kron((cells > 0).astype(np.float32), np.ones((cell_px, cell_px), np.float32))
    mlx, mly = margin_lo
    mhx, mhy = margin_hi
    padl, padt = int(round(max(mlx, 0) * cell_px)), int(round(max(mly, 0) * cell_px))
    padr, padb = int(round(max(mhx, 0) * cell_px)), int(round(max(mhy, 0) * cell_px))
    k = np.pad(k, ((padt, padb), (padl, padr)), constant_values=1.0)
    cutl, cutt = int(round(max(-mlx, 0) * cell_px)), int(round(max(-mly, 0) * cell_px))
    cutr, cutb = int(round(max(-mhx, 0) * cell_px)), int(round(max(-mhy, 0) * cell_px))
    k = k[cutt:k.shape[0] - cutb, cutl:k.shape[1] - cutr]
    tex = ink[None, None, :] + k[..., None] * (paper - ink)[None, None, :]
    return tex.astype(np.float32), (padl - cutl, padt - cutt)


def random_colors(rng, contrast, grey_paper=False):
    c = rng.uniform(*contrast)
    paper_v = rng.uniform(0.55 + 0.45 * c, 1.0)
    ink_v = max(paper_v - c * rng.uniform(0.75, 1.0), 0.0) * rng.uniform(0.0, 1.0) ** 0.5 * 0.6
    paper = np.full(3, paper_v) * (1 + (0 if grey_paper else 1) * rng.normal(0, 0.04, 3))
    ink = np.full(3, ink_v) * (1 + rng.normal(0, 0.05, 3))
    return np.clip(ink, 0, 1), np.clip(paper, 0, 1)


# ---- backgrounds and distractors --------------------------------------------------------------

def make_background(rng, bgs, W, H, prof):
    u = rng.random()
    photos = [b for b in bgs if b[2] == "photo"]
    patterns = [b for b in bgs if b[2] == "pattern"]
    if u < prof["photo_p"] and photos:
        name, src, _ = photos[rng.integers(len(photos))]
        out = crop_warp(rng, src, W, H, tile=False)
    elif u < prof["photo_p"] + prof["pattern_p"] and patterns:
        name, src, _ = patterns[rng.integers(len(patterns))]
        out = crop_warp(rng, src, W, H, tile=True)
    else:
        name, out = "procedural", procedural_background(rng, W, H)
    if rng.random() < 0.2 and photos:  # a second picture blended in
        _, src2, _ = photos[rng.integers(len(photos))]
        a = rng.uniform(0.2, 0.5)
        out = out * (1 - a) + crop_warp(rng, src2, W, H, tile=False) * a
    return out.astype(np.float32), name


def crop_warp(rng, src, W, H, tile):
    sh, sw = src.shape[:2]
    if tile:
        reps_x, reps_y = int(math.ceil(2 * W / sw)) + 1, int(math.ceil(2 * H / sh)) + 1
        src = np.tile(src, (reps_y, reps_x, 1))
        sh, sw = src.shape[:2]
        scale = rng.uniform(0.4, 1.6)
    else:
        scale = max(W / sw, H / sh) * rng.uniform(1.0, 3.0)
    ang = rng.uniform(-20, 20) if rng.random() < 0.7 else rng.choice([90.0, 180.0, 270.0])
    M = cv2.getRotationMatrix2D((sw / 2, sh / 2), ang, scale)
    # put a random point of the source at the output centre
    cx, cy = rng.uniform(0.3, 0.7) * sw, rng.uniform(0.3, 0.7) * sh
    p = M @ np.array([cx, cy, 1.0])
    M[:, 2] += np.array([W / 2, H / 2]) - p
    if rng.random() < 0.5:
        M = np.array([[-1, 0, W - 1], [0, 1, 0]]) @ np.vstack([M, [0, 0, 1]])
    out = cv2.warpAffine(src, M, (W, H), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)
    return out.astype(np.float32) / 255.0


def procedural_background(rng, W, H):
    kind = rng.integers(4)
    if kind == 0:  # smooth noise field, coloured
        small = rng.random((rng.integers(2, 12), rng.integers(2, 12), 3))
        out = cv2.resize(small, (W, H), interpolation=cv2.INTER_CUBIC)
    elif kind == 1:  # fine noise texture
        small = rng.random((H // rng.integers(1, 8) + 1, W // rng.integers(1, 8) + 1, 1)).repeat(3, 2)
        out = cv2.resize(small, (W, H), interpolation=cv2.INTER_LINEAR)
        out = out * rng.uniform(0.2, 0.8) + rng.uniform(0.1, 0.6)
    elif kind == 2:  # flat wall with a gentle gradient
        out = np.ones((H, W, 3)) * rng.uniform(0.2, 0.95, 3)
    else:  # random rectangles and lines ("clutter")
        out = np.ones((H, W, 3)) * rng.uniform(0.2, 0.9, 3)
        for _ in range(rng.integers(5, 40)):
            col = tuple(float(v) for v in rng.uniform(0, 1, 3))
            p1 = (int(rng.integers(0, W)), int(rng.integers(0, H)))
            p2 = (int(p1[0] + rng.integers(-300, 300)), int(p1[1] + rng.integers(-200, 200)))
            if rng.random() < 0.5:
                cv2.rectangle(out, p1, p2, col, -1 if rng.random() < 0.6 else int(rng.integers(1, 6)))
            else:
                cv2.line(out, p1, p2, col, int(rng.integers(1, 8)), cv2.LINE_AA)
    return np.clip(out, 0, 1).astype(np.float32)


def distractor_texture(rng):
    """A planar non-marker: (texture float32 [0,1], nominal side in texture px). Kinds:
    checkerboard, bordered random grid of a size no learned family has (2, 10 or 12 data cells
    across; tag16h5 / 25h9 / 36h11 have 4 / 5 / 6), a negative family's
    real tag, a text card, a solid square / frame / concentric squares."""
    kind = rng.choice(["checker", "grid", "negfam", "text", "square"], p=[0.25, 0.12, 0.23, 0.25, 0.15])
    cp = 12
    if kind == "checker":
        r, c = int(rng.integers(2, 9)), int(rng.integers(2, 9))
        cells = ((np.arange(r)[:, None] + np.arange(c)[None]) % 2).astype(np.float32)
        k = np.kron(cells, np.ones((cp, cp), np.float32))
        k = np.pad(k, cp, constant_values=1.0)
    elif kind == "grid":
        n = int(rng.choice([2, 10, 12]))  # data cells across: no learned family has 4-6
        cells = (rng.random((n, n)) < 0.5).astype(np.float32)
        cells = np.pad(cells, 1, constant_values=0.0)
        cells = np.pad(cells, 1, constant_values=1.0)
        k = np.kron(cells, np.ones((cp, cp), np.float32))
    elif kind == "negfam":
        fam = A.NEGATIVE_FAMILIES[rng.integers(len(A.NEGATIVE_FAMILIES))]
        idx = int(rng.integers(min(A.family(fam).contents.ncodes, 5000)))
        cells = A.tag_cells(fam, idx).astype(np.float32) / 255.0
        cells = np.pad(cells, 1, constant_values=1.0)
        k = np.kron(cells, np.ones((cp, cp), np.float32))
    elif kind == "text":
        w, h = int(rng.integers(120, 400)), int(rng.integers(60, 300))
        k = np.ones((h, w), np.float32)
        y = int(rng.integers(18, 40))
        while y < h - 5:
            s = "".join(rng.choice(list(string.ascii_letters + string.digits + "  #%&"), int(rng.integers(3, 20))))
            sc = rng.uniform(0.5, 1.6)
            cv2.putText(k, s, (int(rng.integers(2, 20)), y), int(rng.choice([0, 1, 2, 3, 4, 6, 7])), sc, 0.0,
                        int(rng.integers(1, 4)), cv2.LINE_AA)
            y += int(30 * sc + rng.integers(4, 20))
    else:
        n = int(rng.integers(6, 12))
        cells = np.ones((n, n), np.float32)
        style = rng.integers(3)
        if style == 0:
            cells[1:-1, 1:-1] = 0
        elif style == 1:
            cells[1:-1, 1:-1] = 0
            cells[3:-3, 3:-3] = 1
        else:
            cells[1:-1, 1:-1] = 0
            cells[2:-2, 2:-2] = 1
            cells[3:-3, 3:-3] = 0
        k = np.kron(cells, np.ones((cp, cp), np.float32))
    return k, max(k.shape) * 0.8, kind


# ---- camera effects ---------------------------------------------------------------------------

def motion_kernel(length, angle):
    n = int(math.ceil(length)) | 1
    n = max(n, 3)
    k = np.zeros((n * 4, n * 4), np.float32)
    c = n * 2
    dx, dy = math.cos(angle) * length * 2, math.sin(angle) * length * 2
    cv2.line(k, (int(round(c - dx)), int(round(c - dy))), (int(round(c + dx)), int(round(c + dy))), 1.0, 1,
             cv2.LINE_AA)
    k = cv2.resize(k, (n, n), interpolation=cv2.INTER_AREA)
    return k / max(k.sum(), 1e-9)


def disk_kernel(r):
    n = int(math.ceil(r)) * 2 + 3
    s = 8
    yy, xx = np.mgrid[0:n * s, 0:n * s]
    c = (n * s - 1) / 2
    big = (((xx - c) ** 2 + (yy - c) ** 2) <= (r * s) ** 2).astype(np.float32)
    k = cv2.resize(big, (n, n), interpolation=cv2.INTER_AREA)
    return k / max(k.sum(), 1e-9)


def apply_camera(img, rng, prof, fx):
    H, W = img.shape[:2]
    if rng.random() < prof["gradient_p"]:
        g = rng.uniform(0.35, 1.35)
        ang = rng.uniform(0, 2 * math.pi)
        yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
        lin = ((xx - W / 2) * math.cos(ang) + (yy - H / 2) * math.sin(ang)) / max(W, H)
        field = g * (1 + rng.uniform(-1.2, 1.2) * lin)
        if rng.random() < 0.4:  # vignetting / spot light
            cx, cy = rng.uniform(0, W), rng.uniform(0, H)
            rr = ((xx - cx) ** 2 + (yy - cy) ** 2) / (rng.uniform(0.3, 1.2) * max(W, H)) ** 2
            field = field * (1 - rng.uniform(0.2, 0.7) * np.clip(rr, 0, 1))
        img *= np.clip(field, 0.05, 2.0)[..., None]
        fx["gain"] = round(float(g), 3)
    if rng.random() < prof["shadow_p"]:
        m = np.zeros((H, W), np.float32)
        pts = np.stack([rng.uniform(-0.2, 1.2, 5) * W, rng.uniform(-0.2, 1.2, 5) * H], 1).astype(np.int32)
        cv2.fillPoly(m, [cv2.convexHull(pts)], 1.0)
        m = cv2.GaussianBlur(m, (0, 0), rng.uniform(1, 25))
        img *= (1 - rng.uniform(0.3, 0.75) * m)[..., None]
        fx["shadow"] = 1
    if rng.random() < prof["glare_p"]:
        yy, xx = np.mgrid[0:H, 0:W].astype(np.float32)
        cx, cy = fx["glare_at"] if fx.get("glare_at") is not None and rng.random() < 0.6 else \
            (rng.uniform(0, W), rng.uniform(0, H))
        s = rng.uniform(8, 150)
        img += (rng.uniform(0.3, 1.5) * np.exp(-((xx - cx) ** 2 + (yy - cy) ** 2) / (2 * s * s)))[..., None]
        fx["glare"] = 1
    img = np.clip(img, 0, 1)
    fx["motion_px"] = 0.0
    fx["defocus_px"] = 0.0
    if rng.random() < prof["motion_p"]:
        L = math.exp(rng.uniform(math.log(prof["motion_px"][0]), math.log(prof["motion_px"][1])))
        img = cv2.filter2D(img, -1, motion_kernel(L, rng.uniform(0, math.pi)), borderType=cv2.BORDER_REFLECT)
        fx["motion_px"] = round(L, 2)
    if rng.random() < prof["defocus_p"]:
        r = rng.uniform(*prof["defocus_px"])
        if rng.random() < 0.5:
            img = cv2.filter2D(img, -1, disk_kernel(r), borderType=cv2.BORDER_REFLECT)
        else:
            img = cv2.GaussianBlur(img, (0, 0), r * 0.7)
        fx["defocus_px"] = round(r, 2)
    fx["noise"] = 0.0
    if rng.random() < prof["noise_p"]:
        s = rng.uniform(*prof["noise_sigma"]) / 255.0
        shot = rng.uniform(0, 1.0)
        sig = s * np.sqrt((1 - shot) + shot * 2 * np.clip(img, 0, 1))
        img = img + rng.standard_normal(img.shape).astype(np.float32) * sig
        fx["noise"] = round(s * 255, 2)
    out = np.clip(img * 255 + 0.5, 0, 255).astype(np.uint8)
    if rng.random() < prof["grey_p"]:
        out = cv2.cvtColor(cv2.cvtColor(out, cv2.COLOR_BGR2GRAY), cv2.COLOR_GRAY2BGR)
        fx["grey"] = 1
    return out


# ---- one image ----------------------------------------------------------------------------

def overlaps(box, boxes, thr=0.1):
    for b in boxes:
        ix = max(0, min(box[2], b[2]) - max(box[0], b[0]))
        iy = max(0, min(box[3], b[3]) - max(box[1], b[1]))
        inter = ix * iy
        a = (box[2] - box[0]) * (box[3] - box[1])
        if inter > thr * min(a, (b[2] - b[0]) * (b[3] - b[1])):
            return True
    return False


def render(seed, prof, bgs):
    """One image: (uint8 BGR image, list of marker dicts, image-level effects dict)."""
    rng = np.random.default_rng(seed)
    W, H = prof["size"]
    img, bg_name = make_background(rng, bgs, W, H, prof)
    fx = dict(background=bg_name)
    placed = []  # boxes of everything drawn, to limit overlaps

    def place_plane(px, allow_partial):
        for _ in range(20):
            if allow_partial:
                cxy = (rng.uniform(-0.05, 1.05) * W, rng.uniform(-0.05, 1.05) * H)
            else:
                m = min(px * 0.8, 0.45 * min(W, H))
                cxy = (rng.uniform(m, W - m), rng.uniform(m, H - m)) if 2 * m < min(W, H) else (W / 2, H / 2)
            R, t, f, c, tilt, rot = plane_pose(rng, px, cxy, prof["tilt_max"], prof["focal"], W, H)
            yield R, t, f, c, tilt, rot

    # distractors first (markers may be drawn over them, never the other way round)
    for _ in range(int(rng.integers(prof["distractors"][0], prof["distractors"][1] + 1))):
        tex, side_px, kind = distractor_texture(rng)
        px = math.exp(rng.uniform(math.log(12), math.log(300)))
        ink, paper = random_colors(rng, prof["contrast"])
        tex3 = ink[None, None] + tex[..., None] * (paper - ink)[None, None]
        for R, t, f, c, tilt, rot in place_plane(px, True):
            th, tw = tex.shape
            src = np.array([[-0.5, -0.5], [tw - 0.5, -0.5], [tw - 0.5, th - 0.5], [-0.5, th - 0.5]])
            plane = (src - [tw / 2, th / 2]) / side_px
            q, z = project(R, t, f, c, plane)
            if (z < 0.05 * t[2]).any():
                continue
            paste_planar(img, tex3, cv2.getPerspectiveTransform(src.astype(np.float32), q.astype(np.float32)))
            placed.append((q[:, 0].min(), q[:, 1].min(), q[:, 0].max(), q[:, 1].max()))
            break

    markers = []
    n_markers = 0 if rng.random() < prof["empty_p"] else int(rng.integers(prof["markers"][0], prof["markers"][1] + 1))
    marker_boxes = []
    for _ in range(n_markers):
        cls = int(rng.choice(len(A.FAMILIES), p=prof["family_weights"]))
        fam = A.FAMILIES[cls]
        info = A.family(fam).contents
        idx = int(rng.integers(info.ncodes))
        bs, wb = A.border_square(fam)
        tw_cells = info.total_width
        lo, hi = prof["marker_px"]
        px = math.exp(rng.uniform(math.log(lo), math.log(hi)))
        # white margin beyond the family's image, per side, in cells; families whose image
        # has a white ring (not reversed) may be cut into it (a tight print)
        ring = 0.0 if info.reversed_border else float(bs)
        if rng.random() < prof["tight_margin_p"] and ring > 0:
            base = rng.uniform(-0.7 * ring, 0.0)
        else:
            base = rng.uniform(*prof["margin_cells"]) * (rng.random() ** 1.5 if rng.random() < 0.5 else 1.0)
        m_lo = (base + rng.uniform(0, 0.5) * (rng.random() < 0.3), base + rng.uniform(0, 0.5) * (rng.random() < 0.3))
        m_hi = (base + rng.uniform(0, 0.5) * (rng.random() < 0.3), base + rng.uniform(0, 0.5) * (rng.random() < 0.3))
        cell_px = int(np.clip(round(2.5 * px / wb), 4, 48))
        ink, paper = random_colors(rng, prof["contrast"])
        tex, origin = cells_texture(A.tag_cells(fam, idx), m_lo, m_hi, cell_px, ink, paper)
        th, tww = tex.shape[:2]
        ok = False
        for R, t, f, c, tilt, rot in place_plane(px, rng.random() < prof["partial_p"]):
            # texture pixel coordinates of a cell-space point (X, Y): X * cell_px + origin - 0.5
            def tex_xy(X, Y):
                return np.array([X * cell_px + origin[0] - 0.5, Y * cell_px + origin[1] - 0.5])
            centre_cells = tw_cells / 2.0
            src = np.array([[-0.5, -0.5], [tww - 0.5, -0.5], [tww - 0.5, th - 0.5], [-0.5, th - 0.5]])
            # plane coords in marker sides: ((tex + 0.5 - origin) / cell_px - centre) / wb
            plane = ((src + 0.5 - np.array(origin)) / cell_px - centre_cells) / wb
            q, z = project(R, t, f, c, plane)
            if (z < 0.05 * t[2]).any():
                continue
            sq = np.array([[bs, bs], [bs + wb, bs], [bs + wb, bs + wb], [bs, bs + wb]], float)  # TL TR BR BL
            corners, _ = project(R, t, f, c, (sq - centre_cells) / wb)
            box = (corners[:, 0].min(), corners[:, 1].min(), corners[:, 0].max(), corners[:, 1].max())
            paper_box = (q[:, 0].min(), q[:, 1].min(), q[:, 0].max(), q[:, 1].max())
            inside = np.clip([box[0], box[1], box[2], box[3]], [-0.5, -0.5, -0.5, -0.5],
                             [W - 0.5, H - 0.5, W - 0.5, H - 0.5])
            area = (box[2] - box[0]) * (box[3] - box[1])
            vis_area = max(inside[2] - inside[0], 0) * max(inside[3] - inside[1], 0)
            if area <= 0 or vis_area < 0.6 * area:
                continue
            if math.sqrt(abs(cv2.contourArea(corners.astype(np.float32)))) < 0.75 * lo:
                continue  # steeply tilted small markers: keep the seen side >= 6 px
            if overlaps(paper_box, marker_boxes, 0.02):
                continue
            Hm = cv2.getPerspectiveTransform(src.astype(np.float32), q.astype(np.float32))
            paste_planar(img, tex, Hm)
            marker_boxes.append(paper_box)
            side = math.sqrt(abs(cv2.contourArea(corners.astype(np.float32))))
            markers.append(dict(cls=cls, family=fam, id=idx, corners=corners, side_px=side, tilt_deg=tilt,
                                rot_deg=rot, occluded=0.0))
            ok = True
            break
        if not ok:
            continue
        # partial occlusion of this marker
        if rng.random() < prof["occlusion_p"]:
            mk = markers[-1]
            cq = mk["corners"]
            frac = rng.uniform(*prof["occlusion_frac"])
            # a convex blob that covers about `frac` of the marker, entering from one side
            ctr = cq.mean(0)
            side_i = rng.integers(4)
            e0, e1 = cq[side_i], cq[(side_i + 1) % 4]
            mid = (e0 + e1) / 2
            inward = ctr - mid
            depth = 2 * frac
            pts = np.array([e0 + (e0 - e1) * rng.uniform(0, 0.3), e1 + (e1 - e0) * rng.uniform(0, 0.3),
                            e1 + inward * depth * rng.uniform(0.6, 1.4), e0 + inward * depth * rng.uniform(0.6, 1.4)])
            pts = pts + (mid - ctr) * rng.uniform(0.0, 0.6)
            m = np.zeros((H, W), np.float32)
            cv2.fillConvexPoly(m, np.round(pts * 4).astype(np.int32), 1.0, cv2.LINE_AA, 2)
            m = cv2.GaussianBlur(m, (0, 0), 0.7)[..., None]
            col = rng.uniform(0, 1, 3).astype(np.float32)
            img[:] = img * (1 - m) + col * m
            mk["occluded"] = round(float(frac), 3)
    fx["glare_at"] = tuple(markers[rng.integers(len(markers))]["corners"].mean(0)) if markers else None
    out = apply_camera(img, rng, prof, fx)
    fx.pop("glare_at", None)
    fx["jpeg_q"] = int(rng.integers(prof["jpeg_q"][0], prof["jpeg_q"][1] + 1))
    return out, markers, fx


def label_lines(markers, W, H):
    lines = []
    for m in markers:
        c = m["corners"]
        x1, y1 = max(c[:, 0].min(), -0.5), max(c[:, 1].min(), -0.5)
        x2, y2 = min(c[:, 0].max(), W - 0.5), min(c[:, 1].max(), H - 0.5)
        # normalised like the yolo_dataset sink: pixel edges at -0.5 .. size - 0.5
        cx, cy = ((x1 + x2) / 2 + 0.5) / W, ((y1 + y2) / 2 + 0.5) / H
        bw, bh = (x2 - x1) / W, (y2 - y1) / H
        v = [f"{m['cls']} {cx:.6f} {cy:.6f} {bw:.6f} {bh:.6f}"]
        for x, y in c:
            # outside the image: v = 0 with the true (out-of-range) position, which data.py uses
            # for the box and the corner order (the yolo_dataset sink writes "0 0 0" instead)
            vis = 2 if (-0.5 <= x <= W - 0.5 and -0.5 <= y <= H - 0.5) else 0
            v.append(f"{(x + 0.5) / W:.6f} {(y + 0.5) / H:.6f} {vis}")
        lines.append(" ".join(v))
    return lines


CSV_FIELDS = ["image", "family", "class", "id", "x1", "y1", "x2", "y2", "x3", "y3", "x4", "y4", "side_px",
              "tilt_deg", "rot_deg", "occluded", "motion_px", "defocus_px", "noise", "jpeg_q", "grey", "background"]


def write_data_yaml(out):
    p = os.path.join(out, "data.yaml")
    if not os.path.exists(p):
        with open(p, "w") as f:
            f.write("# class = marker family (class-agnostic in the id); corners TL TR BR BL\n")
            f.write(f"nc: {len(A.FAMILIES)}\nnames: {A.FAMILIES}\nkpt_shape: [4, 3]\n")


def generate(out, split, start, count, profile, pool, seed_base=None, log=print):
    prof = PROFILES[profile]
    seed_base = SPLIT_SEEDS[split] if seed_base is None else seed_base
    idir, ldir = os.path.join(out, "images", split), os.path.join(out, "labels", split)
    os.makedirs(idir, exist_ok=True)
    os.makedirs(ldir, exist_ok=True)
    write_data_yaml(out)
    csv_path = os.path.join(out, f"markers_{split}.csv")
    bgs = B.load_backgrounds(pool, log=log)
    rows = []
    t0 = time.time()
    W, H = prof["size"]
    for k in range(start, start + count):
        name = f"{split}_{k:07d}"
        img, markers, fx = render(seed_base + k, prof, bgs)
        cv2.imwrite(os.path.join(idir, name + ".jpg"), img, [cv2.IMWRITE_JPEG_QUALITY, fx["jpeg_q"]])
        with open(os.path.join(ldir, name + ".txt"), "w") as f:
            f.write("\n".join(label_lines(markers, W, H)) + ("\n" if markers else ""))
        for m in markers:
            c = m["corners"]
            rows.append([name + ".jpg", m["family"], m["cls"], m["id"]] + [f"{v:.4f}" for v in c.reshape(-1)] +
                        [f"{m['side_px']:.2f}", f"{m['tilt_deg']:.1f}", f"{m['rot_deg']:.1f}", m["occluded"],
                         fx["motion_px"], fx["defocus_px"], fx["noise"], fx["jpeg_q"], fx.get("grey", 0),
                         fx["background"]])
        if (k - start + 1) % 100 == 0:
            log(f"{split}: {k - start + 1}/{count} images, {(time.time() - t0) / (k - start + 1):.3f} s/image")
    with open(csv_path + ".tmp", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CSV_FIELDS)
        w.writerows(rows)
    os.replace(csv_path + ".tmp", csv_path)  # the chunk counts as made only once this exists
    return count


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True, help="folder of chunks: OUT/SPLIT_START/ is one YOLO data root")
    ap.add_argument("--split", default="train", choices=sorted(SPLIT_SEEDS))
    ap.add_argument("--start", type=int, default=0, help="index of the first image")
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--chunk", type=int, default=0, help="images per chunk (default: all in one)")
    ap.add_argument("--profile", default=None, help="generator settings (default: train, or generalisation)")
    ap.add_argument("--pool", default=None, choices=["train", "heldout"], help="backgrounds (default by split)")
    a = ap.parse_args()
    profile = a.profile or ("generalisation" if a.split == "generalisation" else "train")
    pool = a.pool or ("heldout" if a.split == "generalisation" else "train")
    chunk = a.chunk or a.count
    log = lambda m: print(time.strftime("%H:%M:%S ") + m, flush=True)  # noqa: E731
    for s in range(a.start, a.start + a.count, chunk):
        final = os.path.join(a.out, f"{a.split}_{s:07d}")
        if os.path.exists(final):
            log(f"{final} exists: skipped")
            continue
        tmp = final + ".tmp"
        shutil.rmtree(tmp, ignore_errors=True)
        generate(tmp, a.split, s, min(chunk, a.start + a.count - s), profile, pool, log=log)
        os.replace(tmp, final)  # a chunk appears only when complete (training rescans for chunks)
        log(f"{final} done")


if __name__ == "__main__":
    main()
