#!/bin/sh
# The literal alg2 (or RULES) on every valid library design of 100-400 cells and on every design
# of shapes/real-size/: `verify --rules RULES --json --max-memory 3G --time-limit 30`, one at a time
# under nice. Prints one table row a design (verdict, engine, the counterexample's kind and length,
# whether it is shown to be shortest, wall seconds) and the load beside the first and last.
# With SET=rectangles: the long rectangles instead (generated: 200 x 2, 2 x 200, 133 x 3,
# 3 x 133, 100 x 4, 4 x 100, each with the marker in the south-west corner, "end", and in the
# middle of the bottom row or the centre, "mid"; W x H is W wide and H tall).
# Usage: [SET=rectangles] bench/alg2_literal_real_size.sh [build/cairn] [RULES]
bin=${1:-build/cairn}
rules=${2:-alg2}
here=$(dirname "$0")
. "$here/design_cells.sh"
gen=$(mktemp -d)
trap 'rm -rf "$gen"' EXIT
designs() {
  if [ "${SET:-library}" = rectangles ]; then
    python3 - "$gen" <<'PY'
import sys
for w, h in [(200, 2), (2, 200), (133, 3), (3, 133), (100, 4), (4, 100)]:
    for where, m in (("end", (0, 0)), ("mid", (w // 2, h // 2 if h > 2 else 0))):
        rows = ["".join("M" if (x, y) == m else "#" for x in range(w)) for y in range(h - 1, -1, -1)]
        name = "r%dx%d-%s" % (w, h, where)
        open("%s/%s.shape" % (sys.argv[1], name), "w").write("name = %s\n%s\n" % (name, "\n".join(rows)))
PY
    ls "$gen"/*.shape
  else
    find "$here/../shapes" -name '*.shape' ! -path '*invalid-input*' | sort
  fi
}
echo "load before: $(uptime | sed 's/.*load average: //')"
echo "| design | cells | verdict | engine | counterexample | shortest | wall s |"
echo "|---|---|---|---|---|---|---|"
for f in $(designs); do
  n=$(cellsOf "$f")
  case "$f" in
    */real-size/*|"$gen"/*) ;;
    *) { [ "$n" -ge 100 ] && [ "$n" -le 400 ]; } || continue ;;
  esac
  [ "$n" -gt 0 ] || continue
  start=$(date +%s.%N)
  out=$(nice "$bin" verify "$f" --rules "$rules" --json --max-memory 3G --time-limit 30 2>/dev/null)
  end=$(date +%s.%N)
  printf '%s' "$out" | python3 -c '
import json, sys
name, n, secs = sys.argv[1], sys.argv[2], float(sys.argv[4]) - float(sys.argv[3])
try:
  d = json.load(sys.stdin)
except Exception:
  print("| %s | %s | no answer | | | | %.2f |" % (name, n, secs)); sys.exit()
cx = d.get("counterexample")
verdict = d["verdict"] + (" (" + d["limit"] + ")" if d.get("limit") else "")
what = "%s, %d steps" % (cx["kind"], len(cx["trace"])) if cx else ""
shortest = ("no" if cx.get("shortest") is False else "yes") if cx else ""
print("| %s | %s | %s | %s | %s | %s | %.2f |" % (name, n, verdict, d.get("engine", ""), what, shortest, secs))
' "$(echo "${f#"$here/../shapes/"}" | sed "s|^$gen/||")" "$n" "$start" "$end"
done
echo "load after: $(uptime | sed 's/.*load average: //')"
