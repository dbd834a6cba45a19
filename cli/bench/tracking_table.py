#!/usr/bin/env python3
"""The table of the tracking benchmarks (cli/bench/replay_loop.sh's JSON lines): per flight and
pipeline, in the order the pipelines first appear, the medians over the repeats (FPS, CPU ms per
frame of the whole process, CPU ms per frame of the detector's own thread) and their ratios to
the anchor (apriltag_d1, the full-frame decimate-1 search), with detections, recall against the
sim's true corners, valid poses, ATE, and the tracking counts (frames decoded in the regions
only; frames the whole frame was searched after a miss). Detections, recall, valid poses and ATE
are those of the first repeat (a replay is deterministic: every repeat gives the same).

    tracking_table.py RESULTS.jsonl [ANCHOR]
"""
import json
import statistics
import sys

rows = [json.loads(l) for l in open(sys.argv[1])]
anchor = sys.argv[2] if len(sys.argv) > 2 else "apriltag_d1"
keys = sorted({(r["preset"], r["trajectory"]) for r in rows}, key=lambda k: (k[0] != "paper", k[1]))
pipes = []
for r in rows:
    if r["pipeline"] not in pipes:
        pipes.append(r["pipeline"])


def fmt(v, f="%.2f"):
    return "-" if v is None else f % v


print("| flight | pipeline | runs | FPS | FPS / anchor | CPU ms per frame | anchor's CPU / this | detector thread CPU ms "
      "| detections | recall | valid poses | ATE 3-D mm | frames in regions only (whole after a miss) |")
print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
for k in keys:
    med = {}
    for p in pipes:
        rs = [r for r in rows if (r["preset"], r["trajectory"]) == k and r["pipeline"] == p]
        if rs:
            det_cpu = [r.get("stage_cpu_ms", {}).get("detector") for r in rs]
            det_cpu = [v for v in det_cpu if v is not None]
            med[p] = (statistics.median(r["fps"] for r in rs), statistics.median(r["cpu_ms_per_frame"] for r in rs),
                      statistics.median(det_cpu) if det_cpu else None, rs)
    a = med.get(anchor)
    for p, (fps, cpu, det_cpu, rs) in med.items():
        r0 = rs[0]
        tracked = r0.get("tracked_frames")
        print("| %s %s | %s | %d | %.1f | %s | %.2f | %s | %s | %d | %s | %d | %.2f | %s |" % (
            k[0], k[1], p, len(rs), fps, fmt(fps / a[0]) if a else "-", cpu, fmt(a[1] / cpu) if a else "-",
            fmt(det_cpu), r0["detections"], fmt(r0.get("recall"), "%.4f"), r0["valid_poses"], 1000 * r0["ate_3d"],
            "-" if tracked is None else "%d (%d)" % (tracked, r0.get("full_after_miss", 0))))
