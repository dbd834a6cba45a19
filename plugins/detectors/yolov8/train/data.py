"""Dataset in YOLO pose format, decoded once into RAM (uint8, letterboxed to the training size),
and the augmentations: mosaic, random perspective (scale, rotation, shear, translation,
perspective), HSV, blur and noise. Keypoints (the four marker corners) are transformed with the
image; the box of each marker is recomputed from its transformed corners, which is exact for a
planar square (a transformed axis-aligned box is not).

Label line: `class cx cy w h x1 y1 v1 x2 y2 v2 x3 y3 v3 x4 y4 v4`, all normalised to [0, 1]
by the image size; corner order TL, TR, BR, BL; v = 2 visible, 0 outside the image (with
coordinates "0 0", as the yolo_dataset sink writes: position unknown, NaN in memory; or with
the true coordinates, as train/gen writes them).
In memory a label row is (class, x1, y1, x2, y2, kx1, ky1, kv1, ...) in letterboxed pixels.
"""
import glob
import math
import os
import random

import cv2
import numpy as np
import yaml

PAD = 114
IMG_EXTS = (".jpg", ".jpeg", ".png", ".bmp")


def letterbox_params(w0, h0, w, h):
    """Scale and (left, top) padding that fit a w0 x h0 image into w x h, centred (the C++
    plugin uses the same rule)."""
    r = min(w / w0, h / h0)
    nw, nh = int(round(w0 * r)), int(round(h0 * r))
    return r, (w - nw) // 2, (h - nh) // 2, nw, nh


def letterbox(img, w, h):
    h0, w0 = img.shape[:2]
    r, left, top, nw, nh = letterbox_params(w0, h0, w, h)
    out = np.full((h, w, 3), PAD, np.uint8)
    interp = cv2.INTER_AREA if r < 1 else cv2.INTER_LINEAR
    out[top:top + nh, left:left + nw] = cv2.resize(img, (nw, nh), interpolation=interp)
    return out, r, left, top


def parse_label_file(path, w0, h0, nkpt):
    rows = []
    if not os.path.exists(path):
        return np.zeros((0, 5 + 3 * nkpt), np.float32)
    with open(path) as f:
        for ln, line in enumerate(f, 1):
            v = line.split()
            if not v:
                continue
            if len(v) not in (5, 5 + 3 * nkpt):
                raise ValueError(f"{path}:{ln}: expected 5 or {5 + 3 * nkpt} numbers, got {len(v)}")
            c, cx, cy, bw, bh = int(v[0]), float(v[1]) * w0, float(v[2]) * h0, float(v[3]) * w0, float(v[4]) * h0
            row = [c, cx - bw / 2, cy - bh / 2, cx + bw / 2, cy + bh / 2]
            if nkpt:
                if len(v) == 5:
                    row += [0.0] * (3 * nkpt)
                else:
                    for k in range(nkpt):
                        kx, ky, kv = float(v[5 + 3 * k]), float(v[6 + 3 * k]), float(v[7 + 3 * k])
                        if kv <= 0 and kx == 0 and ky == 0:
                            kx = ky = float("nan")  # outside the image, position not given
                        row += [kx * w0, ky * h0, kv]
            rows.append(row)
    return np.array(rows, np.float32).reshape(-1, 5 + 3 * nkpt)


def read_data_yaml(root):
    with open(os.path.join(root, "data.yaml")) as f:
        return yaml.safe_load(f)


class RamDataset:
    """Every image of a split, letterboxed to (w, h) and kept as one uint8 array."""

    def __init__(self, roots, split, w, h, nkpt=4, max_images=0, log=print, canonical=False, reuse=None,
                 merge_classes=False):
        """reuse: an earlier RamDataset of the same size and settings whose decoded images and
        labels are copied for the files it has (a rescan that found new chunks decodes only those).
        merge_classes: every label's class becomes 0 (a one-class model)."""
        if isinstance(roots, str):
            roots = [roots]
        files = []
        for root in roots:
            d = os.path.join(root, "images", split)
            files += sorted(p for p in glob.glob(os.path.join(d, "*")) if p.lower().endswith(IMG_EXTS))
        if max_images and len(files) > max_images:
            rng = random.Random(0)
            files = sorted(rng.sample(files, max_images))
        if not files:
            raise FileNotFoundError(f"no images under {[os.path.join(r, 'images', split) for r in roots]}")
        self.w, self.h, self.nkpt = w, h, nkpt
        self.files = files
        self.images = np.empty((len(files), h, w, 3), np.uint8)
        self.labels, self.scales, self.offsets, self.sizes = [], [], [], []
        old = {f: j for j, f in enumerate(reuse.files)} if reuse is not None else {}
        for i, p in enumerate(files):
            if p in old:
                j = old[p]
                self.images[i] = reuse.images[j]
                self.labels.append(reuse.labels[j])
                self.scales.append(reuse.scales[j])
                self.offsets.append(reuse.offsets[j])
                self.sizes.append(reuse.sizes[j])
                continue
            img = cv2.imread(p, cv2.IMREAD_COLOR)
            if img is None:
                raise IOError(f"cannot read image {p}")
            h0, w0 = img.shape[:2]
            self.images[i], r, left, top = letterbox(img, w, h)
            lp = p.replace(os.sep + "images" + os.sep, os.sep + "labels" + os.sep).rsplit(".", 1)[0] + ".txt"
            lab = parse_label_file(lp, w0, h0, nkpt)
            if merge_classes:
                lab[:, 0] = 0
            lab[:, [1, 3]] = lab[:, [1, 3]] * r + left
            lab[:, [2, 4]] = lab[:, [2, 4]] * r + top
            for k in range(nkpt):
                lab[:, 5 + 3 * k] = lab[:, 5 + 3 * k] * r + left
                lab[:, 6 + 3 * k] = lab[:, 6 + 3 * k] * r + top
            self.labels.append(canonicalise_corners(lab, nkpt) if canonical else lab)
            self.scales.append(r)
            self.offsets.append((left, top))
            self.sizes.append((w0, h0))
            if (i + 1) % 2000 == 0:
                log(f"decoded {i + 1}/{len(files)} images of {split}")

    def __len__(self):
        return len(self.files)


# ---- augmentation ---------------------------------------------------------------------------

def corners_to_boxes(lab, nkpt, w, h, min_area_ratio=0.35, min_size=2.0):
    """Boxes from the corners (clipped to the image); drops markers mostly outside.
    Rows without keypoints keep their boxes (clipped)."""
    if len(lab) == 0:
        return lab
    out = lab.copy()
    if nkpt:
        kx = out[:, 5::3][:, :nkpt]
        ky = out[:, 6::3][:, :nkpt]
        # unknown corners (NaN: outside the image in a label file that gives no position) do
        # not count for the box
        known = np.isfinite(kx) & np.isfinite(ky)
        has = known.any(1)
        big = np.float32(1e9)
        x1, y1 = np.where(known, kx, big).min(1), np.where(known, ky, big).min(1)
        x2, y2 = np.where(known, kx, -big).max(1), np.where(known, ky, -big).max(1)
        out[has, 1], out[has, 2], out[has, 3], out[has, 4] = x1[has], y1[has], x2[has], y2[has]
        inside = (kx >= -0.5) & (kx <= w - 0.5) & (ky >= -0.5) & (ky <= h - 0.5)
        vis = out[:, 7::3][:, :nkpt]
        vis[:] = np.where(inside & (vis > 0), 2.0, 0.0)
        out[:, 7::3][:, :nkpt] = vis
    area0 = (out[:, 3] - out[:, 1]) * (out[:, 4] - out[:, 2])
    out[:, [1, 3]] = out[:, [1, 3]].clip(-0.5, w - 0.5)
    out[:, [2, 4]] = out[:, [2, 4]].clip(-0.5, h - 0.5)
    bw, bh = out[:, 3] - out[:, 1], out[:, 4] - out[:, 2]
    keep = (bw > min_size) & (bh > min_size) & (bw * bh > min_area_ratio * np.maximum(area0, 1e-6))
    return out[keep]


def transform_labels(lab, M, nkpt):
    """Applies a 3x3 homography to boxes (via corners) and keypoints."""
    if len(lab) == 0:
        return lab
    out = lab.copy()
    def tf(x, y):
        p = np.stack([x, y, np.ones_like(x)], -1) @ M.T
        return p[..., 0] / p[..., 2], p[..., 1] / p[..., 2]
    if nkpt:
        kx, ky = tf(out[:, 5::3][:, :nkpt], out[:, 6::3][:, :nkpt])
        out[:, 5::3][:, :nkpt] = kx
        out[:, 6::3][:, :nkpt] = ky
    # boxes: transform the four box corners (used for rows without keypoints)
    bx = np.stack([out[:, 1], out[:, 3], out[:, 3], out[:, 1]], 1)
    by = np.stack([out[:, 2], out[:, 2], out[:, 4], out[:, 4]], 1)
    tx, ty = tf(bx, by)
    out[:, 1], out[:, 2], out[:, 3], out[:, 4] = tx.min(1), ty.min(1), tx.max(1), ty.max(1)
    return out


def random_perspective(img, lab, nkpt, out_w, out_h, rng, degrees=5.0, translate=0.1, scale=(0.7, 1.4),
                       shear=2.0, perspective=0.0003):
    h, w = img.shape[:2]
    C = np.eye(3)
    C[0, 2], C[1, 2] = -w / 2, -h / 2
    P = np.eye(3)
    P[2, 0], P[2, 1] = rng.uniform(-perspective, perspective), rng.uniform(-perspective, perspective)
    R = np.eye(3)
    a = rng.uniform(-degrees, degrees)
    s = math.exp(rng.uniform(math.log(scale[0]), math.log(scale[1])))
    R[:2] = cv2.getRotationMatrix2D(angle=a, center=(0, 0), scale=s)
    S = np.eye(3)
    S[0, 1] = math.tan(rng.uniform(-shear, shear) * math.pi / 180)
    S[1, 0] = math.tan(rng.uniform(-shear, shear) * math.pi / 180)
    T = np.eye(3)
    T[0, 2] = rng.uniform(0.5 - translate, 0.5 + translate) * out_w
    T[1, 2] = rng.uniform(0.5 - translate, 0.5 + translate) * out_h
    M = T @ S @ R @ P @ C
    out = cv2.warpPerspective(img, M, (out_w, out_h), flags=cv2.INTER_LINEAR, borderValue=(PAD, PAD, PAD))
    lab = transform_labels(lab, M, nkpt)
    return out, corners_to_boxes(lab, nkpt, out_w, out_h)


def augment_hsv(img, rng, hgain=0.015, sgain=0.6, vgain=0.45):
    r = np.array([rng.uniform(-1, 1) * hgain, rng.uniform(-1, 1) * sgain, rng.uniform(-1, 1) * vgain]) + 1
    hue, sat, val = cv2.split(cv2.cvtColor(img, cv2.COLOR_BGR2HSV))
    x = np.arange(0, 256, dtype=r.dtype)
    lut_hue = ((x * r[0]) % 180).astype(np.uint8)
    lut_sat = np.clip(x * r[1], 0, 255).astype(np.uint8)
    lut_val = np.clip(x * r[2], 0, 255).astype(np.uint8)
    hsv = cv2.merge((cv2.LUT(hue, lut_hue), cv2.LUT(sat, lut_sat), cv2.LUT(val, lut_val)))
    return cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)


def augment_blur(img, rng):
    if rng.random() < 0.5:
        length = rng.randint(3, 9)
        angle = rng.uniform(0, 180)
        k = np.zeros((length, length), np.float32)
        k[length // 2, :] = 1.0
        M = cv2.getRotationMatrix2D((length / 2 - 0.5, length / 2 - 0.5), angle, 1.0)
        k = cv2.warpAffine(k, M, (length, length))
        k /= max(k.sum(), 1e-6)
        return cv2.filter2D(img, -1, k)
    s = rng.uniform(0.5, 1.5)
    return cv2.GaussianBlur(img, (0, 0), s)


def augment_noise(img, rng):
    sigma = rng.uniform(2, 10)
    noise = np.random.default_rng(rng.randrange(1 << 30)).normal(0, sigma, img.shape)
    return np.clip(img.astype(np.float32) + noise, 0, 255).astype(np.uint8)


def train_outside_corners(lab, nkpt, w, h):
    """Marks the known corners outside the image visible, so that the keypoint loss trains them:
    a marker cut by the image's edge then has its hidden corners predicted where they are (the
    C++ plugin re-finds the visible parts of its edges from them), not left untrained (the
    network otherwise pulls them into the image). Corners of unknown position (NaN) and hidden
    corners inside the image stay invisible."""
    if len(lab) == 0 or nkpt == 0:
        return lab
    out = lab.copy()
    kx, ky = out[:, 5::3][:, :nkpt], out[:, 6::3][:, :nkpt]
    with np.errstate(invalid="ignore"):
        outside = np.isfinite(kx) & np.isfinite(ky) & ((kx < -0.5) | (kx > w - 0.5) | (ky < -0.5) | (ky > h - 0.5))
    v = out[:, 7::3][:, :nkpt]
    out[:, 7::3][:, :nkpt] = np.where(outside, 2.0, v)
    return out


def canonicalise_corners(lab, nkpt):
    """Reorders each marker's corners so that the first is the one nearest the image's top-left
    direction from the marker's centre, keeping their cyclic order (clockwise on screen). A
    class-agnostic network cannot see which corner is the tag's own top-left (that is in the
    code: any id, any rotation); it learns this image-based order, and decoding the code
    finds the rotation (train/gen/code_decode.py). Markers with an unknown corner keep their
    order with every corner invisible (no keypoint loss)."""
    if len(lab) == 0 or nkpt != 4:
        return lab
    out = lab.copy()
    kx, ky, kv = out[:, 5::3][:, :4], out[:, 6::3][:, :4], out[:, 7::3][:, :4]
    ok = np.isfinite(kx).all(1) & np.isfinite(ky).all(1)
    if (~ok).any():
        v = kv.copy()
        v[~ok] = 0.0
        out[:, 7::3][:, :4] = v
    if ok.any():
        cx, cy = kx[ok].mean(1, keepdims=True), ky[ok].mean(1, keepdims=True)
        ang = np.arctan2(ky[ok] - cy, kx[ok] - cx)
        d = np.abs(np.angle(np.exp(1j * (ang + 0.75 * np.pi))))
        start = d.argmin(1)
        idx = (start[:, None] + np.arange(4)[None]) % 4
        rows = np.nonzero(ok)[0]
        for c in range(3):
            block = out[rows][:, 5 + c::3][:, :4]
            out[rows[:, None], 5 + c + 3 * np.arange(4)[None]] = np.take_along_axis(block, idx, 1)
    return out


class Augmenter:
    def __init__(self, ds, cfg, seed=0):
        self.ds, self.cfg = ds, cfg
        self.rng = random.Random(seed)

    def mosaic(self, idx):
        ds, w, h = self.ds, self.ds.w, self.ds.h
        rng = self.rng
        xc, yc = int(rng.uniform(0.5 * w, 1.5 * w)), int(rng.uniform(0.5 * h, 1.5 * h))
        canvas = np.full((2 * h, 2 * w, 3), PAD, np.uint8)
        labs = []
        ids = [idx] + [rng.randrange(len(ds)) for _ in range(3)]
        for i, j in enumerate(ids):
            img = ds.images[j]
            if i == 0:
                x1a, y1a, x2a, y2a = max(xc - w, 0), max(yc - h, 0), xc, yc
                x1b, y1b, x2b, y2b = w - (x2a - x1a), h - (y2a - y1a), w, h
            elif i == 1:
                x1a, y1a, x2a, y2a = xc, max(yc - h, 0), min(xc + w, 2 * w), yc
                x1b, y1b, x2b, y2b = 0, h - (y2a - y1a), min(w, x2a - x1a), h
            elif i == 2:
                x1a, y1a, x2a, y2a = max(xc - w, 0), yc, xc, min(2 * h, yc + h)
                x1b, y1b, x2b, y2b = w - (x2a - x1a), 0, w, min(y2a - y1a, h)
            else:
                x1a, y1a, x2a, y2a = xc, yc, min(xc + w, 2 * w), min(2 * h, yc + h)
                x1b, y1b, x2b, y2b = 0, 0, min(w, x2a - x1a), min(y2a - y1a, h)
            canvas[y1a:y2a, x1a:x2a] = img[y1b:y2b, x1b:x2b]
            lab = ds.labels[j].copy()
            dx, dy = x1a - x1b, y1a - y1b
            lab[:, [1, 3]] += dx
            lab[:, [2, 4]] += dy
            lab[:, 5::3] += dx
            lab[:, 6::3] += dy
            # clip to the tile that shows it
            lab = self._clip_to(lab, x1a, y1a, x2a, y2a)
            labs.append(lab)
        lab = np.concatenate(labs, 0) if labs else np.zeros((0, 5 + 3 * ds.nkpt), np.float32)
        return canvas, lab

    def _clip_to(self, lab, x1, y1, x2, y2):
        """Keeps markers mostly inside a mosaic tile; corners outside it become invisible."""
        if len(lab) == 0:
            return lab
        nk = self.ds.nkpt
        kx, ky = lab[:, 5::3][:, :nk], lab[:, 6::3][:, :nk]
        with np.errstate(invalid="ignore"):
            cx, cy = np.nanmean(kx, 1), np.nanmean(ky, 1)
        keep = (cx > x1) & (cx < x2) & (cy > y1) & (cy < y2)
        lab = lab[keep]
        kx, ky = lab[:, 5::3][:, :nk], lab[:, 6::3][:, :nk]
        inside = (kx >= x1) & (kx < x2) & (ky >= y1) & (ky < y2)
        v = lab[:, 7::3][:, :nk]
        lab[:, 7::3][:, :nk] = np.where(inside, v, 0.0)
        return lab

    def __call__(self, idx):
        cfg, rng, ds = self.cfg, self.rng, self.ds
        if rng.random() < cfg.get("mosaic", 0.5):
            img, lab = self.mosaic(idx)
            # the mosaic canvas is 2w x 2h: the perspective warp crops a w x h view of it
            img, lab = random_perspective(img, lab, ds.nkpt, ds.w, ds.h, rng,
                                          degrees=cfg.get("degrees", 5.0), translate=cfg.get("translate", 0.1),
                                          scale=tuple(cfg.get("scale", (0.7, 1.4))), shear=cfg.get("shear", 2.0),
                                          perspective=cfg.get("perspective", 0.0003) / 2)
        else:
            img, lab = ds.images[idx], ds.labels[idx]
            if rng.random() < cfg.get("affine", 0.8):
                img, lab = random_perspective(img, lab, ds.nkpt, ds.w, ds.h, rng,
                                              degrees=cfg.get("degrees", 5.0), translate=cfg.get("translate", 0.1),
                                              scale=tuple(cfg.get("scale", (0.7, 1.4))),
                                              shear=cfg.get("shear", 2.0),
                                              perspective=cfg.get("perspective", 0.0003))
            else:
                img, lab = img.copy(), lab.copy()
        if rng.random() < cfg.get("hsv", 0.8):
            img = augment_hsv(img, rng)
        if rng.random() < cfg.get("blur", 0.3):
            img = augment_blur(img, rng)
        if rng.random() < cfg.get("noise", 0.3):
            img = augment_noise(img, rng)
        if cfg.get("kpt_outside", False):
            lab = train_outside_corners(lab, ds.nkpt, ds.w, ds.h)
        if cfg.get("canonical_corners", False):
            lab = canonicalise_corners(lab, ds.nkpt)
        return img, lab


def collate(images, labels):
    """uint8 HWC BGR images and label arrays -> float NCHW tensor and targets [T, 6 + 3K]."""
    import torch
    x = torch.from_numpy(np.ascontiguousarray(np.stack(images, 0))).permute(0, 3, 1, 2).float().div_(255.0)
    rows = []
    for i, lab in enumerate(labels):
        if len(lab):
            lab = np.nan_to_num(lab, nan=0.0)  # unknown corners are invisible: any value
            rows.append(np.concatenate([np.full((len(lab), 1), i, np.float32), lab], 1))
    width = 1 + (labels[0].shape[1] if labels else 5)
    t = torch.from_numpy(np.concatenate(rows, 0)) if rows else torch.zeros(0, width)
    return x.contiguous(memory_format=torch.channels_last), t
