#!/bin/bash
# Runs libFuzzer targets built in the sanitizer tree (tests/fuzz/CMakeLists.txt) for SECONDS each
# from their seed corpus (the repository's own files, see seed()), and fails if one finds a crash,
# a leak, an input slower than -timeout or memory above -rss_limit_mb.
# usage: run_fuzz.sh SECONDS OUT_DIR BIN_DIR TARGET...
#   env FUZZ_TIMEOUT: -timeout (default 10 s); FUZZ_NICE: run the fuzzer (only) at this niceness
#   e.g. run_fuzz.sh 10 build-asan/fuzz_parsers build-asan/bin pipeline camera_info map trajectory
# Each target's corpus (OUT_DIR/corpus_T) grows from run to run; its log is OUT_DIR/fuzz_T.log and a
# failing input OUT_DIR/crash-* (or leak-, timeout-, oom-). docs/reliability.md records long runs
# (run_fuzz_long.sh).
set -eu
secs=$1; out=$2; bin=$3; shift 3
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
mkdir -p "$out"
# Leaks inside system libraries that are not ours, each with its reason (as .ci/sanitize sets it).
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$repo/.ci/sanitizers/lsan.supp:print_suppressions=0}"

seed() {  # seed corpus of a target from the repository's files
  local t=$1; local d="$out/seed_$t"; rm -rf "$d"; mkdir -p "$d"
  case $t in
    pipeline) cp "$repo"/pipelines/*.yaml "$repo"/pipelines/ab/*.yaml "$repo"/tests/framework/bad_pipelines/*.yaml "$d"/ 2>/dev/null || true ;;
    camera_info) cp "$repo"/pipelines/config/*camera*.yaml "$repo"/tests/framework/bad_pipelines/data/*camera*.yaml "$d"/ 2>/dev/null || true ;;
    map) cp "$repo"/pipelines/config/*map*.yaml "$repo"/tests/framework/bad_pipelines/data/*map*.yaml "$d"/ 2>/dev/null || true ;;
    trajectory) cp "$repo"/cli/eval/tests/data/*.csv "$d"/ 2>/dev/null || true
                printf '0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n' > "$d/two.tum" ;;
    # Small bags written by rosbag's own writer (the bag tests' fixtures): raw, compressed,
    # with ground truth and camera_info.
    bag) "$bin/fuzz_bag_seeds" "$d" ;;
    # onnx: tiny models with their sidecars, tests/fuzz/corpus/onnx (make_onnx_seeds.py); the
    # shipped models are megabytes, too large to mutate quickly.
  esac
  # Inputs the fuzzers once found a finding with, kept as regression seeds.
  if [ -d "$here/corpus/$t" ]; then cp "$here/corpus/$t"/* "$d"/; fi
  echo "$d"
}

# -timeout per target: 10 s, but 30 s for bag: every rosbag::Bag() builds a pluginlib class
# loader, which crawls the ROS package path for manifests (about 1 s of CPU per open, far more on
# a loaded machine; the unchanged seed bag hit 30 s at nice 19 under load 30). A hang still fails.
timeout_of() {
  case $1 in bag) echo "${FUZZ_TIMEOUT:-30}" ;; *) echo "${FUZZ_TIMEOUT:-10}" ;; esac
}

max_len() {
  case $1 in bag) echo 65536 ;; onnx) echo 65536 ;; *) echo 16384 ;; esac
}

status=0
for t in "$@"; do
  mkdir -p "$out/corpus_$t"
  # -rss_limit_mb and -timeout: unbounded memory or a hang counts as a failure (libFuzzer's
  # -malloc_limit_mb defaults to the rss limit: one allocation above it is a failure too).
  if ! ${FUZZ_NICE:+nice -n "$FUZZ_NICE"} "$bin/fuzz_$t" -artifact_prefix="$out/$t-" -max_total_time="$secs" -rss_limit_mb=1024 -timeout="$(timeout_of "$t")" \
      -max_len="$(max_len "$t")" -print_final_stats=1 "$out/corpus_$t" "$(seed "$t")" > "$out/fuzz_$t.log" 2>&1; then
    echo "fuzz_$t: FAILED (see $out/fuzz_$t.log)"; tail -40 "$out/fuzz_$t.log"; status=1
  else
    echo "fuzz_$t: ok, $(grep -oE '#[0-9]+' "$out/fuzz_$t.log" | tail -1 | tr -d '#') runs in ${secs} s, $(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$out/fuzz_$t.log" | tail -1), corpus $(ls "$out/corpus_$t" | wc -l) files"
  fi
done
exit $status
