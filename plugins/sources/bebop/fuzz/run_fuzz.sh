#!/bin/bash
# Runs the five protocol libFuzzer targets, built in the sanitizer tree (ASan + UBSan, see
# plugins/sources/bebop/CMakeLists.txt), for SECONDS each from the seed corpus (docs/bebop.md
# records a >= 10 min run of each).
# usage: run_fuzz.sh SECONDS OUT_DIR BIN_DIR [TIMEOUT_S]
set -eu
secs=$1; out=$2; bin=$3; timeout=${4:-5}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
status=0
for t in arnetworkal discovery rtp arstream1 rtcp; do
  mkdir -p "$out/corpus_$t"
  # -rss_limit_mb and -timeout: unbounded memory or a hang counts as a failure.
  if ! "$bin/fuzz_$t" -artifact_prefix="$out/$t-" -max_total_time="$secs" -rss_limit_mb=512 -timeout="$timeout" -max_len=8192 -print_final_stats=1 \
      "$out/corpus_$t" "$here/corpus/$t" > "$out/fuzz_$t.log" 2>&1; then
    echo "fuzz_$t: FAILED (see $out/fuzz_$t.log)"; tail -40 "$out/fuzz_$t.log"; status=1
  else
    echo "fuzz_$t: ok, $(grep -oE '#[0-9]+' "$out/fuzz_$t.log" | tail -1 | tr -d '#') runs in ${secs} s, $(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$out/fuzz_$t.log" | tail -1), corpus $(ls "$out/corpus_$t" | wc -l) files"
  fi
done
exit $status
