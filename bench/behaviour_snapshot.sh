#!/bin/sh
# Records the outputs of a fixed set of simulate, plan, fig7 and robot-level verify commands, so
# that a refactoring can be checked to leave every byte the same (the simulator and the planner
# are deterministic per seed). Each command's stdout, stderr and exit code go to one file per
# command in OUTDIR; fields and phrases that carry wall-clock time are masked and the
# progress lines on stderr (printed by the clock) are left out.
#
#   bench/behaviour_snapshot.sh BINARY OUTDIR [SHAPEDIR]
#   diff -r REFDIR OUTDIR      # after recording a reference with the old binary
#
# SHAPEDIR (default: a temporary directory) receives the tiny designs the robot-level search
# takes in well under a second.
set -u
bin=$1
out=$2
shapes=${3:-$(mktemp -d)}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out" "$shapes"

printf 'marker-edge = west\n#.\nM#\n' >"$shapes/l3.shape"
printf '##\nM.\n' >"$shapes/tromino.shape"
printf 'marker-edge = west\nM###\n' >"$shapes/bar4.shape"
printf 'marker-edge = west\n##\nM#\n' >"$shapes/sq2w.shape"
printf 'marker-edge = west\n###\nM##\n' >"$shapes/rect23.shape"
printf 'marker-edge = south\n.#.\n#M#\n' >"$shapes/tee.shape"

# Masks "..._seconds": N in JSON and "N s" / "N ms" durations in text ("under" too: fig7 says
# "in under 1 ms" when the clock shows nothing); drops the progress lines the clock paces.
mask() {
  grep -v -E '^cairn (plan: drop [0-9]+ of|plan: exact schedule search|plan: drop-aware search: rounds checked|plan: greedy schedule: cells placed [0-9]+ of|plan: grouping the one-robot order into rounds: sites [0-9]+ of|plan: checking the drops of the schedule: rounds [0-9]+ of|plan: one-robot order, .* [0-9]+ of [0-9]+$|plan: planning drops |verify: .*M states/s|verify: robot-level, depth [0-9]+, .* k/s|simulate: run [0-9]+ of)' |
  sed -E -e 's/("[a-z_]*seconds"): *[-0-9.e+]+/\1: T/g' \
    -e 's/[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)? (s|ms)\b/T \3/g' \
    -e 's/ in under T (s|ms)/ in T \1/g'
}

n=0
run() {
  n=$((n + 1))
  name=$(printf '%03d' "$n")
  "$bin" "$@" >"$out/$name.stdout" 2>"$out/$name.stderr"
  rc=$?
  {
    echo "cairn $*" | sed "s|$root/||g; s|$shapes/||g"
    echo "exit $rc"
    echo "--- stdout"
    mask <"$out/$name.stdout"
    echo "--- stderr"
    mask <"$out/$name.stderr"
  } >"$out/$name.txt"
  rm -f "$out/$name.stdout" "$out/$name.stderr"
}

P=$root/shapes/paper
C=$root/shapes/squares-centre
A=$root/shapes/adversarial

# simulate: every algorithm, text and JSON, several seeds, robot counts and shapes.
for alg in 1A 1B 1C 2; do
  for shape in $P/square-06.shape $P/fig3-corner-12x8.shape $C/square-07.shape \
    $P/fig6-centre-13x9-1b.shape $A/plus-cross.shape $P/fig5.shape; do
    for robots in 1 4 10; do
      run simulate "$shape" --algorithm $alg --robots $robots --runs 3 --seed 1 --json
    done
    run simulate "$shape" --algorithm $alg --robots 6 --seed 42
  done
  shape=$C/square-07.shape
  [ $alg = 1A ] && shape=$P/square-08.shape
  run simulate "$shape" --algorithm $alg --robots 5 --runs 2 --seed 7 --miscount-rate 0.02 --json
  run simulate "$shape" --algorithm $alg --robots 5 --runs 2 --seed 7 --drop-rate 0.1 --json
  run simulate "$shape" --algorithm $alg --robots 6 --runs 2 --seed 3 --robot-loss 2 --json
  run simulate "$shape" --algorithm $alg --robots 6 --runs 2 --seed 3 --robot-loss 3@40
  run simulate "$shape" --algorithm $alg --robots 8 --runs 2 --seed 5 --collisions wait --json
  run simulate "$shape" --algorithm $alg --robots 8 --runs 2 --seed 5 --drop-on-robot --json
  run simulate "$shape" --algorithm $alg --robots 4 --runs 2 --seed 9 --travel-ticks 5 --json
  run simulate "$shape" --algorithm $alg --robots 4 --seed 11 --max-ticks 30 --json
  run simulate "$shape" --algorithm $alg --robots 3 --seed 2 --miscount-rate 0.05 \
    --drop-rate 0.05 --collisions wait --drop-on-robot
done
run simulate $C/square-07.shape --algorithm 2 --alg2-literal --robots 6 --runs 3 --json
run simulate $C/square-07.shape --algorithm 2 --alg2-literal --robots 6 --runs 2
run simulate $A/comb-gap-2.shape --algorithm 1B --robots 4 --runs 2 --json

# plan: rule sets, variants and robot counts on several shapes.
for shape in $P/square-05.shape $P/fig5.shape $A/plus-cross.shape $C/square-06.shape \
  $A/notch-2-wide.shape; do
  for robots in 1 2 3; do
    run plan "$shape" --robots $robots --json
  done
  run plan "$shape" --rules alg1 --variant 1B --robots 2 --json
  run plan "$shape" --rules alg2 --robots 2 --json
  run plan "$shape" --rules adjacent --robots 3 --json
done
run plan $P/square-05.shape --rules alg1 --variant 1A --robots 2 --json
run plan $P/square-06.shape --rules alg1 --variant 1C --robots 4 --json
run plan $P/fig3-corner-12x8.shape --robots 4 --json
run plan $P/fig5.shape --robots 2 --max-states 50 --json

# fig7 with a small run count.
run fig7 --sizes 4,6 --runs 2 --json
run fig7 --sizes 4,6,8 --runs 2 --robots 5 --seed 3
run fig7 --sizes 6 --runs 3 --algorithms 1B,2 --marker corner --json

# robot-level verification on tiny designs, every algorithm.
for alg in 1A 1B 1C 2; do
  for shape in l3 tromino bar4 sq2w rect23 tee; do
    run verify "$shapes/$shape.shape" --robots 2 --algorithm $alg --json
  done
  run verify "$shapes/l3.shape" --robots 2 --algorithm $alg
  run verify "$shapes/sq2w.shape" --robots 2 --algorithm $alg --collisions wait --json
  run verify "$shapes/tee.shape" --robots 2 --algorithm $alg --drop-on-robot --json
  run verify "$shapes/bar4.shape" --robots 3 --algorithm $alg --json
  run verify "$shapes/rect23.shape" --robots 2 --algorithm $alg --max-states 200 --json
done
run verify "$shapes/tromino.shape" --robots 2 --algorithm 2 --alg2-literal --json
run verify "$shapes/tromino.shape" --robots 2 --algorithm 2 --alg2-literal
run verify "$shapes/tee.shape" --robots 2 --algorithm 2 --alg2-literal --collisions wait --json
