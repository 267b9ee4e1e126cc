#!/bin/sh
# `verify --engine auto` as a portfolio, measured side by side with the single engines:
#   bench/auto_portfolio.sh BINARY [ROUNDS]
# 1. the 16 x 16 square with two holes touching at a corner (row: trapped in 10 steps), auto
#    against --engine explicit, back to back, ROUNDS times (default 3);
# 2. shapes/squares-centre/square-20.shape under row, auto against --engine induction.
# Prints one line per run: the load, the command's engine, verdict, counterexample length and
# wall-clock seconds. Every run has --max-memory 3G.
set -eu
bin=${1:?usage: auto_portfolio.sh BINARY [ROUNDS]}
rounds=${2:-3}
here=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
python3 - "$dir/two-holes.shape" <<'PY'
import sys
lines = ["name = square-16-two-holes-at-a-corner"]
for y in range(15, -1, -1):
    lines.append("".join("M" if (x, y) == (7, 7) else "." if (x, y) in ((7, 8), (8, 7)) else "#"
                         for x in range(16)))
open(sys.argv[1], "w").write("\n".join(lines) + "\n")
PY
run() {  # label file rules engine
  load=$(cut -d' ' -f1 /proc/loadavg)
  start=$(date +%s.%N)
  "$bin" verify "$2" --rules "$3" --engine "$4" --json --max-memory 3G >"$dir/out.json" 2>/dev/null || true
  end=$(date +%s.%N)
  python3 - "$dir/out.json" "$1" "$4" "$load" "$start" "$end" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
cx = d["counterexample"]
print("%-12s --engine %-9s load %5s: engine %-9s %-14s %-22s %6.2f s" % (
    sys.argv[2], sys.argv[3], sys.argv[4], d["engine"], d["verdict"],
    "%s, %d steps" % (cx["kind"], len(cx["trace"])) if cx else "",
    float(sys.argv[6]) - float(sys.argv[5])))
PY
}
i=0
while [ "$i" -lt "$rounds" ]; do
  run two-holes "$dir/two-holes.shape" row explicit
  run two-holes "$dir/two-holes.shape" row auto
  i=$((i + 1))
done
i=0
while [ "$i" -lt "$rounds" ]; do
  run square-20 "$here/shapes/squares-centre/square-20.shape" row induction
  run square-20 "$here/shapes/squares-centre/square-20.shape" row auto
  i=$((i + 1))
done
