#!/usr/bin/python3
"""Markdown tables from yolov8-bench's JSON lines: per preset, every detector's recall,
precision, wrong ids, corner error and time, pooled over the flights of that preset.
    python3 bench_table.py results.jsonl"""
import json
import sys
from collections import OrderedDict, defaultdict

rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
groups = OrderedDict()
for r in rows:
    split, preset, _ = r["label"].split("/")
    groups.setdefault((split, preset), OrderedDict()).setdefault(r["detector"], []).append(r)
for (split, preset), dets in groups.items():
    flights = len(next(iter(dets.values())))
    print(f"\n**{split} flights, {preset} preset** ({flights} flights)\n")
    print("| detector | frames | markers | recall | precision | wrong ids | recall, any id | corner err px (mean / p95) | ms median (mean) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for name, rs in dets.items():
        gt = sum(r["gt"] for r in rs)
        tp = sum(r["tp"] for r in rs)
        fp = sum(r["fp"] for r in rs)
        frames = sum(r["frames"] for r in rs)
        any_id = sum(r["recall_any_id"] * r["gt"] for r in rs) / max(gt, 1)
        ce = sum(r["corner_err_px"] * r["tp"] for r in rs) / max(tp, 1)
        cp = max(r["corner_err_p95_px"] for r in rs)
        ms = sum(r["ms_median"] * r["frames"] for r in rs) / max(frames, 1)
        mm = sum(r["ms_mean"] * r["frames"] for r in rs) / max(frames, 1)
        wrong = sum(r["fp_wrong_id"] for r in rs)
        print(f"| {name} | {frames} | {gt} | {tp / max(gt, 1):.4f} | {tp / max(tp + fp, 1):.4f} | {wrong} | "
              f"{any_id:.4f} | {ce:.3f} / {cp:.2f} | {ms:.0f} ({mm:.0f}) |")
