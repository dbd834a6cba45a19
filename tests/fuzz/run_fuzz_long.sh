#!/bin/bash
# The long fuzz run docs/reliability.md records: each target for SECONDS (default 600), one at a
# time, at the lowest CPU priority, from the sanitizer tree's binaries (.ci/sanitize asan builds
# them), with the CI run's limits (-rss_limit_mb=1024) and a 30 s -timeout (env FUZZ_TIMEOUT; on a loaded machine a
# slow input is not a hang). Prints one markdown table row per target: executions, final coverage
# (libFuzzer's cov and ft), corpus size, peak RSS, the CPU time the target got (at nice 19 on a
# busy machine, far less than the wall time), result. `bebop` runs the five bebop protocol
# targets for SECONDS each.
# usage: run_fuzz_long.sh [SECONDS] [BUILD_DIR] [TARGET...]
#   default targets: pipeline camera_info map trajectory bag onnx
set -u
secs=${1:-600}; build=${2:-build-asan}; shift $(( $# < 2 ? $# : 2 ))
targets=${*:-pipeline camera_info map trajectory bag onnx}
here=$(cd "$(dirname "$0")" && pwd)
out=$build/fuzz_long
mkdir -p "$out"
# Leaks are still found while fuzzing (libFuzzer's -detect_leaks); the whole-heap check at exit
# is skipped: at nice 19 on a busy machine it took longer than the run.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}leak_check_at_exit=0"
row() {  # target log corpus_dir exit_status [cpu_file]
  local execs cov rss cpu=?
  [ -n "${5:-}" ] && [ -f "$5" ] && cpu=$(tail -1 "$5" | awk '{printf "%.1f s", $1 + $2}')
  execs=$(grep -oE 'stat::number_of_executed_units: +[0-9]+' "$2" | tail -1 | grep -oE '[0-9]+$')
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$2" | tail -1)
  rss=$(grep -oE 'stat::peak_rss_mb: +[0-9]+' "$2" | tail -1 | grep -oE '[0-9]+$')
  echo "| \`fuzz_$1\` | ${execs:-?} | ${cov:-?} | $(ls "$3" | wc -l) | ${rss:-?} MB | $cpu | $([ "$4" = 0 ] && echo clean || echo "FINDING: $(ls "$out" | grep -E "^$1-" | head -3 | tr '\n' ' ')") |"
}
echo "| target | executions | coverage | corpus | peak RSS | CPU time | result |"
echo "| --- | --- | --- | --- | --- | --- | --- |"
for t in $targets; do
  if [ "$t" = bebop ]; then
    /usr/bin/time -f "%U %S" -o "$out/bebop.cpu" nice -n 19 bash "$here/../../plugins/sources/bebop/fuzz/run_fuzz.sh" "$secs" "$out/bebop" "$build/bin" 30 > "$out/bebop.txt" 2>&1
    st=$?
    for b in arnetworkal discovery rtp arstream1 rtcp; do row "$b" "$out/bebop/fuzz_$b.log" "$out/bebop/corpus_$b" "$st"; done
    continue
  fi
  FUZZ_NICE=${FUZZ_NICE:-19} FUZZ_TIMEOUT=${FUZZ_TIMEOUT:-30} /usr/bin/time -f "%U %S" -o "$out/$t.cpu" bash "$here/run_fuzz.sh" "$secs" "$out" "$build/bin" "$t" > "$out/$t.txt" 2>&1
  row "$t" "$out/fuzz_$t.log" "$out/corpus_$t" $? "$out/$t.cpu"
done
