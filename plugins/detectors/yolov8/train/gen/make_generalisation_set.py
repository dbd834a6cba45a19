#!/usr/bin/python3
"""Builds the frozen generalisation test set (issue 14, benchmark b): images no training image
comes from. It differs from the training data in
  - backgrounds: only the held-out pool (backgrounds.HELD_OUT, never used for train or val),
  - seeds: SPLIT_SEEDS['generalisation'] (3,000,000 + k; training uses 1,000,000 + k, val 2,000,000 + k),
  - settings: PROFILES['generalisation'] (640x360 frames, other focal range, family mix, marker
    sizes 10-300 px, blur / noise / JPEG ranges; tilt still up to 70 deg, rotation 0-360).
Written once into plugins/detectors/yolov8/bench/generalisation/ and committed; the script
refuses to overwrite it (--force to rebuild, which changes the benchmark) and `--verify`
checks the stored files against SHA256SUMS.

    /usr/bin/python3 make_generalisation_set.py            # build (once)
    /usr/bin/python3 make_generalisation_set.py --verify   # the committed set is intact

Layout (a YOLO pose data root, split `test`):
    images/test/gen_NNNNNNN.jpg, labels/test/gen_NNNNNNN.txt   YOLO pose labels (class = family)
    markers.csv      ground truth per marker, for a C++ benchmark: image, family, class, id,
                     x1 y1 .. x4 y4 (TL TR BR BL, OpenCV pixels), side_px, tilt_deg, rot_deg,
                     occluded, motion_px, defocus_px, noise, jpeg_q, grey, background
    data.yaml, SHA256SUMS
"""
import argparse
import hashlib
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import generate as G  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_OUT = os.path.normpath(os.path.join(HERE, "..", "..", "bench", "generalisation"))


def sha256sums(root):
    lines = []
    for d, _, files in sorted(os.walk(root)):
        for f in sorted(files):
            p = os.path.join(d, f)
            rel = os.path.relpath(p, root)
            if rel in ("SHA256SUMS", "README.md"):
                continue
            with open(p, "rb") as fh:
                lines.append(f"{hashlib.sha256(fh.read()).hexdigest()}  {rel}")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=DEFAULT_OUT)
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--force", action="store_true", help="rebuild an existing set (changes the benchmark)")
    ap.add_argument("--verify", action="store_true", help="check the stored set against SHA256SUMS")
    a = ap.parse_args()
    sums = os.path.join(a.out, "SHA256SUMS")
    if a.verify:
        with open(sums) as f:
            ok = f.read() == sha256sums(a.out)
        print("generalisation set intact" if ok else "generalisation set CHANGED (or files missing)")
        return 0 if ok else 1
    if os.path.exists(sums) and not a.force:
        print(f"{a.out} exists and is frozen; --force rebuilds it")
        return 1
    tmp = a.out + ".tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    G.generate(tmp, "generalisation", 0, a.count, "generalisation", "heldout")
    # rename the split folders to `test` and the CSV to markers.csv
    for sub in ("images", "labels"):
        os.rename(os.path.join(tmp, sub, "generalisation"), os.path.join(tmp, sub, "test"))
    for f in os.listdir(os.path.join(tmp, "images", "test")):
        os.rename(os.path.join(tmp, "images", "test", f),
                  os.path.join(tmp, "images", "test", f.replace("generalisation_", "gen_")))
    for f in os.listdir(os.path.join(tmp, "labels", "test")):
        os.rename(os.path.join(tmp, "labels", "test", f),
                  os.path.join(tmp, "labels", "test", f.replace("generalisation_", "gen_")))
    with open(os.path.join(tmp, "markers_generalisation.csv")) as f:
        text = f.read().replace("generalisation_", "gen_")
    os.remove(os.path.join(tmp, "markers_generalisation.csv"))
    with open(os.path.join(tmp, "markers.csv"), "w") as f:
        f.write(text)
    readme = os.path.join(a.out, "README.md")
    keep_readme = open(readme).read() if os.path.exists(readme) else None
    shutil.rmtree(a.out, ignore_errors=True)
    os.replace(tmp, a.out)
    if keep_readme:
        with open(readme, "w") as f:
            f.write(keep_readme)
    with open(sums, "w") as f:
        f.write(sha256sums(a.out))
    print(f"wrote {a.count} images to {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
