#!/usr/bin/env python3
"""Keeps the parameter tables of the plugin READMEs equal to the plugins' schemas.

Each plugin README (plugins/<kind>/<name>/README.md) holds, for every plugin its library
declares, a block

    <!-- params:begin NAME -->
    ...the output of `yolotag-run --describe NAME --markdown`...
    <!-- params:end -->

  cli/plugin_readmes.py --runner build/bin/yolotag-run           rewrite the blocks
  cli/plugin_readmes.py --runner build/bin/yolotag-run --check   exit 1 naming each stale
                                                                 or missing block (CTest)
Every plugin the runner finds must have exactly one block, in some README under plugins/.
"""
import argparse
import os
import re
import subprocess
import sys

BLOCK = re.compile(r"(<!-- params:begin ([a-z][a-z0-9_]*) -->\n)(.*?)(<!-- params:end -->)", re.S)


def plugins(runner):
    out = subprocess.run([runner, "--list-plugins"], check=True, capture_output=True, text=True).stdout
    names = []
    for line in out.splitlines()[1:]:
        fields = line.split()
        if len(fields) >= 4 and not line.endswith("(shadowed)") and fields[0] in (
                "source", "detector", "solver", "filter", "sink"):
            names.append(fields[1])
    return names


def table(runner, name):
    return subprocess.run([runner, "--describe", name, "--markdown"], check=True, capture_output=True,
                          text=True).stdout


def readmes(root):
    base = os.path.join(root, "plugins")
    for kind in sorted(os.listdir(base)):
        if kind == "shared" or not os.path.isdir(os.path.join(base, kind)):
            continue
        for name in sorted(os.listdir(os.path.join(base, kind))):
            path = os.path.join(base, kind, name, "README.md")
            if os.path.isfile(path):
                yield path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runner", required=True, help="the yolotag-run to ask for the schemas")
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    ap.add_argument("--check", action="store_true", help="change nothing; exit 1 when a table is not current")
    args = ap.parse_args()

    known = plugins(args.runner)
    seen = {}
    problems = []
    for path in readmes(args.root):
        rel = os.path.relpath(path, args.root)
        text = open(path).read()

        def replace(m):
            name = m.group(2)
            if name in seen:
                problems.append(f"{rel}: a second params block for '{name}' (first in {seen[name]})")
                return m.group(0)
            seen[name] = rel
            if name not in known:
                # Not built here (the ROS plugins without ROS): its table cannot be checked.
                print(f"{rel}: '{name}' is not a plugin this build has; its table is not checked", file=sys.stderr)
                return m.group(0)
            want = table(args.runner, name)
            if m.group(3) != want:
                problems.append(f"{rel}: the parameter table of '{name}' is not current")
            return m.group(1) + want + m.group(4)

        new = BLOCK.sub(replace, text)
        if not args.check and new != text:
            with open(path, "w") as f:
                f.write(new)
    for name in known:
        if name not in seen:
            problems.append(f"plugin '{name}' has no <!-- params:begin {name} --> block in its README")
    if args.check:
        for p in problems:
            print(p, file=sys.stderr)
        if problems:
            print("regenerate with: cli/plugin_readmes.py --runner build/bin/yolotag-run", file=sys.stderr)
            return 1
        print(f"{len(seen)} parameter tables current")
        return 0
    stale = [p for p in problems if "not current" not in p]
    for p in stale:
        print(p, file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
