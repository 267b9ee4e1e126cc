#!/usr/bin/env bash
# bench/mpi_scaling.sh [BUILD_DIR] [SHAPE] [RULES] [RANKS...]
#
# `cairn verify SHAPE --rules RULES --json --mpi` under `mpirun -np K` for each K (default 1 2),
# by default on the 7 x 7 square with the marker at the centre under `row`, beside the ordinary
# single-process search (the layered search, two threads) for reference. Per run: wall seconds
# and CPU seconds of every process (/usr/bin/time, start-up included), the search's seconds, states, bytes sent between ranks
# (per protocol state), exchange rounds, and the per-layer seconds (widest layer, sum).
# MPIRUN_ARGS adds mpirun options (e.g. "--mca mpi_yield_when_idle 1"). Run by hand under `nice`, not by ctest. Needs mpirun (openmpi-bin), python3, /usr/bin/time.

set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
shape="${2:-$here/shapes/squares-centre/square-07.shape}"
rules="${3:-row}"
shift $(( $# < 3 ? $# : 3 ))
ranks=("$@")
[[ ${#ranks[@]} -gt 0 ]] || ranks=(1 2)
cairn="$build/cairn"
[[ -x "$cairn" ]] || { echo "mpi_scaling: $cairn not built" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

summary() {  # JSON document, /usr/bin/time output, label
  python3 - "$1" "$2" "$3" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
wall, user, system, rss = open(sys.argv[2]).read().split()[-4:]
mpi = doc.get("mpi")
line = f"{sys.argv[3]}: wall {float(wall):.2f} s, CPU {float(user) + float(system):.2f} s (all processes), search {doc['elapsed_seconds']:.2f} s, " \
       f"peak RSS {int(rss) / 1024:.0f} MB (largest rank), {doc['states']} states, " \
       f"{doc['protocol_states']} protocol states, verdict {doc['verdict']}"
if mpi:
    layers = mpi["layer_seconds"]
    line += (f"; {mpi['ranks']} ranks, {mpi['bytes_sent']} bytes sent "
             f"({mpi['bytes_sent_per_state']:.2f} per state), {mpi['exchange_rounds']} rounds, "
             f"{len(layers)} layers, slowest layer {max(layers):.3f} s, layers sum {sum(layers):.2f} s")
print(line)
PY
}

echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "design: $shape, rules $rules"
/usr/bin/time -f "%e %U %S %M" -o "$tmp/time" "$cairn" verify "$shape" --rules "$rules" --engine explicit --json \
  >"$tmp/plain.json" || [[ $? -le 1 ]]
summary "$tmp/plain.json" "$tmp/time" "layered search, 2 threads"
for k in "${ranks[@]}"; do
  # shellcheck disable=SC2086
  /usr/bin/time -f "%e %U %S %M" -o "$tmp/time" mpirun -q -np "$k" --oversubscribe --allow-run-as-root ${MPIRUN_ARGS:-} \
    "$cairn" verify "$shape" --rules "$rules" --json --mpi >"$tmp/mpi$k.json" || [[ $? -le 1 ]]
  summary "$tmp/mpi$k.json" "$tmp/time" "mpirun -np $k"
done
