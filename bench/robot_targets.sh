#!/bin/sh
# Robot-level verification targets: `verify --robots 3` for 1A, 1B, 1C and 2 on every valid
# library design of at most 12 cells and `--robots 4` on those of at most 9 cells, each with a
# per-run time limit, robot symmetry asked for (--symmetry: applied where the robots are
# interchangeable) and both threads. Prints one row per run and a verdict table per robot count:
# a run "finishes" when its verdict is correct or counterexample (not incomplete).
#
#   bench/robot_targets.sh BINARY [DESIGN...]
#
# Without designs, every library design (shapes/) that `validate` accepts. Environment:
#   TIME_LIMIT   seconds per run (default 120)
#   MAX_MEMORY   --max-memory per run (default 4G)
#   ROBOTS       the robot counts to run (default "3 4")
#   ALGORITHMS   default "1A 1B 1C 2"
#   TIES         --ties: lowest-id (default) or first (robot symmetry then applies to 1B and 2)
#   ABSTRACT_MEMORY  yes: 1B runs with --abstract-memory (planner/MemoryAbstraction.h; default no)
# Runs are niced: the machine is shared. A design is run for an algorithm only when
# `validate --algorithm` accepts it (1A needs an outward marker edge).
set -u
bin=$1
shift
root=$(cd "$(dirname "$0")/.." && pwd)
limit=${TIME_LIMIT:-120}
memory=${MAX_MEMORY:-4G}
robotCounts=${ROBOTS:-3 4}
algorithms=${ALGORITHMS:-1A 1B 1C 2}
ties=${TIES:-lowest-id}
abstractMemory=${ABSTRACT_MEMORY:-no}
if [ $# -eq 0 ]; then
  set -- "$root"/shapes/paper/*.shape "$root"/shapes/squares-centre/*.shape \
    "$root"/shapes/adversarial/*.shape "$root"/shapes/default.shape
fi
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT

. "$(dirname "$0")/design_cells.sh"

echo "ties: $ties; time limit: $limit s; memory limit: $memory; 1B memory abstracted: $abstractMemory"
printf '%-40s %5s %4s %6s %-14s %12s %12s %8s %7s %6s\n' design cells alg robots verdict states \
  stored seconds B/state MB
for f in "$@"; do
  cells=$(cellsOf "$f")
  [ "$cells" -gt 0 ] || continue
  for k in $robotCounts; do
    max=12
    [ "$k" -ge 4 ] && max=9
    [ "$cells" -le $max ] || continue
    for a in $algorithms; do
      "$bin" validate "$f" --algorithm "$a" >/dev/null 2>&1 || continue
      abstract=
      [ "$abstractMemory" = yes ] && [ "$a" = 1B ] && abstract=--abstract-memory
      out=$(nice /usr/bin/time -f '%M' "$bin" verify "$f" --robots "$k" --algorithm "$a" --symmetry \
        --ties "$ties" --time-limit "$limit" --max-memory "$memory" $abstract --json \
        2>/tmp/robot_targets.$$.err)
      rss=$(tail -n 1 /tmp/robot_targets.$$.err)
      row=$(printf '%s' "$out" | python3 -c 'import json,sys
d = json.load(sys.stdin)
v = d["verdict"] + ("" if d["limit"] is None else " (" + d["limit"] + ")")
s = d["robot_symmetry"] or {}
stored = s.get("states_stored", d["states"]) if s.get("applied") else d["states"]
print(v.replace(" ", "_"), d["states"], stored, "%.1f" % d["elapsed_seconds"], d["stored_state_bytes"])' 2>/dev/null)
      [ -n "$row" ] || row="error - - - -"
      set -- $row
      printf '%-40s %5s %4s %6s %-14s %12s %12s %8s %7s %6s\n' "${f#$root/}" "$cells" "$a" "$k" \
        "$1" "$2" "$3" "$4" "$5" $((rss / 1024))
      echo "$k $a $1" >>"$rows"
    done
  done
done
rm -f /tmp/robot_targets.$$.err

echo
echo "verdict table (finished / runs; a run finishes with correct or counterexample):"
printf '%-8s' robots
for a in $algorithms; do printf ' %-10s' "$a"; done
echo
for k in $robotCounts; do
  printf '%-8s' "$k"
  for a in $algorithms; do
    runs=$(awk -v k="$k" -v a="$a" '$1 == k && $2 == a' "$rows" | wc -l)
    done=$(awk -v k="$k" -v a="$a" '$1 == k && $2 == a && ($3 == "correct" || $3 == "counterexample")' "$rows" | wc -l)
    printf ' %-10s' "$done/$runs"
  done
  echo
done
