#!/usr/bin/python3
"""Training smoke test (CTest runs it when /usr/bin/python3 has torch): a few optimisation
steps of a small YOLOv8 on the handful of rendered frames in tests/data/frames must lower the
loss, the augmentation must keep every label consistent with its image size, the ONNX
export of the result must give OpenCV outputs equal to PyTorch's, and a one-class model started
from it (train.py init_from, merge_classes) must hold its weights, the class head averaged, and
the ReLU variant (act: relu) must load those weights and export with its ReLUs fused by OpenCV.
Never a real training."""
import os
import sys
import tempfile
import time

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402
import torch  # noqa: E402

from data import Augmenter, RamDataset, collate, train_outside_corners  # noqa: E402
from export import check_opencv, export  # noqa: E402
from loss import YoloLoss  # noqa: E402
from model import YOLOv8  # noqa: E402
from train import init_weights  # noqa: E402


def main():
    t0 = time.time()
    torch.set_num_threads(2)
    torch.manual_seed(0)
    frames = os.path.join(HERE, "..", "tests", "data", "frames")
    w, h = 224, 128
    ds = RamDataset([frames], "test", w, h, nkpt=4, log=lambda *_: None)
    assert len(ds) >= 4, f"expected the fixture frames under {frames}"
    assert sum(len(l) for l in ds.labels) > 20

    # Augmentation: keypoints stay inside the image where visible, boxes non-empty.
    aug = Augmenter(ds, dict(mosaic=0.5, affine=1.0, hsv=1.0, blur=0.5, noise=0.5), seed=1)
    n_aug = 0
    for i in range(12):
        img, lab = aug(i % len(ds))
        assert img.shape == (h, w, 3) and img.dtype == np.uint8
        if len(lab):
            assert (lab[:, 3] > lab[:, 1]).all() and (lab[:, 4] > lab[:, 2]).all()
            v = lab[:, 7::3] > 0
            assert ((lab[:, 5::3][v] >= -0.5) & (lab[:, 5::3][v] <= w - 0.5)).all()
            n_aug += len(lab)
    assert n_aug > 0, "augmentation dropped every marker"

    # kpt_outside: known corners outside the image become visible (trained), nothing else changes.
    lab = np.array([[0, 0, 0, 30, 30, -8, 2, 0, 20, 2, 2, 20, 25, 2, -9, 24, 0],
                    [0, 5, 5, 9, 9, float("nan"), float("nan"), 0, 9, 5, 2, 9, 9, 2, 5, 9, 0]], np.float32)
    out = train_outside_corners(lab, 4, w, h)
    assert out[0, 7::3].tolist() == [2, 2, 2, 2], out[0]
    assert out[1, 7::3].tolist() == [0, 2, 2, 0], out[1]  # unknown, and hidden inside the image
    assert np.array_equal(np.delete(out, np.s_[7::3], 1), np.delete(lab, np.s_[7::3], 1), equal_nan=True)

    model = YOLOv8(nc=8, width=0.125, depth=0.33, reg_max=8, nkpt=4)
    crit = YoloLoss(model)
    opt = torch.optim.AdamW(model.parameters(), lr=0.004)
    x, t = collate([ds.images[i] for i in range(len(ds))], [ds.labels[i] for i in range(len(ds))])
    losses = []
    for step in range(14):
        loss, _ = crit(model(x), t)
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(float(loss))
    first, last = np.mean(losses[:3]), np.mean(losses[-3:])
    print(f"loss {first:.3f} -> {last:.3f} over {len(losses)} steps")
    assert np.isfinite(losses).all(), losses
    assert last < 0.8 * first, f"loss did not fall: {losses}"

    model.eval()
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "smoke.onnx")
        export(model, path, w, h)
        err = check_opencv(path, model, [ds.images[0]], w, h)
    print(f"max |OpenCV - PyTorch| {err:.2e}")
    assert err < 1e-3, err

    # One class from the eight-class weights: every label class 0, the rest of the network kept.
    merged = RamDataset([frames], "test", w, h, nkpt=4, log=lambda *_: None, merge_classes=True)
    assert all((l[:, 0] == 0).all() for l in merged.labels)
    assert any((l[:, 0] != 0).any() for l in ds.labels), "the fixture frames should have several classes"
    one = YOLOv8(nc=1, width=0.125, depth=0.33, reg_max=8, nkpt=4)
    with tempfile.TemporaryDirectory() as d:
        ck = os.path.join(d, "eight.pt")
        torch.save(dict(ema=model.state_dict()), ck)
        init_weights(one, ck, log=lambda *_: None)
    src, dst = model.state_dict(), one.state_dict()
    for k, v in dst.items():
        if v.shape == src[k].shape:
            assert torch.equal(v, src[k]), k
        else:
            assert torch.allclose(v, src[k].mean(0, keepdim=True)), k
    print(f"one-class start from the eight-class weights: ok")

    # ReLU instead of SiLU (act: relu): the SiLU weights load as they are (activations have none),
    # and OpenCV runs the export with the ReLUs fused, no Sigmoid left, as PyTorch does.
    import cv2
    relu = YOLOv8(nc=1, width=0.125, depth=0.33, reg_max=8, nkpt=4, act="relu")
    relu.load_state_dict(one.state_dict())
    relu.eval()
    assert not any(isinstance(m, torch.nn.SiLU) for m in relu.modules())
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "relu.onnx")
        export(relu, path, w, h)
        err = check_opencv(path, relu, [merged.images[0]], w, h)
        types = cv2.dnn.readNetFromONNX(path).getLayerTypes()
    assert err < 1e-3, err
    assert "ReLU" in types and "Sigmoid" not in types, types
    try:
        YOLOv8(nc=1, act="gelu")
        raise AssertionError("an unknown activation was accepted")
    except ValueError as e:
        assert "gelu" in str(e) and "relu" in str(e), e
    # A typo in a config override or an unknown activation stops train.py before it loads data.
    from train import load_config
    cfg_path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "configs", "agnostic3_relu_w0125_448.yaml")
    assert load_config(cfg_path, ["act=silu"])["act"] == "silu"
    for bad, words in ((["actt=relu"], ["actt", "unknown"]), (["act=relus"], ["relus", "relu", "silu"]),
                       (["act"], ["KEY=VALUE"])):
        try:
            load_config(cfg_path, bad)
            raise AssertionError(f"{bad} was accepted")
        except SystemExit as e:
            assert all(w in str(e) for w in words), e
    print(f"relu variant: max |OpenCV - PyTorch| {err:.2e}; config checks ok; {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
