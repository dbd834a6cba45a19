#!/usr/bin/python3
"""Writes tests/data/decode_reference.txt: random raw head outputs of a 64x96 input (levels of
strides 8, 16, 32; nc 3, reg_max 8, 4 keypoints) and what the training code's decode
(model.decode) makes of them, for every cell whose best class score passes 0.3. The C++
decode must reproduce it (test_yolov8_decode). Run it again only if the decode changes.

File format (text): a header line `nc reg_max nkpt conf h w`, then per level
`level stride C H W` followed by C*H*W floats (NCHW, one line), for box, cls and kpt in turn;
then `candidates N` and N lines `x1 y1 x2 y2 score cls k1x k1y k1v ... k4v`.
"""
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "train"))
from model import decode  # noqa: E402

nc, reg_max, nkpt, conf = 3, 8, 4, 0.3
h, w = 64, 96
strides = (8, 16, 32)
g = torch.Generator().manual_seed(7)
out = []
for s in strides:
    hh, ww = h // s, w // s
    out.append([torch.randn(1, 4 * reg_max, hh, ww, generator=g) * 2,
                torch.randn(1, nc, hh, ww, generator=g) * 2 - 1,
                torch.randn(1, 3 * nkpt, hh, ww, generator=g)])
boxes, scores, kpts = decode(out, nc, reg_max, nkpt, strides)
best, cls = scores[0].max(1)
keep = best > conf
path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "decode_reference.txt")
with open(path, "w") as f:
    f.write(f"{nc} {reg_max} {nkpt} {conf} {h} {w}\n")
    for s, level in zip(strides, out):
        for t in level:
            _, c, hh, ww = t.shape
            f.write(f"level {s} {c} {hh} {ww}\n")
            f.write(" ".join(f"{v:.6f}" for v in t.flatten().tolist()) + "\n")
    idx = torch.nonzero(keep).flatten()
    f.write(f"candidates {len(idx)}\n")
    for i in idx.tolist():
        row = boxes[0, i].tolist() + [best[i].item(), float(cls[i].item())] + kpts[0, i].flatten().tolist()
        f.write(" ".join(f"{v:.6f}" for v in row) + "\n")
print(f"wrote {path}: {int(keep.sum())} candidates")
