#!/usr/bin/env bash
# bench/verify_vs_spin.sh [BUILD_DIR] [SHAPE] [RULES]
#
# One run of three exhaustive explorers on the same state space, by default the
# 7 x 7 square with the marker at the centre under `row`:
#   cairn   `cairn verify SHAPE --rules RULES --json --explore-all` (the project's explorer);
#   spin    the model of `cairn export-promela`, pan.c compiled -O2 -DNOREDUCE -DSAFETY
#           (safety only: no cycle detection code; exhaustive, no BITSTATE or compression),
#           run with -c0 (count errors, never stop), a hash table of about one slot per state
#           (-w) and MEMLIM (MEMLIM_MB, default 8192);
#   naive   bench_naive_bfs: std::unordered_set<uint64_t> BFS, rules re-implemented from SPEC.
# For each: states, wall seconds, states per second, peak RSS and RSS bytes per state, all
# measured by /usr/bin/time -v around the whole process (start-up and file reading included);
# then the ratios cairn/spin and cairn/naive, and a last line with the cairn/SPIN time ratio, the
# machine and the load, to paste beside the figures. NAIVE=0 skips the naive BFS (the slowest
# of the three). ROUNDS=N runs the whole comparison N times back to back (on a shared machine
# one round's ratio says little), each round with its own machine, load and ratio lines, and a
# last line with every round's ratio. Run by hand, not by ctest: it takes minutes.
# Needs spin, cc and /usr/bin/time (Debian packages spin, build-essential, time).

set -euo pipefail

rounds="${ROUNDS:-1}"
if [[ "$rounds" != 1 ]]; then
  [[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "verify_vs_spin: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
  ratios=()
  for ((r = 1; r <= rounds; r++)); do
    echo "=== round $r of $rounds, $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
    out="$(ROUNDS=1 "${BASH_SOURCE[0]}" "$@")" || { printf '%s\n' "$out"; exit 1; }
    printf '%s\n\n' "$out"
    ratios+=("$(sed -n 's/^ratio: SPIN\/cairn time \([0-9.]*x\).*per CPU second \([0-9.]*x\).*/\1 (CPU \2)/p' <<<"$out")")
  done
  echo "rounds: SPIN/cairn time ${ratios[*]}"
  exit 0
fi

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
shape="${2:-$here/shapes/squares-centre/square-07.shape}"
rules="${3:-row}"
cairn="$build/cairn"
naive="$build/bench/bench_naive_bfs"
memlim_mb="${MEMLIM_MB:-8192}"

run_naive="${NAIVE:-1}"
for tool in "$cairn" "$naive"; do
  [[ "$tool" == "$naive" && "$run_naive" == 0 ]] && continue
  [[ -x "$tool" ]] || { echo "verify_vs_spin: $tool not built (cmake --build $build --target cairn bench_naive_bfs)" >&2; exit 2; }
done
for tool in spin cc awk /usr/bin/time; do
  command -v "$tool" >/dev/null || { echo "verify_vs_spin: $tool not found" >&2; exit 2; }
done

work="$(mktemp -d /tmp/verify_vs_spin.XXXXXX)"
trap 'rm -rf "$work"' EXIT

# Prints "<peak RSS kB> <wall seconds> <CPU seconds, user + system>" from a /usr/bin/time -v log.
time_of() {
  awk -F': ' '
    /Maximum resident set size/ { rss = $2 }
    /Elapsed \(wall clock\)/ { n = split($2, p, ":"); wall = 0; for (i = 1; i <= n; i++) wall = wall * 60 + p[i] }
    /User time/ { cpu += $2 }
    /System time/ { cpu += $2 }
    END { print rss, wall, cpu }' "$1"
}

model="$(lscpu | sed -n 's/^Model name: *//p' | head -1)"
load_before="$(cut -d" " -f1-3 /proc/loadavg)"
echo "machine: $(nproc) cores, ${model:-unknown model}, $(free -g | awk '/^Mem:/ {print $2}') GB"
echo "load:    $load_before (1, 5, 15 min averages before the run)"
echo "design:  $shape, rules $rules"
echo

# cairn
# --explore-all: expand every state even when a counterexample turns up, as SPIN (-c0) and the
# naive search do, so that all three count the same states (it changes nothing on a correct
# design such as the default one).
/usr/bin/time -v -o "$work/cairn.time" "$cairn" verify "$shape" --rules "$rules" --json \
  --explore-all >"$work/cairn.json" 2>"$work/cairn.err" || true
cairn_states="$(sed -n 's/^ *"states": \([0-9]*\),*$/\1/p' "$work/cairn.json")"
cairn_verdict="$(sed -n 's/^ *"verdict": "\([a-z]*\)",*$/\1/p' "$work/cairn.json")"
if [[ -z "$cairn_states" ]]; then
  echo "verify_vs_spin: cairn verify gave no state count:" >&2
  cat "$work/cairn.err" >&2
  exit 1
fi
read -r cairn_rss cairn_secs cairn_cpu <<<"$(time_of "$work/cairn.time")"

# SPIN
"$cairn" export-promela "$shape" --rules "$rules" -o "$work/model.pml"
(cd "$work" && spin -a model.pml >/dev/null &&
  cc -O2 -DNOREDUCE -DSAFETY -DMEMLIM="$memlim_mb" -o pan pan.c)
# The hash table gets as many slots as cairn found states, rounded up to a power of two (at
# least 2^16): what SPIN's manual advises, and no more memory than that needs.
hash_bits=16
while (((1 << hash_bits) < cairn_states)); do hash_bits=$((hash_bits + 1)); done
(cd "$work" && /usr/bin/time -v -o spin.time ./pan -c0 -m100000 -w"$hash_bits" >spin.out 2>&1) || true
spin_states="$(sed -n 's/^ *\([0-9]*\) states, stored.*/\1/p' "$work/spin.out")"
spin_errors="$(sed -n 's/.*errors: \([0-9]*\).*/\1/p' "$work/spin.out")"
if ! grep -q "Full statespace search" "$work/spin.out" || [[ -z "$spin_states" ]]; then
  echo "verify_vs_spin: pan did not finish:" >&2
  cat "$work/spin.out" >&2
  exit 1
fi
read -r spin_rss spin_secs spin_cpu <<<"$(time_of "$work/spin.time")"
spin_vector="$(sed -n 's/.*state-vector as stored = \(.*\)$/\1/p' "$work/spin.out")"

# naive BFS
if [[ "$run_naive" != 0 ]]; then
  /usr/bin/time -v -o "$work/naive.time" "$naive" "$shape" --rules "$rules" >"$work/naive.json"
  naive_states="$(sed -n 's/.*"states": \([0-9]*\),.*/\1/p' "$work/naive.json")"
  read -r naive_rss naive_secs naive_cpu <<<"$(time_of "$work/naive.time")"
fi

# states/s is per wall-clock second (cairn uses both cores, SPIN and naive one); CPU seconds
# show how much of the wall time a loaded machine took away.
printf '%-6s %12s %9s %8s %12s %12s %8s\n' tool states seconds "CPU s" states/s "peak RSS MB" B/state
row() {  # name states seconds rss_kb cpu
  awk -v n="$1" -v st="$2" -v s="$3" -v r="$4" -v c="$5" \
    'BEGIN { printf "%-6s %12d %9.2f %8.2f %12.0f %12.1f %8.1f\n", n, st, s, c, (s > 0 ? st / s : 0), r / 1024, r * 1024 / st }'
}
row cairn "$cairn_states" "$cairn_secs" "$cairn_rss" "$cairn_cpu"
row spin "$spin_states" "$spin_secs" "$spin_rss" "$spin_cpu"
[[ "$run_naive" != 0 ]] && row naive "$naive_states" "$naive_secs" "$naive_rss" "$naive_cpu"
echo
ratio() {  # name states_a secs_a rss_a states_b secs_b rss_b
  awk -v n="$1" -v sa="$2" -v ta="$3" -v ra="$4" -v sb="$5" -v tb="$6" -v rb="$7" \
    'BEGIN { printf "%-12s %.1fx states/s, %.1fx less peak memory\n", n, (ta > 0 && tb > 0 ? (sa / ta) / (sb / tb) : 0), rb / ra }'
}
ratio cairn/spin: "$cairn_states" "$cairn_secs" "$cairn_rss" "$spin_states" "$spin_secs" "$spin_rss"
[[ "$run_naive" != 0 ]] &&
  ratio cairn/naive: "$cairn_states" "$cairn_secs" "$cairn_rss" "$naive_states" "$naive_secs" "$naive_rss"
echo
echo "cairn verdict: $cairn_verdict; spin errors: $spin_errors; spin state vector: $spin_vector; spin -w$hash_bits"
# The figure the targets are stated in: SPIN's wall time over cairn's, on this machine, this run.
awk -v m="${model:-unknown model}" -v c="$cairn_secs" -v s="$spin_secs" -v cc="$cairn_cpu" \
  -v sc="$spin_cpu" -v b="$load_before" -v a="$(cut -d" " -f1-3 /proc/loadavg)" \
  'BEGIN { printf "ratio: SPIN/cairn time %.1fx (%.2f s against %.2f s; per CPU second %.1fx) on %s, load %s before, %s after\n",
           (c > 0 ? s / c : 0), s, c, (cc > 0 ? sc / cc : 0), m, b, a }'
if [[ "$cairn_states" != "$spin_states" ]] ||
  [[ "$run_naive" != 0 && "$cairn_states" != "$naive_states" ]]; then
  echo "verify_vs_spin: STATE COUNTS DISAGREE" >&2
  exit 1
fi
