#!/usr/bin/env bash
# bench/induction_real_size.sh [BUILD_DIR] [CASE...]
#
# The induction engine on designs of real size: `cairn verify DESIGN --rules RULES --engine E
# --certificate C` and then `cairn check-certificate DESIGN --rules RULES C`, timed one after
# the other, for each case (default: all). The designs are generated here (squares, a U, a comb,
# a 3-wide spiral corridor), so the script needs nothing outside the repository. One line per
# run: case, rules, engine, verdict, engine seconds, check verdict and seconds, load average.
# Run by hand under `nice`, not by ctest; each run is kept under 4 GB (ulimit -v).
#
# Cases: sq20c sq20k u208 comb300 spiral459 sq40 (alg2-fixed, --engine induction), the same with
# a -auto suffix (the default engine), row-spiral459 row-sq100, and alg1 by induction:
# 1C-spiral459 1A-spiral459 (edge south) 1C-sq40 1C-sq40k 1A-sq40k (edge south; sq40k has the
# marker in the south-west corner), and 1B-X / 1C-X for X in sq20c sq20k u208 comb300 (1B also
# sq40 and spiral459), 1A-sq20k (edge north), 1A-u208 and 1A-comb300 (edge south). The alg1
# cases are not in the default list (the 40 x 40 ones
# take up to 30 minutes each); name them. row-sq60 (a 60 x 60 square, marker in the centre) is
# the `row` case between the 40 x 40 and the 100 x 100 ones, for a loaded machine.
#
# With COMPARE_CAIRN=/path/to/cairn, each certificate is also checked by that binary (an older
# checker, say) right after this one's check, and its time printed beside it ("compare:").

set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
shift $(( $# < 1 ? $# : 1 ))
cases=("$@")
[[ ${#cases[@]} -gt 0 ]] || cases=(sq20c sq20k u208 comb300 spiral459 row-spiral459 row-sq100 sq40
                                   sq20c-auto u208-auto comb300-auto spiral459-auto)
cairn="$build/cairn"
[[ -x "$cairn" ]] || { echo "induction_real_size: $cairn not built" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

python3 - "$tmp" <<'PY'
import sys
out = sys.argv[1]
def write(name, cells, marker, edge=None):
    S = set(cells)
    xs = [c[0] for c in S]; ys = [c[1] for c in S]
    lines = [f"name = {name}"] + ([f"marker-edge = {edge}"] if edge else [])
    for y in range(max(ys), min(ys) - 1, -1):
        row = "".join("M" if (x, y) == marker else "#" if (x, y) in S else "."
                      for x in range(min(xs), max(xs) + 1))
        lines.append(row.rstrip("."))
    open(f"{out}/{name}.shape", "w").write("\n".join(lines) + "\n")
sq = lambda n: [(x, y) for x in range(n) for y in range(n)]
write("sq20c", sq(20), (10, 10))
write("sq20k", sq(20), (0, 19))
write("sq40", sq(40), (20, 20))
write("sq40k", sq(40), (0, 0))
write("sq40k-south", sq(40), (0, 0), "south")
write("sq60", sq(60), (30, 30))
write("sq100", sq(100), (50, 50))
# U: 20 wide, base 4 tall, arms 4 wide and 16 tall above it (208 cells).
write("u208", [(x, y) for x in range(20) for y in range(4)] +
      [(x, y) for x in list(range(4)) + list(range(16, 20)) for y in range(4, 20)], (10, 0))
# Comb: a 20 x 10 base and five teeth 2 wide and 10 deep, 2 apart (300 cells).
write("comb300", [(x, y) for x in range(20) for y in range(10)] +
      [(x, y) for t in range(5) for x in (4 * t, 4 * t + 1) for y in range(10, 20)], (10, 0))
# A square spiral corridor 3 wide with 2 empty between its turns, marker at its centre (459).
def spiral(width=3, gap=2, target=459):
    cells, pts, n = set(), [(0, 0)], width + gap
    dirs = [(1, 0), (0, 1), (-1, 0), (0, -1)]
    lengths = [k * n for k in range(1, 32) for _ in (0, 1)]
    for i, l in enumerate(lengths):
        dx, dy = dirs[i % 4]; px, py = pts[-1]
        pts += [(px + dx * s, py + dy * s) for s in range(1, l + 1)]
    for px, py in pts:
        cells |= {(px + a, py + b) for a in range(width) for b in range(width)}
        if len(cells) >= target: break
    return sorted(cells)
write("spiral459", spiral(), (0, 0))
write("spiral459-south", spiral(), (0, 0), "south")
# Outward marker edges for 1A on the other designs (the U's and the comb's marker is on their
# south row, sq20k's on its north-west corner).
write("sq20k-north", sq(20), (0, 19), "north")
write("u208-south", [(x, y) for x in range(20) for y in range(4)] +
      [(x, y) for x in list(range(4)) + list(range(16, 20)) for y in range(4, 20)], (10, 0), "south")
write("comb300-south", [(x, y) for x in range(20) for y in range(10)] +
      [(x, y) for t in range(5) for x in (4 * t, 4 * t + 1) for y in range(10, 20)], (10, 0),
      "south")
PY

run() {  # case rules engine design [variant]
  local name="$1" rules="$2" engine="$3" design="$tmp/$4.shape" cert="$tmp/$1.cert"
  local variant=()
  [[ -z "${5:-}" ]] || variant=(--variant "$5")
  local engineArgs=()
  [[ "$engine" == auto ]] || engineArgs=(--engine "$engine")
  local load; load="$(cut -d' ' -f1-3 /proc/loadavg)"
  local v c
  v="$( (ulimit -v 4194304; /usr/bin/time -o "$tmp/cpu" -f '%U+%S' "$cairn" verify "$design" --rules "$rules" "${variant[@]}" "${engineArgs[@]}" \
          --certificate "$cert" --json 2>/dev/null) || true)"
  if [[ -s "$cert" ]]; then
    c="$( { /usr/bin/time -f '%e s (cpu %U+%S)' bash -c 'ulimit -v 4194304; "$0" check-certificate \
            "$1" --rules "$2" "${@:4}" "$3" --json >/dev/null; echo "rc=$?" >&2' "$cairn" \
            "$design" "$rules" "$cert" "${variant[@]}"; } 2>&1 | tr '\n' ' ')"
    if [[ -n "${COMPARE_CAIRN:-}" ]]; then
      c+=" compare: $( { /usr/bin/time -f '%e s (cpu %U+%S)' bash -c 'ulimit -v 4194304; "$0" \
            check-certificate "$1" --rules "$2" "${@:4}" "$3" --json >/dev/null; echo "rc=$?" >&2' \
            "$COMPARE_CAIRN" "$design" "$rules" "$cert" "${variant[@]}"; } 2>&1 | tr '\n' ' ')"
    fi
  else
    c="no certificate"
  fi
  python3 - "$name" "$rules" "$engine" "$v" "$c" "$load" "$(tail -1 "$tmp/cpu")" <<'PY'
import json, sys
name, rules, engine, doc, check, load, cpu = sys.argv[1:]
try:
    d = json.loads(doc)
except ValueError:
    d = {}
print(f"{name:16} {rules:10} {engine:9} {d.get('verdict', '?'):11} engine={d.get('engine')} "
      f"{d.get('elapsed_seconds', '?')} s (cpu {cpu})  limit={d.get('limit')}  check: {check.strip()}  load {load}")
PY
}

for c in "${cases[@]}"; do
  case "$c" in
    row-spiral459) run "$c" row induction spiral459 ;;
    row-sq60) run "$c" row induction sq60 ;;
    row-sq100) run "$c" row induction sq100 ;;
    1C-spiral459) run "$c" alg1 induction spiral459 1C ;;
    1A-spiral459) run "$c" alg1 induction spiral459-south 1A ;;
    1C-sq40) run "$c" alg1 induction sq40 1C ;;
    1C-sq40k) run "$c" alg1 induction sq40k 1C ;;
    1A-sq40k) run "$c" alg1 induction sq40k-south 1A ;;
    1A-sq20k) run "$c" alg1 induction sq20k-north 1A ;;
    1A-u208|1A-comb300) run "$c" alg1 induction "${c#1A-}-south" 1A ;;
    1[BC]-sq20c|1[BC]-sq20k|1[BC]-u208|1[BC]-comb300|1B-sq40|1B-spiral459)
      run "$c" alg1 induction "${c#1?-}" "${c%%-*}" ;;
    *-auto) run "$c" alg2-fixed auto "${c%-auto}" ;;
    *) run "$c" alg2-fixed induction "$c" ;;
  esac
done
