"""YOLOv8 architecture (Conv / C2f / SPPF backbone, PAN neck, decoupled head with DFL) with an
optional keypoint branch (the marker's four corners), scaled by width and depth multipliers.

The network's forward returns the raw head outputs per level: box distribution
[B, 4*reg_max, H, W], class logits [B, nc, H, W] and, with keypoints, [B, 3*K, H, W]
(x, y offsets and a visibility logit per keypoint). Decoding (DFL expectation, anchor grid,
sigmoid) lives in `decode()` here and in the C++ plugin, not in the exported graph: OpenCV
4.6 mis-imports several of the ops an in-graph decode needs (see the notes).

The layer layout follows ultralytics' yolov8.yaml so that the reader can compare; `torch.chunk`
is avoided (it exports badly) in favour of `split` with explicit sizes.
"""
import math

import torch
import torch.nn as nn
import torch.nn.functional as F


def make_divisible(x, divisor=8):
    return int(math.ceil(x / divisor) * divisor)


class Conv(nn.Module):
    """Conv2d + BatchNorm + SiLU (YOLOv8's; the model may swap it, see ACTIVATIONS)."""

    def __init__(self, c1, c2, k=1, s=1, p=None, g=1):
        super().__init__()
        self.conv = nn.Conv2d(c1, c2, k, s, k // 2 if p is None else p, groups=g, bias=False)
        self.bn = nn.BatchNorm2d(c2, eps=1e-3, momentum=0.03)
        self.act = nn.SiLU()

    def forward(self, x):
        return self.act(self.bn(self.conv(x)))


class Bottleneck(nn.Module):
    def __init__(self, c1, c2, shortcut=True, e=1.0):
        super().__init__()
        c_ = int(c2 * e)
        self.cv1 = Conv(c1, c_, 3)
        self.cv2 = Conv(c_, c2, 3)
        self.add = shortcut and c1 == c2

    def forward(self, x):
        y = self.cv2(self.cv1(x))
        return x + y if self.add else y


class C2f(nn.Module):
    """CSP bottleneck with two convolutions, every bottleneck's output concatenated."""

    def __init__(self, c1, c2, n=1, shortcut=False, e=0.5):
        super().__init__()
        self.c = int(c2 * e)
        self.cv1 = Conv(c1, 2 * self.c, 1)
        self.cv2 = Conv((2 + n) * self.c, c2, 1)
        self.m = nn.ModuleList(Bottleneck(self.c, self.c, shortcut, e=1.0) for _ in range(n))

    def forward(self, x):
        y = list(self.cv1(x).split((self.c, self.c), 1))  # split, not chunk: exports cleanly
        for m in self.m:
            y.append(m(y[-1]))
        return self.cv2(torch.cat(y, 1))


class SPPF(nn.Module):
    def __init__(self, c1, c2, k=5):
        super().__init__()
        c_ = c1 // 2
        self.cv1 = Conv(c1, c_, 1)
        self.cv2 = Conv(c_ * 4, c2, 1)
        self.m = nn.MaxPool2d(kernel_size=k, stride=1, padding=k // 2)

    def forward(self, x):
        x = self.cv1(x)
        y1 = self.m(x)
        y2 = self.m(y1)
        return self.cv2(torch.cat((x, y1, y2, self.m(y2)), 1))


class Head(nn.Module):
    """Decoupled head: box distribution (DFL), class logits, optional keypoints, per level."""

    def __init__(self, nc, ch, reg_max=16, nkpt=0, strides=(8, 16, 32)):
        super().__init__()
        self.nc, self.reg_max, self.nkpt = nc, reg_max, nkpt
        self.strides = strides
        c2 = max(16, ch[0] // 4, reg_max * 4)
        c3 = max(ch[0], min(nc, 100))
        self.cv2 = nn.ModuleList(nn.Sequential(Conv(x, c2, 3), Conv(c2, c2, 3), nn.Conv2d(c2, 4 * reg_max, 1)) for x in ch)
        self.cv3 = nn.ModuleList(nn.Sequential(Conv(x, c3, 3), Conv(c3, c3, 3), nn.Conv2d(c3, nc, 1)) for x in ch)
        if nkpt:
            c4 = max(ch[0] // 4, 3 * nkpt)
            self.cv4 = nn.ModuleList(nn.Sequential(Conv(x, c4, 3), Conv(c4, c4, 3), nn.Conv2d(c4, 3 * nkpt, 1)) for x in ch)

    def init_bias(self, imgsz=640):
        for a, b, s in zip(self.cv2, self.cv3, self.strides):
            a[-1].bias.data[:] = 1.0
            b[-1].bias.data[: self.nc] = math.log(5 / self.nc / (imgsz / s) ** 2)

    def forward(self, feats):
        out = []
        for i, x in enumerate(feats):
            level = [self.cv2[i](x), self.cv3[i](x)]
            if self.nkpt:
                level.append(self.cv4[i](x))
            out.append(level)
        return out


# Activations a Conv can have. OpenCV 4.6 runs SiLU as a Sigmoid (one expf per value) and a Mul,
# a quarter of this network's CPU time; it fuses ReLU into the convolution.
ACTIVATIONS = {"silu": nn.SiLU, "relu": nn.ReLU}


class YOLOv8(nn.Module):
    def __init__(self, nc=8, width=0.25, depth=0.33, max_channels=1024, reg_max=16, nkpt=4, act="silu"):
        super().__init__()
        if act not in ACTIVATIONS:
            raise ValueError(f"act '{act}' is none of {sorted(ACTIVATIONS)}")
        self.nc, self.reg_max, self.nkpt = nc, reg_max, nkpt
        self.width, self.depth, self.act = width, depth, act

        def ch(c):
            return make_divisible(min(c, max_channels) * width, 8)

        def n(r):
            return max(round(r * depth), 1)

        c1, c2, c3, c4, c5 = ch(64), ch(128), ch(256), ch(512), ch(1024)
        self.b0 = Conv(3, c1, 3, 2)
        self.b1 = Conv(c1, c2, 3, 2)
        self.b2 = C2f(c2, c2, n(3), True)
        self.b3 = Conv(c2, c3, 3, 2)
        self.b4 = C2f(c3, c3, n(6), True)
        self.b5 = Conv(c3, c4, 3, 2)
        self.b6 = C2f(c4, c4, n(6), True)
        self.b7 = Conv(c4, c5, 3, 2)
        self.b8 = C2f(c5, c5, n(3), True)
        self.b9 = SPPF(c5, c5, 5)
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        self.h12 = C2f(c5 + c4, c4, n(3))
        self.h15 = C2f(c4 + c3, c3, n(3))
        self.h16 = Conv(c3, c3, 3, 2)
        self.h18 = C2f(c3 + c4, c4, n(3))
        self.h19 = Conv(c4, c4, 3, 2)
        self.h21 = C2f(c4 + c5, c5, n(3))
        self.head = Head(nc, (c3, c4, c5), reg_max, nkpt)
        self.strides = self.head.strides
        self.head.init_bias()
        for m in self.modules():
            if isinstance(m, Conv):
                m.act = ACTIVATIONS[act]()

    def forward(self, x):
        x = self.b2(self.b1(self.b0(x)))
        p3 = self.b4(self.b3(x))
        p4 = self.b6(self.b5(p3))
        p5 = self.b9(self.b8(self.b7(p4)))
        h12 = self.h12(torch.cat([self.up(p5), p4], 1))
        h15 = self.h15(torch.cat([self.up(h12), p3], 1))
        h18 = self.h18(torch.cat([self.h16(h15), h12], 1))
        h21 = self.h21(torch.cat([self.h19(h18), p5], 1))
        return self.head([h15, h18, h21])


def model_from_cfg(cfg):
    """The network a training config (or a checkpoint's) describes; configs from before `act`
    are SiLU."""
    return YOLOv8(nc=cfg["nc"], width=cfg["width"], depth=cfg["depth"], reg_max=cfg["reg_max"], nkpt=cfg["nkpt"],
                  act=cfg.get("act", "silu"))


def make_anchors(feats_hw, strides, device=None, dtype=torch.float32):
    """Cell centres (grid units, +0.5) of every level, concatenated, and their strides."""
    points, stride_t = [], []
    for (h, w), s in zip(feats_hw, strides):
        sy, sx = torch.meshgrid(torch.arange(h, device=device, dtype=dtype) + 0.5,
                                torch.arange(w, device=device, dtype=dtype) + 0.5, indexing="ij")
        points.append(torch.stack((sx, sy), -1).view(-1, 2))
        stride_t.append(torch.full((h * w, 1), float(s), device=device, dtype=dtype))
    return torch.cat(points), torch.cat(stride_t)


def flatten_outputs(out, nc, reg_max, nkpt):
    """Raw per-level outputs -> box distribution [B, N, 4*reg_max], class logits [B, N, nc],
    keypoints [B, N, 3K] (or None), and the feature sizes."""
    b = out[0][0].shape[0]
    hw = [tuple(level[0].shape[2:]) for level in out]
    box = torch.cat([lv[0].view(b, 4 * reg_max, -1) for lv in out], 2).permute(0, 2, 1)
    cls = torch.cat([lv[1].view(b, nc, -1) for lv in out], 2).permute(0, 2, 1)
    kpt = torch.cat([lv[2].view(b, 3 * nkpt, -1) for lv in out], 2).permute(0, 2, 1) if nkpt else None
    return box, cls, kpt, hw


def dfl_expectation(box_dist, reg_max):
    """[..., 4*reg_max] logits -> [..., 4] expected distances (grid units)."""
    shape = box_dist.shape[:-1]
    p = box_dist.view(*shape, 4, reg_max).softmax(-1)
    proj = torch.arange(reg_max, dtype=p.dtype, device=p.device)
    return (p * proj).sum(-1)


def dist2bbox(dist, anchors):
    lt, rb = dist[..., :2], dist[..., 2:]
    return torch.cat((anchors - lt, anchors + rb), -1)  # xyxy


def decode_keypoints(kpt, anchors, stride, nkpt):
    """Raw keypoints [B, N, 3K] -> pixels [B, N, K, 3] (x, y, visibility probability).
    The same as ultralytics: x = (2 * raw + anchor - 0.5) * stride."""
    b, n, _ = kpt.shape
    k = kpt.view(b, n, nkpt, 3)
    xy = (k[..., :2] * 2.0 + (anchors[None, :, None, :] - 0.5)) * stride[None, :, None, :]
    return torch.cat((xy, k[..., 2:3].sigmoid()), -1)


def decode(out, nc, reg_max, nkpt, strides):
    """Raw outputs -> boxes xyxy [B, N, 4] in input pixels, class scores [B, N, nc] (sigmoid),
    keypoints [B, N, K, 3] or None."""
    box, cls, kpt, hw = flatten_outputs(out, nc, reg_max, nkpt)
    anchors, stride = make_anchors(hw, strides, box.device, box.dtype)
    boxes = dist2bbox(dfl_expectation(box, reg_max), anchors) * stride
    kp = decode_keypoints(kpt, anchors, stride, nkpt) if nkpt else None
    return boxes, cls.sigmoid(), kp


class ExportWrapper(nn.Module):
    """The graph that goes to ONNX: one output per level per branch, NCHW, named
    box{s}, cls{s}, kpt{s} for stride s."""

    def __init__(self, model):
        super().__init__()
        self.model = model

    def forward(self, x):
        outs = []
        for level in self.model(x):
            outs.extend(level)
        return tuple(outs)


def count_params(model):
    return sum(p.numel() for p in model.parameters())
