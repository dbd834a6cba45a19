#!/usr/bin/python3
"""Exports a trained checkpoint to ONNX for OpenCV 4.6 DNN, with its sidecar YAML, and checks
that OpenCV's outputs equal PyTorch's.

    /usr/bin/python3 export.py runs/X/best.pt ../models/yolotag_n.onnx [--imgsz 448 256]
        [--check-images DIR] [--conf 0.4]

The graph holds the raw head outputs, one per level and branch (box distribution, class
logits, keypoints), named box8 cls8 kpt8 box16 ... ; the C++ plugin does the DFL expectation,
anchor grid, sigmoid and NMS. Opset 12, with the `Identity` nodes torch adds removed (OpenCV
4.6 asserts on them). The sidecar MODEL.yaml tells the plugin the layout, the input size, the
class -> marker id map and the training's operating threshold.
"""
import argparse
import glob
import os
import sys

import cv2
import numpy as np
import onnx
import torch
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from data import letterbox  # noqa: E402
from model import ExportWrapper, make_anchors, model_from_cfg  # noqa: E402


class UltralyticsLayout(torch.nn.Module):
    """The same network with ultralytics' decoded output: one [1, 4 + nc + 3K, N] tensor
    (box cx cy w h in input pixels, class scores after sigmoid, keypoints x y visibility),
    for a fixed input size. Built only from ops OpenCV 4.6 runs: the DFL expectation is a
    1x1 convolution, and every constant has the full shape of what it meets (4.6 fails at
    forward on broadcast constants)."""

    def __init__(self, model, w, h):
        super().__init__()
        self.model, self.nc, self.R, self.K = model, model.nc, model.reg_max, model.nkpt
        hw = [(h // s, w // s) for s in model.strides]
        anc, st = make_anchors(hw, model.strides)
        n = anc.shape[0]
        self.n = n
        self.register_buffer("anc2", anc.T.reshape(1, 2, n).contiguous())
        self.register_buffer("st2", st.T.expand(2, n).reshape(1, 2, n).contiguous())
        if self.K:
            self.register_buffer("kanc", (anc.T - 0.5).reshape(1, 1, 2, n).expand(1, self.K, 2, n).contiguous())
            self.register_buffer("kst", st.T.reshape(1, 1, 1, n).expand(1, self.K, 2, n).contiguous())
        self.dfl = torch.nn.Conv2d(self.R, 1, 1, bias=False)
        self.dfl.weight.data[:] = torch.arange(self.R, dtype=torch.float32).view(1, self.R, 1, 1)
        self.dfl.requires_grad_(False)

    def forward(self, x):
        out = self.model(x)
        n, R = self.n, self.R
        box = torch.cat([lv[0].reshape(1, 4 * R, -1) for lv in out], 2)
        cls = torch.cat([lv[1].reshape(1, self.nc, -1) for lv in out], 2).sigmoid()
        d = self.dfl(box.reshape(1, 4, R, n).transpose(2, 1).softmax(1)).reshape(1, 4, n)
        x1y1 = self.anc2 - d[:, 0:2]
        x2y2 = self.anc2 + d[:, 2:4]
        cxy = (x1y1 + x2y2) * 0.5 * self.st2
        wh = (x2y2 - x1y1) * self.st2
        parts = [cxy, wh, cls]
        if self.K:
            k = torch.cat([lv[2].reshape(1, 3 * self.K, -1) for lv in out], 2).reshape(1, self.K, 3, n)
            xy = (k[:, :, 0:2] * 2.0 + self.kanc) * self.kst
            v = k[:, :, 2:3].sigmoid()
            parts.append(torch.cat([xy, v], 2).reshape(1, 3 * self.K, n))
        return torch.cat(parts, 1)


def export_ultralytics(model, path, w, h):
    wrapper = UltralyticsLayout(model, w, h).eval()
    torch.onnx.export(wrapper, torch.zeros(1, 3, h, w), path, opset_version=12, input_names=["images"],
                      output_names=["output0"], do_constant_folding=True)
    m = onnx.load(path)
    removed = remove_identity(m)
    onnx.checker.check_model(m)
    onnx.save(m, path)
    return wrapper, removed


def remove_identity(model):
    """Rewires every consumer of an Identity node to the node's input and drops the node."""
    g = model.graph
    alias = {}
    keep = []
    graph_outputs = {o.name for o in g.output}
    for n in g.node:
        if n.op_type == "Identity" and n.output[0] not in graph_outputs:
            alias[n.output[0]] = n.input[0]
        else:
            keep.append(n)

    def resolve(name):
        while name in alias:
            name = alias[name]
        return name

    for n in keep:
        for i, name in enumerate(n.input):
            n.input[i] = resolve(name)
    removed = len(g.node) - len(keep)
    del g.node[:]
    g.node.extend(keep)
    return removed


def load_model(ckpt_path):
    ck = torch.load(ckpt_path, map_location="cpu")
    cfg = ck["cfg"]
    m = model_from_cfg(cfg)
    m.load_state_dict(ck["ema"] if "ema" in ck else ck["model"])
    m.eval()
    return m, cfg, ck.get("metrics")


def output_names(model):
    names = []
    for s in model.strides:
        names += [f"box{s}", f"cls{s}"] + ([f"kpt{s}"] if model.nkpt else [])
    return names


def export(model, path, w, h):
    wrapper = ExportWrapper(model).eval()
    x = torch.zeros(1, 3, h, w)
    torch.onnx.export(wrapper, x, path, opset_version=12, input_names=["images"], output_names=output_names(model),
                      do_constant_folding=True)
    m = onnx.load(path)
    removed = remove_identity(m)
    onnx.checker.check_model(m)
    onnx.save(m, path)
    return removed


def write_sidecar(path, model, cfg, w, h, conf, metrics, fmt="yolotag-raw-v1"):
    side = dict(
        format=fmt,
        input=dict(width=w, height=h, channels="bgr", scale=1.0 / 255.0, letterbox_pad=114),
        nc=model.nc, reg_max=model.reg_max, nkpt=model.nkpt, strides=list(model.strides),
        outputs=output_names(model))
    if cfg.get("merge_classes"):
        # one class, "a marker of one of these families": the family and id come from decoding
        side.update(class_agnostic=True, names=list(cfg["names"]), families=list(cfg["families"]),
                    family=cfg["families"][0])
    elif cfg.get("names") and not cfg.get("ids"):
        # class-agnostic model (train/gen): the class is the marker family, the id comes from decoding
        side.update(class_agnostic=True, names=list(cfg["names"]), families=list(cfg["names"]),
                    family=cfg["names"][0])
    else:
        ids = cfg.get("ids") or list(range(1, model.nc + 1))
        side.update(ids=ids, names=[f"tag36h11_{i}" for i in ids], family="tag36h11")
    side.update(
        conf=conf,
        train=dict(width=cfg["width"], depth=cfg["depth"], act=cfg.get("act", "silu"), imgsz=cfg["imgsz"],
                   epochs=cfg["epochs"]),
    )
    if metrics:
        side["val_metrics"] = {k: (round(v, 4) if isinstance(v, float) else v) for k, v in metrics.items()}
    with open(path, "w") as f:
        f.write("# Sidecar of the ONNX model beside it: read by the yolov8 detector plugin.\n")
        yaml.safe_dump(side, f, sort_keys=False)


def check_opencv(path, model, images, w, h):
    """Max |OpenCV - PyTorch| over every output of a few images."""
    net = cv2.dnn.readNetFromONNX(path)
    names = output_names(model)
    worst = 0.0
    for img in images:
        lb, _, _, _ = letterbox(img, w, h)
        blob = cv2.dnn.blobFromImage(lb, 1.0 / 255.0, (w, h), swapRB=False)
        net.setInput(blob)
        outs = net.forward(names)
        with torch.no_grad():
            ref = [t.numpy() for lv in model(torch.from_numpy(blob)) for t in lv]
        for o, r in zip(outs, ref):
            if o.shape != r.shape:
                raise RuntimeError(f"OpenCV output shape {o.shape} != PyTorch {r.shape}")
            worst = max(worst, float(np.abs(o - r).max()))
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("checkpoint")
    ap.add_argument("onnx")
    ap.add_argument("--imgsz", nargs=2, type=int, help="input width height (default: the training size)")
    ap.add_argument("--check-images", help="folder of images for the OpenCV-vs-PyTorch check")
    ap.add_argument("--conf", type=float, default=0.4, help="operating threshold written to the sidecar")
    ap.add_argument("--layout", choices=["raw", "ultralytics"], default="raw",
                    help="raw: per-level head outputs (decoded by the plugin, any input size); ultralytics: one "
                         "decoded [1, 4+nc+3K, N] tensor at a fixed input size, as ultralytics exports")
    ap.add_argument("--no-sidecar", action="store_true", help="write no sidecar (tests the plugin's inference)")
    a = ap.parse_args()
    torch.set_num_threads(2)
    model, cfg, metrics = load_model(a.checkpoint)
    w, h = a.imgsz or cfg["imgsz"]
    side = os.path.splitext(a.onnx)[0] + ".yaml"
    if a.layout == "ultralytics":
        wrapper, removed = export_ultralytics(model, a.onnx, w, h)
        if not a.no_sidecar:
            write_sidecar(side, model, cfg, w, h, a.conf, metrics, "ultralytics-pose" if model.nkpt else
                          "ultralytics-detect")
        net = cv2.dnn.readNetFromONNX(a.onnx)
        x = torch.rand(1, 3, h, w)
        net.setInput(x.numpy())
        with torch.no_grad():
            err = float(np.abs(net.forward() - wrapper(x).numpy()).max())
        print(f"exported {a.onnx} (ultralytics layout, {os.path.getsize(a.onnx) / 1e6:.2f} MB); "
              f"max |OpenCV - PyTorch| = {err:.2e}")
        if err > 1e-2:
            raise SystemExit("OpenCV's outputs differ from PyTorch's")
        return
    removed = export(model, a.onnx, w, h)
    if not a.no_sidecar:
        write_sidecar(side, model, cfg, w, h, a.conf, metrics)
    if a.check_images:
        files = sorted(glob.glob(os.path.join(a.check_images, "*.jpg")))[:4]
        images = [cv2.imread(f) for f in files]
    else:
        rng = np.random.default_rng(0)
        images = [rng.integers(0, 255, (480, 856, 3), dtype=np.uint8) for _ in range(2)]
    err = check_opencv(a.onnx, model, images, w, h)
    size = os.path.getsize(a.onnx) / 1e6
    print(f"exported {a.onnx} ({size:.2f} MB, {removed} Identity nodes removed), sidecar {side}; "
          f"max |OpenCV - PyTorch| = {err:.2e} over {len(images)} images")
    if err > 1e-3:
        raise SystemExit("OpenCV's outputs differ from PyTorch's")


if __name__ == "__main__":
    main()
