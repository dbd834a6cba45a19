#!/usr/bin/python3
"""Reference decode of a marker's id from four corners (issue 14, point 2): sample the family's
code bits through the homography of the corners, compare with the code book under the four
rotations by Hamming distance, reject above a threshold. The C++ decode of the network's
corners is to reproduce it (fixtures: make_decode_fixtures.py).

Geometry: the corners (framework order TL, TR, BR, BL; OpenCV pixels) are the outer corners of
the square of `width_at_border` cells, which in the family's image (apriltag_to_image, row 0 at
the top) spans cells [b, b + w] with b = (total_width - width_at_border) / 2. Bit i of a code
(most significant first, as libapriltag) is the cell (bit_x[i] + b, bit_y[i] + b); white = 1.

Threshold: like libapriltag's, from the two rings around the square's edge, whose colours every
code of the family shares: the ring of cells just inside it (black; white for reversed-border
families such as tagStandard41h12) and the ring just outside it (white; black when reversed).
A plane a + b x + c y (cell coordinates) is fitted to each ring's samples and a bit is 1 where
its sample is above the mean of the two planes there. Each cell is sampled as the mean of a 3x3
grid over its central half (bilinear interpolation).

Rotation k in the result: the code matched after turning the sampled bits k times by 90 degrees;
the marker's true corners are then corners[(i + k) % 4] for i = 0..3 (k = 0 when the corners
came in the right order).
"""
import numpy as np

import apriltag_lib as A

_layout_cache = {}


def layout(family):
    """Family geometry and, per rotation, the bit permutation: code bits read from the
    sampled cells after k quarter turns."""
    if family in _layout_cache:
        return _layout_cache[family]
    info = A.family_info(family)
    bs = (info["total_width"] - info["width_at_border"]) // 2
    bx, by = info["bit_x"] + bs, info["bit_y"] + bs  # cell indices in the family image
    n = info["total_width"]
    pos = {(int(x), int(y)): i for i, (x, y) in enumerate(zip(bx, by))}
    perms = []
    for k in range(4):
        # rotating the sampled grid by 90 deg k times: cell (x, y) -> (n-1-y, x)
        perm = np.empty(len(bx), np.int64)
        for i, (x, y) in enumerate(zip(bx, by)):
            xx, yy = int(x), int(y)
            for _ in range(k):
                xx, yy = n - 1 - yy, xx
            perm[i] = pos[(xx, yy)]
        perms.append(perm)
    wb = info["width_at_border"]
    inner = [(c, r) for r in range(bs, bs + wb) for c in range(bs, bs + wb)
             if r in (bs, bs + wb - 1) or c in (bs, bs + wb - 1)]
    outer = [(c, r) for r in range(bs - 1, bs + wb + 1) for c in range(bs - 1, bs + wb + 1)
             if r in (bs - 1, bs + wb) or c in (bs - 1, bs + wb)]
    codes = info["codes"]
    code_bits = ((codes[:, None] >> np.arange(info["nbits"] - 1, -1, -1, dtype=np.uint64)) & np.uint64(1)).astype(
        np.uint8)
    out = dict(info=info, bs=bs, wb=wb, bx=bx, by=by, perms=perms, inner=np.array(inner), outer=np.array(outer),
               code_bits=code_bits)
    _layout_cache[family] = out
    return out


def homography(corners, bs, wb):
    """Cell coordinates (x, y) of the family image -> image pixels."""
    import cv2
    src = np.array([[bs, bs], [bs + wb, bs], [bs + wb, bs + wb], [bs, bs + wb]], np.float64)
    return cv2.getPerspectiveTransform(src.astype(np.float32), np.asarray(corners, np.float32)).astype(np.float64)


def bilinear(img, x, y):
    h, w = img.shape
    x = np.clip(x, 0, w - 1.001)
    y = np.clip(y, 0, h - 1.001)
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - x0, y - y0
    return (img[y0, x0] * (1 - fx) * (1 - fy) + img[y0, x0 + 1] * fx * (1 - fy) +
            img[y0 + 1, x0] * (1 - fx) * fy + img[y0 + 1, x0 + 1] * fx * fy)


def sample_cells(grey, H, cells):
    """Mean of a 3x3 grid over the central half of each cell [(col, row)], bilinear."""
    off = np.array([-0.25, 0.0, 0.25])
    ox, oy = np.meshgrid(off, off)
    cx = cells[:, 0:1] + 0.5 + ox.reshape(1, -1)
    cy = cells[:, 1:2] + 0.5 + oy.reshape(1, -1)
    p = np.stack([cx, cy, np.ones_like(cx)], -1) @ H.T
    return bilinear(grey.astype(np.float64), p[..., 0] / p[..., 2], p[..., 1] / p[..., 2]).mean(1)


def fit_plane(cells, values):
    A_ = np.c_[np.ones(len(cells)), cells[:, 0] + 0.5, cells[:, 1] + 0.5]
    coef, *_ = np.linalg.lstsq(A_, values, rcond=None)
    return coef


def sample(grey, corners, family):
    """The bits' samples and, per bit, the threshold and white - black of the two rings' planes."""
    L = layout(family)
    H = homography(corners, L["bs"], L["wb"])
    bit_cells = np.stack([L["bx"], L["by"]], 1)
    vals = sample_cells(grey, H, bit_cells)
    vin = sample_cells(grey, H, L["inner"])
    vout = sample_cells(grey, H, L["outer"])
    black_cells, black_v, white_cells, white_v = L["inner"], vin, L["outer"], vout
    if L["info"]["reversed_border"]:
        black_cells, black_v, white_cells, white_v = L["outer"], vout, L["inner"], vin
    pb, pw = fit_plane(black_cells, black_v), fit_plane(white_cells, white_v)
    q = np.c_[np.ones(len(bit_cells)), bit_cells[:, 0] + 0.5, bit_cells[:, 1] + 0.5]
    blk, wht = q @ pb, q @ pw
    return vals, (blk + wht) / 2, wht - blk


def decode(grey, corners, family, max_hamming=2):
    """grey: HxW uint8; corners [4, 2] (TL, TR, BR, BL). Returns a dict: ok, id, rotation,
    hamming, margin (mean |sample - threshold| over the bits / (white - black)), bits."""
    L = layout(family)
    vals, thr, span = sample(grey, corners, family)
    contrast = float(np.mean(span))
    bits = (vals > thr).astype(np.uint8)
    margin = float(np.mean(np.abs(vals - thr)) / max(abs(contrast), 1e-6)) if contrast > 0 else 0.0
    best = (10 ** 9, -1, -1)
    for k in range(4):
        rb = bits[L["perms"][k]]
        d = (L["code_bits"] != rb[None]).sum(1)
        i = int(np.argmin(d))
        if d[i] < best[0]:
            best = (int(d[i]), i, k)
    ham, idx, rot = best
    ok = contrast > 0 and ham <= max_hamming
    return dict(ok=bool(ok), id=idx if ok else -1, rotation=rot if ok else -1, hamming=ham, margin=margin,
                contrast=contrast, bits="".join(map(str, bits)))


# The soft read's limits (max_distance, min_gap) per family, as CodeReader::default_soft_limits:
# chosen by calibrate_soft_decode.py on the validation chunk; none for tag16h5.
DEFAULT_SOFT_LIMITS = {"tag36h11": (2.5, 2.0), "tag25h9": (1.0, 2.0), "tagStandard41h12": (2.5, 1.5)}


def soft_decode(grey, corners, family, max_distance, min_gap):
    """Soft-decision reading: each bit's sample as a level z in [-1, 1] (-1 black, +1 white:
    (sample - threshold) / half of white - black there, clipped), and a code's distance the sum,
    over the bits, of how far each level lies on the wrong side (max(0, -z) where the code has
    white, max(0, z) where black). A bit read clearly wrong costs 1 as in the Hamming distance; one
    blur left near the threshold costs little. The nearest (code, rotation) is accepted when its
    distance is at most max_distance, the next nearest pair is at least min_gap further, and the
    mean contrast is positive. Returns a dict: ok, id, rotation, distance, gap."""
    L = layout(family)
    vals, thr, span = sample(grey, corners, family)
    z = np.clip((vals - thr) / (np.maximum(span, 1e-6) / 2), -1.0, 1.0)
    sign = 2.0 * L["code_bits"] - 1.0  # ncodes x nbits: +1 white, -1 black
    d = np.stack([np.maximum(0.0, -sign * z[L["perms"][k]][None]).sum(1) for k in range(4)], 1)  # ncodes x 4
    flat = np.argsort(d, axis=None, kind="stable")
    i, k = np.unravel_index(flat[0], d.shape)
    best, second = float(d[i, k]), float(d.flat[flat[1]])
    ok = float(np.mean(span)) > 0 and best <= max_distance and second - best >= min_gap
    return dict(ok=bool(ok), id=int(i) if ok else -1, rotation=int(k) if ok else -1, distance=best,
                gap=second - best)
