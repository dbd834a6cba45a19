#!/usr/bin/python3
"""Plots of one yolotag-ab comparison, from its results.json:

  xy.png          x-y overlay of the ground truth and every configuration (first seed), markers
  error_time.png  3-D position error over time, every configuration (first seed)
  latency.png     per-stage latency (median, whisker to p95), every configuration
  filter_<raw>__<filtered>.png   for each pair of configurations that differ only in the
                  filter: spectrum of x, y, z before/after (the paper's Fig. 3) and the
                  filter's measured Bode magnitude and phase (cross-spectral estimate
                  H = P_uy / P_uu with u = raw - gt, y = filtered - gt, drawn where the
                  coherence is >= 0.5), with a butterworth filter's design response

    plot_ab.py --results OUT/results.json --out OUT
"""
import argparse
import json
import os
import re

import numpy as np
from scipy import signal

import yolotag_plots as yp


def first_ok_run(cfg):
    for r in cfg["runs"]:
        if r.get("ok") and r.get("curves_csv"):
            return r
    return None


def plot_xy(configs, markers, out):
    fig, ax = yp.plt.subplots(figsize=(8, 7))
    gt_drawn = False
    for i, cfg in enumerate(configs):
        run = first_ok_run(cfg)
        if run is None:
            continue
        curves = yp.read_curves(run["curves_csv"])
        if not gt_drawn:
            gt = curves["gt"][1]
            ax.plot(gt[:, 0], gt[:, 1], **yp.GT_STYLE)
            gt_drawn = True
        _, est = yp.break_gaps(*curves["est"])
        ax.plot(est[:, 0], est[:, 1], lw=0.9, color=yp.COLORS[i % len(yp.COLORS)], label=cfg["name"], zorder=2,
                alpha=0.85)
    yp.draw_markers(ax, markers)
    yp.finish_xy(ax, "x-y trajectories (first seed of each configuration)")
    yp.save(fig, os.path.join(out, "xy.png"))


def plot_error_time(configs, out):
    fig, ax = yp.plt.subplots(figsize=(9, 4.5))
    for i, cfg in enumerate(configs):
        run = first_ok_run(cfg)
        if run is None:
            continue
        p = yp.read_pairs(run["pairs_csv"])
        t = p["t"] - np.nanmin(p["t"]) if not np.all(np.isnan(p["t"])) else np.arange(len(p["t"]))
        t, e = yp.break_gaps(t, p["err_3d"])
        ax.plot(t, e, lw=0.8, color=yp.COLORS[i % len(yp.COLORS)], label=cfg["name"])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("3-D position error [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("error over time (first seed of each configuration)")
    yp.save(fig, os.path.join(out, "error_time.png"))


def plot_latency(configs, out):
    stages = []
    for cfg in configs:
        for r in cfg["runs"]:
            for s in (r.get("stats") or {}).get("stages", []):
                if s["stage"] not in stages:
                    stages.append(s["stage"])
    if not stages:
        return
    fig, ax = yp.plt.subplots(figsize=(9, 1.2 + 0.45 * len(stages) * max(1, len(configs)) ** 0.6))
    h = 0.8 / max(1, len(configs))
    for i, cfg in enumerate(configs):
        med = {s: [] for s in stages}
        p95 = {s: [] for s in stages}
        for r in cfg["runs"]:
            for s in (r.get("stats") or {}).get("stages", []):
                if s.get("median_ms") is not None:
                    med[s["stage"]].append(s["median_ms"])
                    p95[s["stage"]].append(s.get("p95_ms") or s["median_ms"])
        y = np.arange(len(stages)) + i * h
        m = np.array([np.mean(med[s]) if med[s] else np.nan for s in stages])
        q = np.array([np.mean(p95[s]) if p95[s] else np.nan for s in stages])
        ax.barh(y, m, height=h * 0.9, color=yp.COLORS[i % len(yp.COLORS)], label=cfg["name"])
        ax.errorbar(m, y, xerr=[np.zeros_like(m), np.maximum(q - m, 0)], fmt="none", ecolor="black", capsize=2, lw=0.8)
    ax.set_yticks(np.arange(len(stages)) + 0.4 - h / 2)
    ax.set_yticklabels(stages)
    ax.invert_yaxis()
    ax.set_xlabel("time per item [ms] (bar: median, whisker: p95; mean over seeds)")
    ax.grid(True, axis="x", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title("per-stage latency")
    yp.save(fig, os.path.join(out, "latency.png"))


def uniform(t, xyz, grid):
    return np.stack([np.interp(grid, t, xyz[:, k]) for k in range(3)], axis=1)


def design_response(filt, fs, freq_hz):
    """Frequency response of the filter as configured (butterworth only): from its explicit
    b/a coefficients, else scipy's Butterworth design of the same order and cutoff. None for
    other filters."""
    if not filt or filt.get("plugin") != "butterworth":
        return None
    b = list(filt.get("b") or [])
    a = list(filt.get("a") or [])
    fsd = float(filt.get("sample_hz") or 0) or fs
    if b and a:
        if len(a) == len(b) - 1:  # difference form y = sum b x + sum a y: a1..an
            a = [1.0] + [-float(x) for x in a]
    else:
        b, a = signal.butter(int(filt.get("order", 2)), float(filt.get("cutoff_hz", 2.0)), fs=fsd)
    _, h = signal.freqz(b, a, worN=freq_hz, fs=fsd)
    if filt.get("mode") == "zero_phase":  # forward-backward: |H|^2, no phase
        h = np.abs(h) ** 2
    return h


def plot_filter(raw_cfg, filt_cfg, out):
    raw_run, filt_run = first_ok_run(raw_cfg), first_ok_run(filt_cfg)
    if raw_run is None or filt_run is None:
        return
    raw_curves = yp.read_curves(raw_run["curves_csv"])
    tr, xr = raw_curves["est"]
    tg, xg = raw_curves["gt"]
    tf, xf = yp.read_curves(filt_run["curves_csv"])["est"]
    if len(tr) < 64 or len(tf) < 64 or np.any(np.isnan(tr)) or np.any(np.isnan(tf)):
        return
    dt = float(np.median(np.diff(tr)))
    lo, hi = max(tr[0], tf[0]), min(tr[-1], tf[-1])
    grid = np.arange(lo, hi, dt)
    if len(grid) < 64:
        return
    # Frames without a pose are bridged linearly: both series on one uniform clock.
    r = uniform(tr, xr, grid)
    f = uniform(tf, xf, grid)
    g = uniform(tg, xg, grid) if len(tg) >= 2 and not np.any(np.isnan(tg)) else None
    fs = 1.0 / dt
    fig, axes = yp.plt.subplots(3, 3, figsize=(13, 9))
    nper = min(256, len(grid) // 4)
    for k, axis in enumerate("xyz"):
        # Spectrum before/after (amplitude of the detrended series).
        rf = np.fft.rfft(signal.detrend(r[:, k]) * np.hanning(len(grid)))
        ff = np.fft.rfft(signal.detrend(f[:, k]) * np.hanning(len(grid)))
        freq = np.fft.rfftfreq(len(grid), dt)
        ax = axes[0, k]
        ax.semilogy(freq[1:], np.abs(rf[1:]) * 2 / len(grid), lw=0.8, label=f"raw ({raw_cfg['name']})")
        ax.semilogy(freq[1:], np.abs(ff[1:]) * 2 / len(grid), lw=0.8, label=f"filtered ({filt_cfg['name']})")
        ax.set_title(f"spectrum of {axis}")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel("amplitude [m]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
        # Measured frequency response raw -> filtered, on the errors against ground truth:
        # the filter is linear, so (filtered - gt) = F(raw - gt) + (F(gt) - gt), and the
        # second term does not correlate with the raw error. The raw error excites every
        # frequency (the trajectory itself only the lowest), so the estimate holds across
        # the band.
        u = r[:, k] - (g[:, k] if g is not None else 0)
        y = f[:, k] - (g[:, k] if g is not None else 0)
        fr, pxy = signal.csd(u, y, fs=fs, nperseg=nper)
        _, pxx = signal.welch(u, fs=fs, nperseg=nper)
        _, coh = signal.coherence(u, y, fs=fs, nperseg=nper)
        h = pxy / np.maximum(pxx, 1e-300)
        w = 2 * np.pi * fr
        good = (coh >= 0.5) & (w > 0)
        mag = 20 * np.log10(np.maximum(np.abs(h), 1e-12))
        phase = np.degrees(np.angle(h))  # the untrusted bins: wrapped, never unwrapped through noise
        # Unwrap the trustworthy bins on their own: noisy bins in between must not add turns.
        phase_good = np.full_like(phase, np.nan)
        phase_good[good] = np.degrees(np.unwrap(np.angle(h[good])))
        hd = design_response(filt_cfg.get("filter"), fs, fr)
        design = {}
        if hd is not None:
            design = {1: 20 * np.log10(np.maximum(np.abs(hd), 1e-12)), 2: np.degrees(np.unwrap(np.angle(hd)))}
            for row in design:  # the bilinear zero at Nyquist: nothing to see there
                design[row] = np.where(fr < 0.98 * fs / 2, design[row], np.nan)
        for row, vals, vals_good, label in ((1, mag, np.where(good, mag, np.nan), "magnitude [dB]"),
                                            (2, phase, phase_good, "phase [deg]")):
            ax = axes[row, k]
            ax.semilogx(w[w > 0], vals_good[w > 0], lw=1.2, label="measured (coherence >= 0.5)")
            ax.semilogx(w[w > 0], vals[w > 0], lw=0.5, alpha=0.35, color="gray", label="all frequencies")
            if row in design:
                ax.semilogx(w[w > 0], design[row][w > 0], lw=1.0, ls="--", color="tab:red", label="design")
            if row == 1:  # a bilinear design has a zero at Nyquist: keep the axis on the data
                finite = vals[(w > 0) & good]
                lo = np.min(finite) if finite.size else -60
                ax.set_ylim(max(lo - 10, -100), 5)
            ax.set_xlabel("angular frequency [rad/s]")
            ax.set_ylabel(label)
            ax.grid(True, which="both", alpha=0.3)
            ax.set_title(f"{axis}: filter {label.split()[0]}")
            ax.legend(fontsize=7)
    cover = min(len(tr), len(tf)) / max(1, len(grid))
    note = "" if cover > 0.95 else (f"; only {100 * cover:.0f} % of frames have a pose, gaps bridged linearly: "
                                    "the measured response is approximate")
    fig.suptitle(f"filter {filt_cfg['name']} against {raw_cfg['name']} (first seed, {fs:.1f} Hz{note})")
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", f"filter_{raw_cfg['name']}__{filt_cfg['name']}.png")
    yp.save(fig, os.path.join(out, name))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.results) as f:
        res = json.load(f)
    configs = res["configurations"]
    markers = yp.read_map(res.get("map"))
    plot_xy(configs, markers, a.out)
    plot_error_time(configs, a.out)
    plot_latency(configs, a.out)
    by_name = {c["name"]: c for c in configs}
    for pair in res.get("filter_pairs", []):
        plot_filter(by_name[pair["raw"]], by_name[pair["filtered"]], a.out)


if __name__ == "__main__":
    main()
