"""Background images from Debian packages (licences: BACKGROUNDS.md beside this file), and
the split of them into a training pool and a held-out pool (the generalisation set's).

Each background has a stable name `package:short-name`. A background is HELD OUT (never
used for training or validation) when its name is in HELD_OUT below: about a fifth of each
package's images, chosen by hand to keep photos and textures on both sides.
"""
import glob
import os
import struct

import cv2
import numpy as np

SKIMAGE_DATA = "/usr/lib/python3/dist-packages/skimage/data"
# scikit-image's sample images that are photographs or textures (not test fixtures)
SKIMAGE_FILES = ["astronaut.png", "brick.png", "camera.png", "cell.png", "chelsea.png", "clock_motion.png",
                 "coffee.png", "coins.png", "color.png", "grass.png", "gravel.png", "hubble_deep_field.jpg",
                 "ihc.png", "moon.png", "motorcycle_left.png", "motorcycle_right.png", "page.png", "retina.jpg",
                 "rocket.jpg", "text.png", "microaneurysms.png", "horse.png", "logo.png"]

HELD_OUT = {
    "python3-skimage:coffee", "python3-skimage:gravel", "python3-skimage:motorcycle_right",
    "python3-skimage:page", "python3-skimage:retina",
    "mate-backgrounds:nature/GreenMeadow", "mate-backgrounds:nature/Storm", "mate-backgrounds:abstract/Silk",
    "mate-backgrounds:desktop/Stripes",
    "plasma-workspace-wallpapers:ColorfulCups", "plasma-workspace-wallpapers:Path",
    "plasma-workspace-wallpapers:Autumn", "plasma-workspace-wallpapers:Kite",
    "plasma-workspace-wallpapers:Opal",
    "gnome-backgrounds:wood-d", "gnome-backgrounds:pixels-l", "gnome-backgrounds:truchet-d",
    "gimp-data:Stone/granite1", "gimp-data:Wood/wood2", "gimp-data:Fabric/burlap", "gimp-data:Paper/paper",
    "gimp-data:Legacy/bluegrid", "gimp-data:Sky/sky", "gimp-data:Food/java",
    "desktop-base:joy-theme", "desktop-base:spacefun-theme",
}

MAX_SIDE = 1280  # backgrounds are kept in RAM at most this large


def read_gimp_pattern(path):
    """A GIMP .pat file -> BGR uint8 image (header: size, version, w, h, bytes per pixel,
    'GPAT', name; then the pixels)."""
    with open(path, "rb") as f:
        data = f.read()
    hsize, version, w, h, bpp = struct.unpack(">5I", data[:20])
    if data[20:24] != b"GPAT":
        raise ValueError(f"{path}: not a GIMP pattern")
    px = np.frombuffer(data[hsize:hsize + w * h * bpp], np.uint8).reshape(h, w, bpp)
    if bpp == 1:
        return cv2.cvtColor(px, cv2.COLOR_GRAY2BGR)
    if bpp == 2:
        return cv2.cvtColor(px[..., 0], cv2.COLOR_GRAY2BGR)
    if bpp == 4:
        px = px[..., :3]
    return cv2.cvtColor(np.ascontiguousarray(px), cv2.COLOR_RGB2BGR)


def _largest_raster(folder):
    files = [p for p in glob.glob(os.path.join(folder, "**", "*"), recursive=True)
             if p.lower().endswith((".jpg", ".jpeg", ".png", ".webp")) and "screenshot" not in os.path.basename(p)]
    if not files:
        return None

    def pixels(p):
        base = os.path.splitext(os.path.basename(p))[0]
        try:
            w, h = (int(v) for v in base.split("x"))
            return w * h
        except ValueError:
            return os.path.getsize(p)
    return max(files, key=pixels)


def list_backgrounds():
    """[(name, path, kind)] for every background found on this machine; kind is 'photo'
    or 'pattern' (tiled)."""
    out = []
    for f in SKIMAGE_FILES:
        p = os.path.join(SKIMAGE_DATA, f)
        if os.path.exists(p):
            out.append(("python3-skimage:" + os.path.splitext(f)[0], p, "photo"))
    for sub in ("abstract", "desktop", "nature"):
        for p in sorted(glob.glob(f"/usr/share/backgrounds/mate/{sub}/*")):
            base = os.path.splitext(os.path.basename(p))[0]
            if "_" in base and base.split("_")[-1][0].isdigit():
                continue  # the same picture at another resolution
            out.append((f"mate-backgrounds:{sub}/{base}", p, "photo"))
    for d in sorted(glob.glob("/usr/share/wallpapers/*/")):
        name = os.path.basename(os.path.dirname(d))
        if os.path.islink(d.rstrip("/")):
            continue
        p = _largest_raster(d)
        if p and "/usr/share/desktop-base" not in os.path.realpath(p):
            out.append(("plasma-workspace-wallpapers:" + name, p, "photo"))
    for p in sorted(glob.glob("/usr/share/backgrounds/gnome/*.webp")):
        out.append(("gnome-backgrounds:" + os.path.splitext(os.path.basename(p))[0], p, "photo"))
    for p in sorted(glob.glob("/usr/share/gimp/2.0/patterns/*/*.pat")):
        rel = os.path.relpath(p, "/usr/share/gimp/2.0/patterns")
        out.append(("gimp-data:" + os.path.splitext(rel)[0], p, "pattern"))
    for d in sorted(glob.glob("/usr/share/desktop-base/*-theme/")):
        name = os.path.basename(os.path.dirname(d))
        if os.path.islink(d.rstrip("/")):
            continue  # active-theme: a link to one of the others
        files = sorted(glob.glob(os.path.join(d, "grub", "grub-16x9.png")))
        if files:
            out.append(("desktop-base:" + name, files[0], "photo"))
    return out


def load_backgrounds(pool, log=print):
    """pool: 'train' (not held out) or 'heldout'. Returns [(name, image, kind)], images
    downscaled to MAX_SIDE."""
    out = []
    for name, path, kind in list_backgrounds():
        if (name in HELD_OUT) != (pool == "heldout"):
            continue
        img = read_gimp_pattern(path) if kind == "pattern" else cv2.imread(path, cv2.IMREAD_COLOR)
        if img is None:
            log(f"skipping unreadable background {path}")
            continue
        s = MAX_SIDE / max(img.shape[:2])
        if s < 1:
            img = cv2.resize(img, None, fx=s, fy=s, interpolation=cv2.INTER_AREA)
        out.append((name, img, kind))
    if not out:
        raise RuntimeError(f"no {pool} backgrounds found: install the packages in BACKGROUNDS.md")
    return out


if __name__ == "__main__":
    bgs = list_backgrounds()
    for name, path, kind in bgs:
        print(f"{'HELD-OUT' if name in HELD_OUT else 'train   '} {kind:7s} {name:55s} {path}")
    names = {n for n, _, _ in bgs}
    print(f"{len(bgs)} backgrounds, {len(names & HELD_OUT)} held out; held-out names not found: "
          f"{sorted(HELD_OUT - names)}")
