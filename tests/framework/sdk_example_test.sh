#!/usr/bin/env bash
# Installs the SDK from this build into a private prefix, builds docs/examples/jsonl_sink
# against it as an out-of-tree project, runs the example's own test, and runs the plugin
# through the installed yolotag-run on a generated H.264 video.
set -euo pipefail
build_dir=$1
source_dir=$2
# The build's compiler and sanitizer flags (a sanitizer tree's SDK needs its runtime linked in).
cxx=${3:-c++}
san_flags=${4:-}
work=$build_dir/tests/sdk_example
rm -rf "$work"
mkdir -p "$work"

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/lib/cmake/yolotag/yolotagConfig.cmake"
test -f "$work/prefix/include/yolotag/plugin.hpp"
test -x "$work/prefix/bin/yolotag-run"
ls "$work/prefix/lib/yolotag/plugins/yolotag_sink_csv.so" > /dev/null

cmake -S "$source_dir/docs/examples/jsonl_sink" -B "$work/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_CXX_FLAGS="$san_flags" -DCMAKE_EXE_LINKER_FLAGS="$san_flags" -DCMAKE_MODULE_LINKER_FLAGS="$san_flags" \
  > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
(cd "$work/build" && ctest --output-on-failure > "$work/ctest.log") || { cat "$work/ctest.log"; exit 1; }

ffmpeg -loglevel error -f lavfi -i testsrc=size=320x240:rate=30 -t 1 -c:v libx264 -pix_fmt yuv420p "$work/clip.mp4"
cat > "$work/pipeline.yaml" <<YAML
source: {plugin: camera, path: clip.mp4}
sinks:
  - {plugin: jsonl, path: out/frames.jsonl}
  - {plugin: csv, path: out/frames.csv}
YAML
mkdir -p "$work/out"
# The installed tool finds the installed plugins by itself; the example comes from --plugin-path.
"$work/prefix/bin/yolotag-run" "$work/pipeline.yaml" --plugin-path "$work/build/plugins" --quiet
lines=$(wc -l < "$work/out/frames.jsonl")
if [ "$lines" -ne 30 ]; then
  echo "expected 30 JSON lines from a 1 s 30 FPS clip, got $lines"
  exit 1
fi
"$work/prefix/bin/yolotag-run" --list-plugins --plugin-path "$work/build/plugins" | grep -q "jsonl"
echo "out-of-tree example: built, tested and run through the installed SDK"
