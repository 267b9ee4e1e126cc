#!/bin/sh
# Targets of `verify --robots any` (planner/AnyRobotsSearch.h, docs/robots-any.md): 1A, 1C and 2
# on every valid library design of at most MAX_CELLS cells (default 12), then the extra designs
# given in EXTRA (default: the 5 x 5 squares, 20-cell designs and the 7 x 7 squares), each with a
# per-run time limit. Prints one row per run (verdict, seconds, peak resident MB, the
# abstraction's counts) and the load before each run: the machine is shared.
#
#   bench/robots_any_targets.sh BINARY
#
# Environment: TIME_LIMIT seconds per run (default 600), MAX_MEMORY (default: cairn's default
# cap), ALGORITHMS (default "1A 1C 2"), MAX_CELLS (default 12), EXTRA (designs, relative to the
# source root), COLLISIONS (share, the default, or wait).
set -u
bin=$1
root=$(cd "$(dirname "$0")/.." && pwd)
limit=${TIME_LIMIT:-600}
memory=${MAX_MEMORY:-}
collisions=${COLLISIONS:-share}
algorithms=${ALGORITHMS:-1A 1C 2}
maxCells=${MAX_CELLS:-12}
extra=${EXTRA:-shapes/paper/square-05.shape shapes/squares-centre/square-05.shape
shapes/paper/fig5-row-gap.shape shapes/adversarial/room-door-2-wide.shape
shapes/adversarial/frame-door-2-wide.shape shapes/adversarial/staircase-v-flat.shape
shapes/paper/square-07.shape shapes/squares-centre/square-07.shape}

. "$(dirname "$0")/design_cells.sh"

# sh has no local variables: run's own are prefixed, so that the callers' loop variables survive.
run() {
  run_f=$1
  run_a=$2
  run_cells=$3
  "$bin" validate "$run_f" --algorithm "$run_a" >/dev/null 2>&1 || return 0
  run_load=$(cut -d' ' -f1 /proc/loadavg)
  run_mem=
  [ -n "$memory" ] && run_mem="--max-memory $memory"
  run_out=$(nice /usr/bin/time -f '%M' "$bin" verify "$run_f" --robots any --algorithm "$run_a" \
    --collisions "$collisions" --time-limit "$limit" $run_mem --json 2>"$tmp")
  run_kb=$(tail -1 "$tmp")
  printf '%s' "$run_out" | python3 -c 'import json,sys
d = json.load(sys.stdin); a = d["any_robots"] or {}
print("%-44s %5s %3s %-14s %8.2f %7.1f %9s %10s %5s %s" % (sys.argv[1], sys.argv[2], sys.argv[3],
  d["verdict"] + ("" if d["limit"] is None else "/" + d["limit"]), d["elapsed_seconds"],
  int(sys.argv[4]) / 1024.0, a.get("shared_states", "-"), a.get("local_states", "-"),
  sys.argv[5], d.get("robots_in_counterexample") or ""))' "${run_f#$root/}" "$run_cells" "$run_a" \
    "$run_kb" "$run_load"
}

tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
echo "time limit: $limit s; memory limit: ${memory:-default}; collisions: $collisions; $(nproc) cores"
printf '%-44s %5s %3s %-14s %8s %7s %9s %10s %5s %s\n' design cells alg verdict seconds MB \
  shared abstract load K
for f in "$root"/shapes/paper/*.shape "$root"/shapes/squares-centre/*.shape \
  "$root"/shapes/adversarial/*.shape "$root"/shapes/default.shape; do
  cells=$(cellsOf "$f")
  [ "$cells" -gt 0 ] && [ "$cells" -le "$maxCells" ] || continue
  for a in $algorithms; do run "$f" "$a" "$cells"; done
done
for f in $extra; do
  cells=$(cellsOf "$root/$f")
  [ "$cells" -gt 0 ] || continue
  for a in $algorithms; do run "$root/$f" "$a" "$cells"; done
done
