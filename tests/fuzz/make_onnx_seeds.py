#!/usr/bin/python3
"""Writes the seed corpus of the yolov8 model-loader fuzz target (fuzz_onnx) into
tests/fuzz/corpus/onnx/: tiny ONNX models (a few KB, so that libFuzzer mutates them quickly; the
shipped models are 3 MB) with the yolov8 plugin's two layouts, each input being the ONNX bytes,
then the separator line, then the sidecar YAML (absent: no sidecar, the plugin infers the layout).
The graphs are one strided 1x1 convolution per output, enough for OpenCV to import and run them
and for the plugin to check their outputs against the sidecar.  Run: /usr/bin/python3 make_onnx_seeds.py"""
import os

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "corpus", "onnx")
SEP = b"\n#--yolotag-fuzz-sidecar--\n"  # fuzz_onnx.cpp splits the input here
W = H = 64


def conv(name, inp, out, cout, stride, rng):
    w = numpy_helper.from_array(rng.standard_normal((cout, 3, 1, 1)).astype(np.float32) * 0.1, name + "_w")
    b = numpy_helper.from_array(np.zeros(cout, np.float32), name + "_b")
    node = helper.make_node("Conv", [inp, w.name, b.name], [out], kernel_shape=[1, 1], strides=[stride, stride])
    return node, [w, b]


def model(nodes, inits, outputs):
    g = helper.make_graph(nodes, "fuzz_seed", [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, H, W])],
                          outputs, inits)
    m = helper.make_model(g, opset_imports=[helper.make_opsetid("", 12)], producer_name="yolotag-fuzz-seed")
    onnx.checker.check_model(m)
    return m.SerializeToString()


def raw_head(nc, reg_max, nkpt):
    rng = np.random.default_rng(0)
    nodes, inits, outs, names = [], [], [], []
    for s in (8, 16, 32):
        for kind, c in (("box", 4 * reg_max), ("cls", nc), ("kpt", 3 * nkpt)):
            if c == 0:
                continue
            n, i = conv(f"{kind}{s}", "images", f"{kind}{s}", c, s, rng)
            nodes.append(n)
            inits += i
            outs.append(helper.make_tensor_value_info(f"{kind}{s}", TensorProto.FLOAT, [1, c, H // s, W // s]))
            names.append(f"{kind}{s}")
    sidecar = (f"format: yolotag-raw-v1\ninput: {{width: {W}, height: {H}, channels: bgr, scale: 0.00392156862745098, "
               f"letterbox_pad: 114}}\nnc: {nc}\nreg_max: {reg_max}\nnkpt: {nkpt}\nstrides: [8, 16, 32]\n"
               f"outputs: [{', '.join(names)}]\nids: [{', '.join(str(k + 1) for k in range(nc))}]\n"
               f"family: tag36h11\nconf: 0.5\n")
    return model(nodes, inits, outs), sidecar.encode()


def ultralytics(nc):
    rng = np.random.default_rng(1)
    n, inits = conv("head", "images", "grid", 4 + nc, 8, rng)
    shape = numpy_helper.from_array(np.array([1, 4 + nc, (H // 8) * (W // 8)], np.int64), "shape")
    r = helper.make_node("Reshape", ["grid", "shape"], ["output0"])
    out = helper.make_tensor_value_info("output0", TensorProto.FLOAT, [1, 4 + nc, (H // 8) * (W // 8)])
    return model([n, r], inits + [shape], [out])


def main():
    os.makedirs(OUT, exist_ok=True)
    seeds = {
        "raw_nc2_kpt4": raw_head(2, 4, 4),
        "raw_nc1_nokpt": raw_head(1, 2, 0),
    }
    for name, (onnx_bytes, sidecar) in seeds.items():
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(onnx_bytes + SEP + sidecar)
    with open(os.path.join(OUT, "ultralytics_nc3"), "wb") as f:
        f.write(ultralytics(3))  # no sidecar: the plugin infers the detect layout
    for name in sorted(os.listdir(OUT)):
        print(name, os.path.getsize(os.path.join(OUT, name)), "bytes")


if __name__ == "__main__":
    main()
