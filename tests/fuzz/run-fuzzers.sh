#!/usr/bin/env bash
# Runs every libFuzzer target of a CAIRN_FUZZ=ON build for SECONDS each, from its seed corpus
# copied to a scratch folder (the tree stays clean), and prints one summary line per target.
# Exit 0 when no target found anything, 1 otherwise; the inputs that failed are kept in
# BUILD_DIR/fuzz-findings/<target>/ (add them to regressions/<target>/ once fixed).
#
#   tests/fuzz/run-fuzzers.sh BUILD_DIR [SECONDS] [TARGET...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: run-fuzzers.sh BUILD_DIR [SECONDS] [TARGET...]}" && pwd)
seconds=${2:-60}
shift $(( $# >= 2 ? 2 : 1 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(shape replay robot)

# Input sizes: the largest seed of each kind fits, and the validator's cost per input stays small
# (a shape of 1 KiB has at most about 1000 bounding-box sites).
declare -A max_len=([shape]=1024 [replay]=512 [robot]=512)
# A single input slower than this (sanitizers included) is reported as a hang.
timeout_s=${CAIRN_FUZZ_TIMEOUT:-10}

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
failed=0
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "[fuzz] $t: FAILED: $bin is not built"; failed=1; continue; }
  corpus="$scratch/$t/corpus"
  artifacts="$scratch/$t/artifacts"
  mkdir -p "$corpus" "$artifacts"
  if [ "$t" = shape ]; then
    # Flattened: the names stay unique through their folder.
    while IFS= read -r f; do
      cp "$f" "$corpus/$(echo "${f#"$root"/shapes/}" | tr / _)"
    done < <(find "$root/shapes" -name '*.shape')
  fi
  for d in "$here/corpus/$t" "$here/regressions/$t"; do
    [ -d "$d" ] && cp "$d"/* "$corpus"/ 2>/dev/null || true
  done
  seeds=$(find "$corpus" -type f | wc -l)
  log="$scratch/$t/log"
  code=0
  # -rss_limit_mb: a finding too, not a machine brought to its knees.
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} \
  UBSAN_OPTIONS=print_stacktrace=1 \
    "$bin" "$corpus" -dict="$here/$t.dict" -max_total_time="$seconds" -max_len="${max_len[$t]}" \
    -timeout="$timeout_s" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" >"$log" 2>&1 || code=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  size=$(find "$corpus" -type f | wc -l)
  if [ "$code" -eq 0 ] && [ -z "$(ls -A "$artifacts")" ]; then
    echo "[fuzz] $t: ok: ${seconds} s, ${runs:-?} inputs (${rate:-?}/s), corpus $seeds -> $size files, no finding"
  else
    failed=1
    mkdir -p "$build/fuzz-findings/$t"
    cp "$artifacts"/* "$build/fuzz-findings/$t"/ 2>/dev/null || true
    grep -m1 -E 'ERROR|SUMMARY|terminate|what\(\)' "$log" | sed 's/^/  /' || true
    tail -n 40 "$log" | sed 's/^/  | /'
    echo "[fuzz] $t: FAILED (exit $code) after ${runs:-?} inputs: finding(s) saved in $build/fuzz-findings/$t/"
  fi
done
exit "$failed"
