#!/usr/bin/python3
"""How many markers of the frozen generalisation set (bench/generalisation) a sampling read of this
project could report with the right id: a marker counts as readable when libapriltag 3.3
(decimate 1, all four families, 2 corrected bits) finds it with its family and id (box IoU >= 0.5),
or when code_decode.py reads its id through its *true* corners (perfect corners, 2 bit errors; or,
the second figure, by soft decision within the family's limits, CodeReader::default_soft_limits).
A detector whose ids come from sampling the cells (libapriltag in the region, or the code sampled
through its own corners) cannot beat this fraction; the rest is too small, blurred, occluded or
washed out to read that way. The likelihood read over the whole code book (blurred_read.py,
BlurredCodeReader) reads more of the blurred ones.
By marker side (square root of the quad's area, px).

    /usr/bin/python3 readable_ceiling.py
"""
import os
import sys

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
import apriltag_lib as A  # noqa: E402
import code_decode as D  # noqa: E402
import eval_generalisation as E  # noqa: E402

SIDES = [0, 20, 40, 80, 1e9]


def main():
    images, by = E.load_gt()
    det = A.Detector(A.FAMILIES, decimate=1.0, max_hamming=2)
    n = n_lib = n_code = n_any = n_soft = n_any_soft = 0
    total, readable, readable_soft = np.zeros(len(SIDES) - 1), np.zeros(len(SIDES) - 1), np.zeros(len(SIDES) - 1)
    for im in images:
        grey = cv2.imread(os.path.join(E.SET, "images", "test", im), cv2.IMREAD_GRAYSCALE)
        found = det.detect(grey)
        for r in by.get(im, []):
            n += 1
            b = int(np.digitize(float(r["side_px"]), SIDES)) - 1
            total[b] += 1
            lib = any(f == r["family"] and i == int(r["id"]) and
                      E.box_iou_matrix(E.boxes_of([c]), E.boxes_of([r["corners"]]))[0, 0] >= 0.5
                      for f, i, _, _, c in found)
            d = D.decode(grey, r["corners"], r["family"])
            code = d["ok"] and d["id"] == int(r["id"])
            soft = code
            if not soft and r["family"] in D.DEFAULT_SOFT_LIMITS:
                s = D.soft_decode(grey, r["corners"], r["family"], *D.DEFAULT_SOFT_LIMITS[r["family"]])
                soft = s["ok"] and s["id"] == int(r["id"])
            n_lib += lib
            n_code += code
            n_any += lib or code
            n_soft += soft
            n_any_soft += lib or soft
            readable[b] += lib or code
            readable_soft[b] += lib or soft
    print(f"{n} markers: libapriltag decimate 1 reads {n_lib / n:.3f}, the code through the true corners "
          f"{n_code / n:.3f}, either {n_any / n:.3f}; the code by soft decision {n_soft / n:.3f}, either {n_any_soft / n:.3f}")
    print("readable by side " + ", ".join(f"{lo:g}-{hi:g} px {k / max(t, 1):.2f} ({int(t)})"
                                         for lo, hi, k, t in zip(SIDES, SIDES[1:], readable, total)).replace("-1e+09", "+"))
    print("with the soft read " + ", ".join(f"{lo:g}-{hi:g} px {k / max(t, 1):.2f} ({int(t)})"
                                         for lo, hi, k, t in zip(SIDES, SIDES[1:], readable_soft, total)).replace("-1e+09", "+"))


if __name__ == "__main__":
    main()
