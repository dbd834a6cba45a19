#!/usr/bin/python3
"""The blurred read's reference in Python (C++: apriltag::BlurredCodeReader) and the measurement
that chose its blur model: through the *true* corners of the frozen generalisation set's blurred
markers (motion >= 3 px or defocus >= 1.5 px), how often the nearest code of the whole-marker
likelihood is the marker's, against the soft-decision read (code_decode.soft_decode at its
family's limits) and the bit read.

The model: the marker's pixels = offset + gain * blur(tag image of code c through the corners'
homography) + level * blur(what lies beyond the tag image), the lighting solved per code in
closed form, the blur one of a set of Gaussians (the best per code). Large markers are read at a
resolution where they are 32 px across. --hypotheses iso3 (the C++ reader's: isotropic sigma 0.6,
1.4, 2.8 working px) or all22 (6 isotropic and 16 elongated: motion streaks in 4 directions).

    /usr/bin/python3 blurred_read.py [--hypotheses iso3|all22] [--all]   # --all: every marker
"""
import argparse
import math
import os
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import apriltag_lib as A  # noqa: E402
import code_decode as D  # noqa: E402
import eval_generalisation as E  # noqa: E402

HYPOTHESES = {
    "iso3": [(s, s, 0.0) for s in (0.6, 1.4, 2.8)],
    "all22": [(s, s, 0.0) for s in (0.4, 0.8, 1.2, 1.8, 2.5, 3.5)] +
             [(m, 0.5, a) for m in (1.2, 2.0, 3.0, 4.5) for a in np.arange(4) * math.pi / 4],
}
TARGET_SIDE = 32.0
SUPER = 4
_geometry = {}


def geometry(family):
    """Per cell of the family image: its code bit (sampled order) or -1, its colour where it is
    neither a bit nor the outer ring, whether it is the outer ring (the margin: anything); and the
    fitted square [lo, hi] in cells."""
    if family in _geometry:
        return _geometry[family]
    L = D.layout(family)
    n = L["info"]["total_width"]
    bit_index = -np.ones((n, n), int)
    for i, (x, y) in enumerate(zip(L["bx"], L["by"])):
        bit_index[y, x] = i
    fixed = A.tag_cells(family, 0).astype(float) / 255.0
    beyond = np.zeros((n, n), bool)
    for y in range(n):
        for x in range(n):
            if bit_index[y, x] >= 0:
                fixed[y, x] = 0
            elif x in (0, n - 1) or y in (0, n - 1):
                beyond[y, x], fixed[y, x] = True, 0
    bs, wb = L["bs"], L["wb"]
    ys, xs = np.nonzero(bit_index >= 0)
    lo = min(bs, xs.min(), ys.min()) - 0.5
    hi = max(bs + wb, xs.max() + 1, ys.max() + 1) + 0.5
    _geometry[family] = dict(L=L, n=n, bit_index=bit_index, fixed=fixed, beyond=beyond, lo=lo, hi=hi)
    return _geometry[family]


def kernel(sigma_along, sigma_across, angle):
    r = int(math.ceil(3 * max(sigma_along, sigma_across))) + 1
    yy, xx = np.mgrid[-r:r + 1, -r:r + 1].astype(float)
    u = math.cos(angle) * xx + math.sin(angle) * yy
    v = -math.sin(angle) * xx + math.cos(angle) * yy
    k = np.exp(-0.5 * (u * u / sigma_along ** 2 + v * v / sigma_across ** 2))
    return k / k.sum()


def nearest_code(grey, corners, family, hypotheses):
    """The nearest (code, rotation): dict id, rotation, log_ratio, explained; None off the image."""
    corners = np.asarray(corners, float)
    side = math.sqrt(abs(cv2.contourArea(corners.astype(np.float32))))
    G = geometry(family)
    L, n = G["L"], G["n"]
    scale = min(1.0, TARGET_SIDE / max(side, 1e-6))
    if scale < 1.0:  # pixel centres map as (x + 0.5) s - 0.5
        grey = cv2.resize(grey, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
        corners = (corners + 0.5) * scale - 0.5
    H = D.homography(corners, L["bs"], L["wb"])
    p = np.c_[np.array([[0, 0], [n, 0], [n, n], [0, n]], float), np.ones(4)] @ H.T
    p = p[:, :2] / p[:, 2:]
    pad = int(math.ceil(3 * max(h[0] for h in hypotheses))) + 3
    x0, y0 = int(math.floor(p[:, 0].min())) - pad, int(math.floor(p[:, 1].min())) - pad
    x1, y1 = int(math.ceil(p[:, 0].max())) + pad, int(math.ceil(p[:, 1].max())) + pad
    hgt, wid = grey.shape
    if x1 < 0 or y1 < 0 or x0 >= wid or y0 >= hgt:
        return None
    W, Hh = x1 - x0 + 1, y1 - y0 + 1
    o = (np.arange(SUPER) + 0.5) / SUPER - 0.5
    gx, gy = np.meshgrid(np.arange(W) + x0, np.arange(Hh) + y0)
    sx = (gx[..., None, None] + o[None, None, None, :]).reshape(Hh, W, -1)
    sy = (gy[..., None, None] + o[None, None, :, None]).reshape(Hh, W, -1)
    q = np.stack([sx, sy, np.ones_like(sx)], -1) @ np.linalg.inv(H).T
    u, v = q[..., 0] / q[..., 2], q[..., 1] / q[..., 2]
    cu, cv_ = np.floor(u).astype(int), np.floor(v).astype(int)
    inside = (cu >= 0) & (cu < n) & (cv_ >= 0) & (cv_ < n)
    cui, cvi = np.clip(cu, 0, n - 1), np.clip(cv_, 0, n - 1)
    nb = len(L["bx"])
    bit = np.where(inside, G["bit_index"][cvi, cui], -1)
    stack = np.concatenate([np.where(inside, G["fixed"][cvi, cui], 0.0).mean(-1)[..., None],
                            np.where(inside, G["beyond"][cvi, cui], True).mean(-1)[..., None],
                            np.stack([(bit == i).mean(-1) for i in range(nb)], -1)], -1)
    uc, vc = u.mean(-1), v.mean(-1)
    mask = (uc >= G["lo"]) & (uc <= G["hi"]) & (vc >= G["lo"]) & (vc <= G["hi"])
    mask &= (gx >= 0) & (gx < wid) & (gy >= 0) & (gy < hgt)
    if mask.sum() < 30:
        return None
    y = grey[np.clip(gy, 0, hgt - 1), np.clip(gx, 0, wid - 1)].astype(float)[mask]
    m = len(y)
    codes = L["code_bits"].astype(float)
    words = np.zeros((4 * len(codes), nb))  # row k * ncodes + c: code c turned k times, sampled order
    for k in range(4):
        words[k * len(codes):(k + 1) * len(codes)][:, L["perms"][k]] = codes
    best, anysign = None, None
    for hyp in hypotheses:
        blurred = cv2.filter2D(np.ascontiguousarray(stack), -1, kernel(*hyp), borderType=cv2.BORDER_REPLICATE)[mask]
        f, ob, K = blurred[:, 0], blurred[:, 1], blurred[:, 2:]
        Gm, Ky, K1, Kf, Ko = K.T @ K, K.T @ y, K.sum(0), K.T @ f, K.T @ ob
        uu = f @ f + 2 * words @ Kf + np.einsum("ij,jk,ik->i", words, Gm, words)
        u1, uy, uo = f.sum() + words @ K1, f @ y + words @ Ky, f @ ob + words @ Ko
        XtX = np.zeros((len(words), 3, 3))
        XtX[:, 0, 0] = m
        XtX[:, 0, 1] = XtX[:, 1, 0] = u1
        XtX[:, 0, 2] = XtX[:, 2, 0] = ob.sum()
        XtX[:, 1, 1] = uu
        XtX[:, 1, 2] = XtX[:, 2, 1] = uo
        XtX[:, 2, 2] = ob @ ob
        Xty = np.stack([np.full(len(words), y.sum()), uy, np.full(len(words), ob @ y)], 1)
        beta = np.linalg.solve(XtX + 1e-9 * np.eye(3)[None], Xty[..., None])[..., 0]
        res = np.maximum(y @ y - (beta * Xty).sum(1), 0.0)
        pos = np.where(beta[:, 1] > 0, res, np.inf)  # white brighter than black
        best = pos if best is None else np.minimum(best, pos)
        anysign = res if anysign is None else np.minimum(anysign, res)
    i1 = int(np.argmin(best))
    r1 = max(best[i1], 1e-9 * m)
    r2 = np.min(np.delete(anysign, i1))
    nc = len(codes)
    return dict(id=i1 % nc, rotation=i1 // nc, log_ratio=0.5 * m * math.log(max(r2, r1) / r1),
                explained=1 - r1 / m / max(y.var(), 1e-9))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hypotheses", choices=sorted(HYPOTHESES), default="iso3")
    ap.add_argument("--all", action="store_true", help="every marker, not only the blurred ones")
    a = ap.parse_args()
    images, by = E.load_gt()
    n = bit = soft = near = 0
    for im in images:
        grey = cv2.imread(os.path.join(E.SET, "images", "test", im), cv2.IMREAD_GRAYSCALE)
        for r in by.get(im, []):
            if not a.all and not (float(r["motion_px"]) >= 3 or float(r["defocus_px"]) >= 1.5):
                continue
            fam, c, tid = r["family"], r["corners"], int(r["id"])
            n += 1
            d = D.decode(grey, c, fam)
            b = d["ok"] and d["id"] == tid
            s = b
            if not s and fam in D.DEFAULT_SOFT_LIMITS:
                sd = D.soft_decode(grey, c, fam, *D.DEFAULT_SOFT_LIMITS[fam])
                s = sd["ok"] and sd["id"] == tid
            ml = nearest_code(grey, c, fam, HYPOTHESES[a.hypotheses])
            bit += b
            soft += s
            near += ml is not None and ml["id"] == tid
    what = "markers" if a.all else "blurred markers"
    print(f"{n} {what} of {E.SET}, through their true corners: bit read {bit / n:.3f}, soft read {soft / n:.3f}, "
          f"nearest code of the likelihood ({a.hypotheses}) {near / n:.3f}")


if __name__ == "__main__":
    main()
