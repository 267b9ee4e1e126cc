#!/usr/bin/env bash
# Runs every libFuzzer target of a CAIRN_FUZZ=ON build for SECONDS each (side by side, below), from
# its seed corpus copied to a scratch folder (the tree stays clean), and prints one summary line
# per target.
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
[ ${#targets[@]} -gt 0 ] || targets=(shape replay robot certificate checkpoint)

# Input sizes: the largest seed of each kind fits, and the validator's cost per input stays small
# (a shape of 1 KiB has at most about 1000 bounding-box sites).
declare -A max_len=([shape]=1024 [replay]=512 [robot]=512 [certificate]=8192 [checkpoint]=65536)
# A single input slower than this (sanitizers included) is reported as a hang.
timeout_s=${CAIRN_FUZZ_TIMEOUT:-10}

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# Fuzzes target $1 and writes its summary (and, on a finding, the log's tail) to its folder;
# the exit status says whether it found anything.
fuzz_one() {
  local t=$1
  local bin="$build/fuzz/fuzz_$t"
  local out="$scratch/$t/summary"
  mkdir -p "$scratch/$t"
  [ -x "$bin" ] || { echo "[fuzz] $t: FAILED: $bin is not built" >"$out"; return 1; }
  local corpus="$scratch/$t/corpus" artifacts="$scratch/$t/artifacts"
  mkdir -p "$corpus" "$artifacts"
  if [ "$t" = shape ]; then
    # Flattened: the names stay unique through their folder.
    while IFS= read -r f; do
      cp "$f" "$corpus/$(echo "${f#"$root"/shapes/}" | tr / _)"
    done < <(find "$root/shapes" -name '*.shape')
  fi
  local d
  for d in "$here/corpus/$t" "$here/regressions/$t"; do
    [ -d "$d" ] && cp "$d"/* "$corpus"/ 2>/dev/null || true
  done
  local seeds log="$scratch/$t/log" code=0
  seeds=$(find "$corpus" -type f | wc -l)
  # -rss_limit_mb: a finding too, not a machine brought to its knees.
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} \
  UBSAN_OPTIONS=print_stacktrace=1 \
    "$bin" "$corpus" -dict="$here/$t.dict" -max_total_time="$seconds" -max_len="${max_len[$t]}" \
    -timeout="$timeout_s" -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" >"$log" 2>&1 || code=$?
  local runs rate size
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  size=$(find "$corpus" -type f | wc -l)
  if [ "$code" -eq 0 ] && [ -z "$(ls -A "$artifacts")" ]; then
    echo "[fuzz] $t: ok: ${seconds} s, ${runs:-?} inputs (${rate:-?}/s), corpus $seeds -> $size files, no finding" >"$out"
    return 0
  fi
  mkdir -p "$build/fuzz-findings/$t"
  cp "$artifacts"/* "$build/fuzz-findings/$t"/ 2>/dev/null || true
  {
    grep -m1 -E 'ERROR|SUMMARY|terminate|what\(\)' "$log" | sed 's/^/  /' || true
    tail -n 40 "$log" | sed 's/^/  | /'
    echo "[fuzz] $t: FAILED (exit $code) after ${runs:-?} inputs: finding(s) saved in $build/fuzz-findings/$t/"
  } >"$out"
  return 1
}

# The targets run side by side, CAIRN_FUZZ_JOBS at a time (default: all of them), each for
# SECONDS of wall time: on CI's two cores three targets at once take a third of the time one
# after another would, each with two thirds of a core. Summaries are printed in target order.
jobs=${CAIRN_FUZZ_JOBS:-${#targets[@]}}
failed=0
pids=()
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  fuzz_one "$t" &
  pids+=($!)
done
for i in "${!targets[@]}"; do
  wait "${pids[$i]}" || failed=1
  cat "$scratch/${targets[$i]}/summary"
done
exit "$failed"
