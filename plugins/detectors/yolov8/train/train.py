#!/usr/bin/python3
"""Trains the YOLOv8 marker detector from scratch on the CPU.

    /usr/bin/python3 train.py --config configs/yolotag_w0125_448.yaml --out runs/w0125

Run it detached (it takes hours):
    nohup nice /usr/bin/python3 train.py --config ... --out runs/X > runs/X.stdout 2>&1 &

It resumes from OUT/last.pt when that exists (the same command again), writes a checkpoint
every `save_every` iterations and at every epoch's end, keeps OUT/best.pt (best validation
mAP50-95 of the EMA weights), and appends progress to OUT/progress.log (text) and
OUT/metrics.jsonl (one JSON object per validation).
"""
import os

# libgomp's threads spin while they wait by default; on a shared, oversubscribed CPU that makes
# 2-thread training 10-40x slower (measured: a batch of 8 at 448x256 took 26 s instead of
# 1.5-2 s). Passive waiting must be chosen before torch loads libgomp.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import argparse
import copy
import glob
import json
import math
import random
import sys
import time

import numpy as np
import torch
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from data import Augmenter, RamDataset, collate  # noqa: E402
from evaluate import evaluate  # noqa: E402
from loss import YoloLoss  # noqa: E402
from model import ACTIVATIONS, count_params, model_from_cfg  # noqa: E402

DEFAULTS = dict(
    data=[], val_data=None, imgsz=[448, 256], nc=8, ids=None, width=0.125, depth=0.33, reg_max=16, nkpt=4,
    epochs=10, batch=16, lr0=0.002, lrf=0.05, weight_decay=5e-4, warmup_iters=300, ema_decay=0.9999, ema_tau=1000,
    threads=2, seed=0, save_every=200, log_every=20, val_images=400, max_train_images=0,
    time_limit_h=0, conf_thr=0.25, names=None,
    # data_glob: patterns (relative to the config) of data roots looked for again at every epoch's
    # start, so a generator can add chunks while training runs; epoch_iters fixes the epoch length
    # (and with epochs the LR schedule) however much data there is; 0 = one pass over the data.
    data_glob=[], epoch_iters=0, save_every_s=0,
    # canonical_corners: the keypoints' order is image-based (data.canonicalise_corners), for
    # class-agnostic models whose id (and so the tag's rotation) comes from decoding
    canonical_corners=False,
    # merge_classes: every label becomes class 0 (nc 1): one "marker" class for all the families
    # listed in `families`, the family (and id) coming from decoding, as the plugin does
    merge_classes=False, families=None,
    # init_from: a checkpoint whose EMA weights start this run (a fresh optimizer and schedule);
    # a class head of another width starts from the mean of that checkpoint's class channels
    init_from=None,
    # act: the convolutions' activation (model.ACTIVATIONS): silu (YOLOv8's) or relu (fused by
    # OpenCV DNN, ~30 % less inference time); init_from weights of another activation fine-tune
    act="silu",
    aug=dict(mosaic=0.5, affine=0.8, degrees=5.0, translate=0.1, scale=[0.7, 1.4], shear=2.0, perspective=0.0003,
             hsv=0.8, blur=0.3, noise=0.3),
    loss=dict(box=7.5, cls=0.5, dfl=1.5, pose=12.0, kobj=1.0),
)


def load_config(path, overrides):
    cfg = copy.deepcopy(DEFAULTS)
    if path:
        with open(path) as f:
            user = yaml.safe_load(f) or {}
        unknown = set(user) - set(cfg)
        if unknown:
            raise SystemExit(f"{path}: unknown keys {sorted(unknown)}")
        for k, v in user.items():
            if isinstance(v, dict) and isinstance(cfg.get(k), dict):
                cfg[k].update(v)
            else:
                cfg[k] = v
        base = os.path.dirname(os.path.abspath(path))
        cfg["data"] = [d if os.path.isabs(d) else os.path.normpath(os.path.join(base, d)) for d in cfg["data"]]
        if cfg["val_data"]:
            cfg["val_data"] = [d if os.path.isabs(d) else os.path.normpath(os.path.join(base, d))
                               for d in cfg["val_data"]]
        cfg["data_glob"] = [d if os.path.isabs(d) else os.path.normpath(os.path.join(base, d))
                            for d in cfg["data_glob"]]
        if cfg["init_from"] and not os.path.isabs(cfg["init_from"]):
            cfg["init_from"] = os.path.normpath(os.path.join(base, cfg["init_from"]))
    apply_overrides(cfg, overrides)
    return cfg


def apply_overrides(cfg, overrides):
    """--set KEY=YAML onto a config (a new run's, or a checkpoint's on resume), each key checked;
    the activation too, before minutes of loading data rather than when the network is built."""
    known = set(cfg) | set(DEFAULTS)
    for o in overrides:
        k, eq, v = o.partition("=")
        if not eq:
            raise SystemExit(f"--set {o}: expected KEY=VALUE")
        if k not in known:
            raise SystemExit(f"--set {o}: unknown key '{k}' (known: {', '.join(sorted(known))})")
        cfg[k] = yaml.safe_load(v)
    act = cfg.get("act", "silu")
    if act not in ACTIVATIONS:
        raise SystemExit(f"act '{act}' is none of {sorted(ACTIVATIONS)}")


class ModelEMA:
    """Exponential moving average of the weights, with a ramp (ultralytics' ModelEMA)."""

    def __init__(self, model, decay=0.9999, tau=1000, updates=0):
        self.ema = copy.deepcopy(model).eval()
        self.updates, self.decay, self.tau = updates, decay, tau
        for p in self.ema.parameters():
            p.requires_grad_(False)

    @torch.no_grad()
    def update(self, model):
        self.updates += 1
        d = self.decay * (1 - math.exp(-self.updates / self.tau))
        msd = model.state_dict()
        for k, v in self.ema.state_dict().items():
            if v.dtype.is_floating_point:
                v *= d
                v += (1 - d) * msd[k].detach()


def build_optimizer(model, lr, wd):
    decay, no_decay = [], []
    for mname, m in model.named_modules():
        for pname, p in m.named_parameters(recurse=False):
            if pname == "bias" or isinstance(m, torch.nn.BatchNorm2d):
                no_decay.append(p)
            else:
                decay.append(p)
    return torch.optim.AdamW([{"params": decay, "weight_decay": wd}, {"params": no_decay, "weight_decay": 0.0}],
                             lr=lr, betas=(0.9, 0.999))


def lr_at(it, total, cfg):
    if it < cfg["warmup_iters"]:
        return cfg["lr0"] * (it + 1) / cfg["warmup_iters"]
    p = (it - cfg["warmup_iters"]) / max(total - cfg["warmup_iters"], 1)
    return cfg["lr0"] * (cfg["lrf"] + (1 - cfg["lrf"]) * 0.5 * (1 + math.cos(math.pi * min(p, 1.0))))


def save_atomic(obj, path):
    tmp = path + ".tmp"
    torch.save(obj, tmp)
    os.replace(tmp, path)


def init_weights(model, path, log):
    """Loads a checkpoint's EMA weights into `model`; a class head whose output count differs
    (e.g. four family classes -> one marker class) gets the mean of the old class channels."""
    src = torch.load(path, map_location="cpu")
    src = src["ema"] if "ema" in src else src["model"]
    dst = model.state_dict()
    merged = []
    for k, v in dst.items():
        if k not in src:
            raise SystemExit(f"init_from {path}: no weights for {k}")
        w = src[k]
        if w.shape != v.shape:
            if w.dim() >= 1 and w.shape[1:] == v.shape[1:] and v.shape[0] == 1:
                w = w.mean(0, keepdim=True)
                merged.append(k)
            else:
                raise SystemExit(f"init_from {path}: {k} is {tuple(w.shape)}, the model needs {tuple(v.shape)}")
        dst[k] = w.to(v.dtype)
    model.load_state_dict(dst)
    log(f"weights from {path}" + (f" (class channels averaged: {', '.join(merged)})" if merged else ""))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", help="training config YAML (see configs/)")
    ap.add_argument("--out", required=True, help="run folder: checkpoints and logs")
    ap.add_argument("--set", action="append", default=[], help="override a config key: key=YAML")
    ap.add_argument("--max-iters", type=int, default=0, help="stop after this many iterations (smoke tests)")
    args = ap.parse_args(argv)

    os.makedirs(args.out, exist_ok=True)
    last = os.path.join(args.out, "last.pt")
    ckpt = torch.load(last, map_location="cpu") if os.path.exists(last) else None
    cfg = ckpt["cfg"] if ckpt else load_config(args.config, args.set)
    if ckpt:  # allow changing e.g. time_limit_h or epochs on resume
        apply_overrides(cfg, args.set)
    logf = open(os.path.join(args.out, "progress.log"), "a", buffering=1)

    def log(msg):
        line = time.strftime("%Y-%m-%d %H:%M:%S ") + msg
        print(line, flush=True)
        logf.write(line + "\n")

    torch.set_num_threads(int(cfg["threads"]))
    torch.manual_seed(cfg["seed"])
    w, h = cfg["imgsz"]
    assert w % 32 == 0 and h % 32 == 0, "imgsz must be multiples of 32"
    if not ckpt:
        with open(os.path.join(args.out, "config.yaml"), "w") as f:
            yaml.safe_dump(cfg, f, sort_keys=False)
    log(f"{'resuming' if ckpt else 'starting'}: {json.dumps(cfg)}")

    def train_roots():
        roots = list(cfg["data"])
        for g in cfg["data_glob"]:
            roots += sorted(d for d in glob.glob(g) if os.path.isdir(d) and not d.endswith(".tmp"))
        return roots

    t0 = time.time()
    roots = train_roots()
    canon = bool(cfg["canonical_corners"])
    merge = bool(cfg["merge_classes"])
    if merge and cfg["nc"] != 1:
        raise SystemExit(f"merge_classes needs nc 1, the config has nc {cfg['nc']}")
    train = RamDataset(roots, "train", w, h, cfg["nkpt"], cfg["max_train_images"], log=log, canonical=canon,
                       merge_classes=merge)
    val = RamDataset(cfg["val_data"] or cfg["data"], "val", w, h, cfg["nkpt"], cfg["val_images"], log=log,
                     canonical=canon, merge_classes=merge)
    log(f"data in RAM: {len(train)} train, {len(val)} val images ({train.images.nbytes / 1e9:.2f} GB), "
        f"{sum(len(l) for l in train.labels)} train markers, {time.time() - t0:.0f} s")

    model = model_from_cfg(cfg).to(memory_format=torch.channels_last)
    if not ckpt and cfg["init_from"]:
        init_weights(model, cfg["init_from"], log)
    log(f"model: width {cfg['width']} depth {cfg['depth']} reg_max {cfg['reg_max']} nkpt {cfg['nkpt']}, "
        f"{count_params(model) / 1e6:.3f} M parameters")
    opt = build_optimizer(model, cfg["lr0"], cfg["weight_decay"])
    ema = ModelEMA(model, cfg["ema_decay"], cfg["ema_tau"])
    criterion = YoloLoss(model, **cfg["loss"])
    iters_per_epoch = int(cfg["epoch_iters"]) or len(train) // cfg["batch"]
    total_iters = iters_per_epoch * cfg["epochs"]
    epoch, it_in_epoch, global_it, best = 0, 0, 0, -1.0
    train_seconds = 0.0
    if ckpt:
        model.load_state_dict(ckpt["model"])
        ema.ema.load_state_dict(ckpt["ema"])
        ema.updates = ckpt["ema_updates"]
        opt.load_state_dict(ckpt["optimizer"])
        epoch, it_in_epoch, global_it = ckpt["epoch"], ckpt["it_in_epoch"], ckpt["global_it"]
        best, train_seconds = ckpt["best"], ckpt.get("train_seconds", 0.0)
        log(f"resumed at epoch {epoch} iteration {it_in_epoch}/{iters_per_epoch} (global {global_it})")

    def checkpoint(tag=""):
        save_atomic(dict(cfg=cfg, model=model.state_dict(), ema=ema.ema.state_dict(), ema_updates=ema.updates,
                         optimizer=opt.state_dict(), epoch=epoch, it_in_epoch=it_in_epoch, global_it=global_it,
                         best=best, train_seconds=train_seconds), last)

    def validate():
        nonlocal best
        tv = time.time()
        m = evaluate(ema.ema, val, conf_thr=cfg["conf_thr"])
        m.update(epoch=epoch, it=global_it, train_hours=train_seconds / 3600, val_s=time.time() - tv)
        with open(os.path.join(args.out, "metrics.jsonl"), "a") as f:
            f.write(json.dumps(m) + "\n")
        log("val: " + " ".join(f"{k} {v:.4f}" if isinstance(v, float) else f"{k} {v}" for k, v in m.items()))
        if m["map"] > best:
            best = m["map"]
            save_atomic(dict(cfg=cfg, ema=ema.ema.state_dict(), metrics=m), os.path.join(args.out, "best.pt"))
            log(f"new best mAP50-95 {best:.4f}")

    model.train()
    stop = False
    last_save = time.time()
    first_epoch = True
    aug = None
    while epoch < cfg["epochs"] and not stop:
        if cfg["data_glob"] and not first_epoch:
            new_roots = train_roots()
            if new_roots != roots:
                roots = new_roots
                aug = None
                # decodes only the new chunks' images (peak RAM: both copies)
                train = RamDataset(roots, "train", w, h, cfg["nkpt"], cfg["max_train_images"], log=log,
                                   canonical=canon, reuse=train, merge_classes=merge)
                log(f"data rescanned: {len(roots)} roots, {len(train)} train images, "
                    f"{sum(len(l) for l in train.labels)} markers")
        first_epoch = False
        perm = np.random.RandomState(cfg["seed"] * 1000 + epoch).permutation(len(train))
        if len(perm) < iters_per_epoch * cfg["batch"]:  # fixed-length epochs over a small data set
            reps = -(-iters_per_epoch * cfg["batch"] // len(perm))
            rs = np.random.RandomState(cfg["seed"] * 1000 + epoch)
            perm = np.concatenate([rs.permutation(len(train)) for _ in range(reps)])
        aug = Augmenter(train, dict(cfg["aug"], canonical_corners=canon), seed=cfg["seed"] * 1000003 + global_it)
        tl, tn, tw = 0.0, 0, time.time()
        while it_in_epoch < iters_per_epoch:
            ti = time.time()
            idx = perm[it_in_epoch * cfg["batch"]:(it_in_epoch + 1) * cfg["batch"]]
            samples = [aug(int(i)) for i in idx]
            x, targets = collate([s[0] for s in samples], [s[1] for s in samples])
            lr = lr_at(global_it, total_iters, cfg)
            for g in opt.param_groups:
                g["lr"] = lr
            out = model(x)
            loss, parts = criterion(out, targets)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
            opt.step()
            ema.update(model)
            it_in_epoch += 1
            global_it += 1
            train_seconds += time.time() - ti
            tl += float(loss) / cfg["batch"]
            tn += 1
            if global_it % cfg["log_every"] == 0:
                ips = tn * cfg["batch"] / (time.time() - tw)
                log(f"epoch {epoch} it {it_in_epoch}/{iters_per_epoch} lr {lr:.5f} loss {tl / tn:.4f} "
                    + " ".join(f"{k} {v:.3f}" for k, v in parts.items()) + f" {ips:.1f} img/s")
                tl, tn, tw = 0.0, 0, time.time()
            if global_it % cfg["save_every"] == 0 or (cfg["save_every_s"] and
                                                         time.time() - last_save > cfg["save_every_s"]):
                checkpoint()
                last_save = time.time()
            if args.max_iters and global_it >= args.max_iters:
                stop = True
                break
            if cfg["time_limit_h"] and train_seconds > cfg["time_limit_h"] * 3600:
                log(f"time limit {cfg['time_limit_h']} h reached")
                stop = True
                break
        if not stop:
            epoch += 1
            it_in_epoch = 0
        checkpoint()
        validate()
        checkpoint()
    log(f"done: epoch {epoch}, {global_it} iterations, {train_seconds / 3600:.2f} h of training, best mAP50-95 {best:.4f}")


if __name__ == "__main__":
    main()
