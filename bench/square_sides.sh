#!/usr/bin/env bash
# bench/square_sides.sh [BUILD_DIR] [RULES] [SIDES...]
#
# How the explicit verifier's time and memory grow with the design: `cairn verify
# shapes/squares-centre/square-NN.shape --rules RULES --engine explicit --json --resources` for
# each side (default 4 to 8, `row`), once with every state and once with `--symmetry` (one partial
# structure per orbit of the square's symmetries about the marker), beside each other. Per run:
# states (the full count, the same in both), states explored, layers, search seconds, CPU seconds
# and peak RSS of the process (/usr/bin/time), the engine's peak and the stored layers, and bytes
# per explored state. FULL_MAX_SIDE (default 8) is the largest side run without --symmetry: the
# 9 x 9 square has 4.2 G states, about 15 GB without the reduction (3 GB with it). Extra verify
# options go in VERIFY_ARGS. Run by hand under `nice`, not by ctest. Needs python3, /usr/bin/time.

set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
rules="${2:-row}"
shift $(( $# < 2 ? $# : 2 ))
sides=("$@")
[[ ${#sides[@]} -gt 0 ]] || sides=(4 5 6 7 8)
full_max="${FULL_MAX_SIDE:-8}"
cairn="$build/cairn"
[[ -x "$cairn" ]] || { echo "square_sides: $cairn not built" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

row() {  # JSON document, /usr/bin/time output, side, mode
  python3 - "$@" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
wall, user, system, rss = open(sys.argv[2]).read().split()[-4:]
sym = doc.get("symmetry") or {}
explored = sym.get("states_explored", doc["states"])
res = doc.get("resources", {})
peak = int(rss) * 1024
print(f"{sys.argv[3]:>4} {sys.argv[4]:<9} {doc['verdict']:<12} {doc['states']:>14,} {explored:>14,} "
      f"{doc['layers']:>6} {doc['elapsed_seconds']:>9.1f} "
      f"{float(user) + float(system):>9.1f} {peak / 2**20:>9.0f} "
      f"{res.get('engine_peak_bytes', 0) / 2**20:>9.0f} {res.get('stored_layer_bytes', 0) / 2**20:>9.0f} "
      f"{peak / max(explored, 1):>8.1f}")
PY
}

printf '%4s %-9s %-12s %14s %14s %6s %9s %9s %9s %9s %9s %8s\n' side mode verdict states explored \
  layers search_s cpu_s rss_MB engine_MB stored_MB B/expl
for side in "${sides[@]}"; do
  shape="$here/shapes/squares-centre/square-$(printf '%02d' "$side").shape"
  [[ -f "$shape" ]] || { echo "square_sides: no $shape" >&2; exit 2; }
  modes=(symmetry)
  [[ "$side" -le "$full_max" ]] && modes=(full symmetry)
  for mode in "${modes[@]}"; do
    extra=()
    [[ "$mode" == symmetry ]] && extra=(--symmetry)
    code=0
    /usr/bin/time -f '%e %U %S %M' -o "$tmp/time" \
      "$cairn" verify "$shape" --rules "$rules" --engine explicit --json --resources "${extra[@]}" \
      ${VERIFY_ARGS:-} > "$tmp/doc.json" 2> "$tmp/err" || code=$?
    if [[ $code -gt 1 && $code -ne 3 ]]; then
      cat "$tmp/err" >&2
      echo "square_sides: verify of side $side ($mode) failed with exit code $code" >&2
      exit "$code"
    fi
    row "$tmp/doc.json" "$tmp/time" "$side" "$mode"
  done
done
