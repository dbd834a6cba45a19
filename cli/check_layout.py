#!/usr/bin/env python3
"""Checks the plugin tree's shape (docs/architecture.md, "The source tree"):

  * every plugin folder plugins/<kind>/<name>/ has plugin.cpp, CMakeLists.txt and README.md,
    and its CMakeLists.txt calls yolotag_add_plugin once;
  * no file under plugins/ includes another plugin's file or names another plugin's folder
    (in CMake or by a relative path) or links another plugin's core library: shared code
    lives in plugins/shared/<name>/;
  * every shared library plugins/shared/<name>/ has include/yolotag/<name>/ and src/.

  cli/check_layout.py [--root DIR]     exit 1 listing every breach
"""
import argparse
import os
import re
import sys

KINDS = ("sources", "detectors", "solvers", "filters", "sinks")
CODE = (".cpp", ".hpp", ".h", ".txt", ".cmake")


def plugin_folders(root):
    for kind in KINDS:
        base = os.path.join(root, "plugins", kind)
        if os.path.isdir(base):
            for name in sorted(os.listdir(base)):
                if os.path.isdir(os.path.join(base, name)):
                    yield kind, name


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    root = ap.parse_args().root
    problems = []
    folders = list(plugin_folders(root))
    for kind, name in folders:
        d = os.path.join(root, "plugins", kind, name)
        rel = os.path.relpath(d, root)
        for f in ("plugin.cpp", "CMakeLists.txt", "README.md"):
            if not os.path.isfile(os.path.join(d, f)):
                problems.append(f"{rel}: no {f}")
        cm = os.path.join(d, "CMakeLists.txt")
        if os.path.isfile(cm) and len(re.findall(r"^\s*yolotag_add_plugin\(", open(cm).read(), re.M)) != 1:
            problems.append(f"{rel}/CMakeLists.txt: wants exactly one yolotag_add_plugin(...) call")
        others = [f"{k}/{n}" for k, n in folders if (k, n) != (kind, name)]
        for dirpath, _, files in os.walk(d):
            if "/train" in dirpath[len(d):]:  # the Python training code is not part of the C++ tree
                continue
            for f in files:
                if not f.endswith(CODE):
                    continue
                path = os.path.join(dirpath, f)
                text = open(path, errors="replace").read()
                frel = os.path.relpath(path, root)
                for m in re.finditer(r'#include\s+"([^"]+)"', text):
                    inc = m.group(1)
                    target = os.path.normpath(os.path.join(dirpath, inc))
                    if inc.startswith("..") and not target.startswith(d):
                        problems.append(f"{frel}: includes {inc}, outside its plugin folder")
                if f.endswith((".txt", ".cmake")):
                    if re.search(r"\$\{CMAKE_CURRENT_(SOURCE|LIST)_DIR\}/\.\.", text) or re.search(r"[\s(]\.\./", text):
                        problems.append(f"{frel}: reaches outside its plugin folder")
                    for o in others:
                        other = o.split("/")[1]
                        if "plugins/" + o + "/" in text or "../" + other + "/" in text:
                            problems.append(f"{frel}: names another plugin's folder ({o})")
                        if re.search(r"\byolotag_" + other + r"_core\b", text):
                            problems.append(f"{frel}: links another plugin's core library (yolotag_{other}_core)")
    shared = os.path.join(root, "plugins", "shared")
    for name in sorted(os.listdir(shared)) if os.path.isdir(shared) else []:
        d = os.path.join(shared, name)
        if not os.path.isdir(d):
            continue
        for sub in (os.path.join("include", "yolotag", name), "src"):
            if not os.path.isdir(os.path.join(d, sub)):
                problems.append(f"plugins/shared/{name}: no {sub}/")
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        return 1
    print(f"{len(folders)} plugin folders and the shared libraries keep the layout")
    return 0


if __name__ == "__main__":
    sys.exit(main())
