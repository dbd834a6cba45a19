#!/usr/bin/python3
"""Soak test (issue 13, point 6): a long simulated flight through the default pipeline, as fast
as the machine allows (the sim source is not paced to the clock; the closed eight is flown lap
after lap for as long as duration_s says), with the runner's resident memory, open file
descriptors and threads sampled.

    /usr/bin/python3 tests/soak/soak.py --runner build/bin/yolotag-run --frames 100000 --out out/soak
    /usr/bin/python3 tests/soak/soak.py --replot out/soak      # figure and verdict again

Writes OUT/samples.csv as it goes (seconds, frames written, RSS kB, fds, threads, 1-min load
average), OUT/summary.json and OUT/soak.png. Passes (exit 0) when the run ends with exit 0
after at least --frames frames, the RSS grows by at most 5 % from the end of warm-up (the first
10 % of the frames) to the end (the largest sample after warm-up counts), and the fd and thread
counts stay constant after warm-up (up to the last 1 % of the frames: the shutdown closes them).
Ctrl-C stops the run cleanly; what was sampled is kept and
judged (it fails for too few frames).
"""
import argparse
import csv
import json
import os
import platform
import signal
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIELDS = ["seconds", "frames", "rss_kb", "fds", "threads", "load1"]
MAX_RSS_GROWTH_PCT = 5.0
WARMUP_FRACTION = 0.1
SHUTDOWN_FRACTION = 0.01


def proc_numbers(pid):
    """RSS (kB), open fds, threads of a live process, or None when it is gone."""
    try:
        rss = None
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    rss = int(line.split()[1])
        fds = len(os.listdir(f"/proc/{pid}/fd"))
        threads = len(os.listdir(f"/proc/{pid}/task"))
        return (rss, fds, threads) if rss is not None else None
    except (FileNotFoundError, ProcessLookupError, PermissionError):
        return None


def load1():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


class RowCounter:
    """Counts the lines of a file that is still being written, reading only what is new."""

    def __init__(self, path):
        self.path, self.offset, self.lines = path, 0, 0

    def update(self):
        try:
            with open(self.path, "rb") as f:
                f.seek(self.offset)
                chunk = f.read()
        except FileNotFoundError:
            return 0
        self.offset += len(chunk)
        self.lines += chunk.count(b"\n")
        return max(0, self.lines - 1)  # the header


def read_samples(path):
    """samples.csv as tuples (seconds, frames, rss_kb, fds, threads, load1 or None)."""
    out = []
    with open(path) as f:
        for row in csv.DictReader(f):
            out.append((float(row["seconds"]), int(row["frames"]), int(row["rss_kb"]), int(row["fds"]),
                        int(row["threads"]), float(row["load1"]) if row.get("load1") else None))
    return out


def judge(samples, target_frames, summary):
    """Adds the verdict's numbers to `summary`; True when memory, fds and threads pass."""
    # The steady run: after warm-up, until shortly before the last frame (at the end the source's
    # thread exits while the queued frames drain, then the other stages' threads and the files
    # close: that is the shutdown, not a leak).
    last = max((s[1] for s in samples), default=0)
    end = last - max(SHUTDOWN_FRACTION * target_frames, 100)
    warm = [s for s in samples if WARMUP_FRACTION * target_frames <= s[1] < end]
    if len(warm) < 2:
        summary["verdict"] = "too few samples after warm-up"
        return False
    rss0, rss_end, rss_max = warm[0][2], warm[-1][2], max(s[2] for s in warm)
    fds = sorted({s[3] for s in warm})
    threads = sorted({s[4] for s in warm})
    loads = [s[5] for s in samples if s[5] is not None]
    summary.update({
        "warmup_frames": int(WARMUP_FRACTION * target_frames),
        "rss_kb_end_of_warmup": rss0, "rss_kb_at_end": rss_end, "rss_kb_max_after_warmup": rss_max,
        "rss_growth_pct_end": round(100.0 * (rss_end - rss0) / rss0, 2),
        "rss_growth_pct_max": round(100.0 * (rss_max - rss0) / rss0, 2),
        "fds_after_warmup": fds, "threads_after_warmup": threads,
        "load1_min_mean_max": [min(loads), round(sum(loads) / len(loads), 2), max(loads)] if loads else None,
    })
    return summary["rss_growth_pct_max"] <= MAX_RSS_GROWTH_PCT and len(fds) == 1 and len(threads) == 1


def plot(samples, target_frames, title, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no plot", file=sys.stderr)
        return
    xs = [s[1] / 1000.0 for s in samples]
    warm = WARMUP_FRACTION * target_frames / 1000.0
    fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    ax[0].plot(xs, [s[2] / 1024 for s in samples], lw=1)
    after = [s for s in samples if s[1] >= WARMUP_FRACTION * target_frames]
    if after:
        ref = after[0][2] / 1024
        ax[0].axhline(ref * (1 + MAX_RSS_GROWTH_PCT / 100), color="tab:red", ls=":", lw=0.8,
                      label=f"pass limit: +{MAX_RSS_GROWTH_PCT:g} % over the end of warm-up")
    ax[0].set_ylabel("resident memory, MiB")
    ax[0].set_ylim(bottom=0)
    ax[1].plot(xs, [s[3] for s in samples], lw=1, color="tab:green")
    ax[1].set_ylabel("open file descriptors")
    ax[1].set_ylim(bottom=0, top=max(s[3] for s in samples) * 1.3 + 1)
    ax[2].plot(xs, [s[4] for s in samples], lw=1, color="tab:purple")
    ax[2].set_ylabel("threads")
    ax[2].set_ylim(bottom=0, top=max(s[4] for s in samples) * 1.3 + 1)
    for a in ax:
        a.axvline(warm, color="grey", ls="--", lw=0.8, label="end of warm-up (10 %)")
        a.grid(alpha=0.3)
    ax[0].legend(loc="lower right", fontsize=8)
    ax[0].set_title(title, fontsize=10)
    ax[2].set_xlabel("frames written (thousands)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def finish(out, samples, summary, target_frames):
    ok = summary.get("exit_code") == 0 and summary.get("frames", 0) >= target_frames
    if summary.get("frames", 0) < target_frames:
        summary["verdict"] = f"only {summary.get('frames', 0)} of {target_frames} frames"
    ok = judge(samples, target_frames, summary) and ok
    summary["pass"] = ok
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print(json.dumps(summary, indent=2))
    title = (f"yolotag-run, default pipeline: {summary.get('frames', 0):,} sim frames in "
             f"{summary.get('wall_s', 0):.0f} s ({summary.get('fps', 0)} FPS)")
    plot(samples, target_frames, title, os.path.join(out, "soak.png"))
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runner", default=os.path.join(REPO, "build/bin/yolotag-run"))
    ap.add_argument("--pipeline", default=os.path.join(REPO, "pipelines/default.yaml"))
    ap.add_argument("--frames", type=int, default=100000)
    ap.add_argument("--fps", type=float, default=30.0, help="the sim source's frame rate (the pipeline's)")
    ap.add_argument("--interval", type=float, default=1.0, help="seconds between samples")
    ap.add_argument("--out", default=os.path.join(REPO, "out/soak"))
    ap.add_argument("--replot", metavar="OUT", help="judge and plot OUT/samples.csv and OUT/summary.json again")
    args = ap.parse_args()

    if args.replot:
        with open(os.path.join(args.replot, "summary.json")) as f:
            summary = json.load(f)
        target = summary.get("target_frames", args.frames)
        return finish(args.replot, read_samples(os.path.join(args.replot, "samples.csv")), summary, target)

    os.makedirs(args.out, exist_ok=True)
    poses = os.path.join(args.out, "poses.csv")
    # The paper preset drops 1 % of the frames (seeded): fly 2 % longer so that at least
    # --frames frames reach the sinks.
    duration = args.frames * 1.02 / args.fps
    cmd = [args.runner, args.pipeline, "--quiet",
           "--set", f"source.duration_s={duration:.6f}",
           "--set", f"sinks.0.path={poses}",
           "--set", f"sinks.0.detections_path={os.path.join(args.out, 'detections.csv')}",
           "--stats-json", os.path.join(args.out, "stats.json")]
    print(" ".join(cmd), flush=True)
    t0 = time.monotonic()
    log = open(os.path.join(args.out, "runner.log"), "w")
    proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
    # Ctrl-C (the terminal sends it to both): the runner stops cleanly, the samples are judged.
    signal.signal(signal.SIGINT, lambda *_: proc.send_signal(signal.SIGINT))
    counter = RowCounter(poses)
    samples = []
    with open(os.path.join(args.out, "samples.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(FIELDS)
        while proc.poll() is None:
            n = proc_numbers(proc.pid)
            if n is not None:
                samples.append((round(time.monotonic() - t0, 2), counter.update(), *n, load1()))
                w.writerow(samples[-1])
                f.flush()
            time.sleep(args.interval)
    wall = time.monotonic() - t0
    frames = counter.update()
    summary = {"command": " ".join(cmd), "exit_code": proc.returncode, "target_frames": args.frames,
               "frames": frames, "wall_s": round(wall, 1), "fps": round(frames / wall, 1) if wall > 0 else 0,
               "samples": len(samples), "cpu": cpu_model(), "cpus": os.cpu_count(), "nice": os.nice(0)}
    return finish(args.out, samples, summary, args.frames)


if __name__ == "__main__":
    sys.exit(main())
