#!/usr/bin/python3
"""Generates the reference data the butterworth filter's tests compare against.

Run ONCE with Debian's scipy (/usr/bin/python3) and commit the output; the tests never run
Python. Writes, beside this script:
  butter_reference.txt     `butter <order> <wn>` then lines `b ...` and `a ...` (17 digits)
  filter_reference.txt     a test signal and scipy's sosfilt (steady-state start) and
                           sosfiltfilt (default odd padding) of it for a few designs
"""
import os
import numpy as np
import scipy
from scipy import signal

here = os.path.dirname(os.path.abspath(__file__))

# Normalised cutoffs (fraction of Nyquist) chosen to cover the useful range: 0.02 is 0.3 Hz at
# 30 FPS, 1/3 is the paper's 5 Hz at 30 FPS, 0.8 is close to Nyquist.
cutoffs = [0.02, 0.05, 0.1, 0.2, 1.0 / 3.0, 0.5, 0.8]
with open(os.path.join(here, "butter_reference.txt"), "w") as f:
    f.write("# scipy %s signal.butter(order, wn) (btype low, analog False, output ba)\n"
            % scipy.__version__)
    for order in range(1, 9):
        for wn in cutoffs:
            b, a = signal.butter(order, wn)
            f.write("butter %d %.17g\n" % (order, wn))
            f.write("b " + " ".join("%.17g" % v for v in b) + "\n")
            f.write("a " + " ".join("%.17g" % v for v in a) + "\n")

# A deterministic test signal: slow sine + fast sine + a step, 200 samples.
n = np.arange(200)
x = 1.5 + np.sin(2 * np.pi * n / 90.0) + 0.3 * np.sin(2 * np.pi * n / 4.3) + (n >= 120) * 0.7
with open(os.path.join(here, "filter_reference.txt"), "w") as f:
    f.write("# scipy %s: sosfilt with zi = sosfilt_zi * x[0], and sosfiltfilt (padtype odd)\n"
            % scipy.__version__)
    f.write("x " + " ".join("%.17g" % v for v in x) + "\n")
    for order, wn in [(1, 0.1), (2, 1.0 / 3.0), (3, 0.05), (4, 0.2), (8, 0.3)]:
        sos = signal.butter(order, wn, output="sos")
        zi = signal.sosfilt_zi(sos) * x[0]
        y, _ = signal.sosfilt(sos, x, zi=zi)
        yy = signal.sosfiltfilt(sos, x)
        f.write("design %d %.17g\n" % (order, wn))
        f.write("causal " + " ".join("%.17g" % v for v in y) + "\n")
        f.write("zero_phase " + " ".join("%.17g" % v for v in yy) + "\n")
