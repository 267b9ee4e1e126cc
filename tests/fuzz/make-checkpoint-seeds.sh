#!/usr/bin/env bash
# Writes the seed corpus of the checkpoint fuzz target (tests/fuzz/corpus/checkpoint/): real
# checkpoints that `cairn verify --checkpoint` writes for the runs of checkpointRuns()
# (FuzzTargets.cpp), stopped after a few layers, with the fingerprint those runs carry instead of
# the command's (which names the cairn version and the design's hash) and the checksum
# recomputed over it. Run again when the checkpoint format or those runs change.
#
#   tests/fuzz/make-checkpoint-seeds.sh BUILD_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
cairn=$(cd "${1:?usage: make-checkpoint-seeds.sh BUILD_DIR}" && pwd)/cairn
out="$here/corpus/checkpoint"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$out"
printf 'name = tee\n######\n######\n..##..\n..M#..\n' >"$scratch/tee.shape"
printf '###\n#.#\n#.#\nM##\n' >"$scratch/ring.shape"

# seed NAME SHAPE FINGERPRINT MAX_STATES ARGS...
seed() {
  local name=$1 shape=$2 fingerprint=$3 states=$4
  shift 4
  local code=0
  "$cairn" verify "$scratch/$shape" "$@" --checkpoint "$scratch/ck" --checkpoint-every 0 \
    --max-states "$states" >/dev/null 2>&1 || code=$?
  # 0 or 1: the run ended; its last checkpoint is still one of its layers.
  [ "$code" -le 1 ] || [ "$code" -eq 3 ] || { echo "$name: exit $code" >&2; exit 1; }
  python3 - "$scratch/ck" "$out/$name.ck" "$fingerprint" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
magic = b"cairn-checkpoint\n"
at = len(magic) + 8
length = struct.unpack_from("<Q", data, at)[0]
fingerprint = sys.argv[3].encode()
body = data[:at] + struct.pack("<Q", len(fingerprint)) + fingerprint + data[at + 8 + length:-8]
h = 0xcbf29ce484222325
for b in body:
    h = ((h ^ b) * 0x100000001b3) & 0xffffffffffffffff
open(sys.argv[2], "wb").write(body + struct.pack("<Q", h))
PY
}

for n in 1 8 60 400; do
  seed "tee-row-$n" tee.shape $'fuzz=checkpoint\nrun=tee row' "$n" --rules row
done
for n in 1 8 30; do
  seed "tee-alg2-$n" tee.shape $'fuzz=checkpoint\nrun=tee alg2' "$n" --rules alg2
done
for n in 4 30; do
  seed "ring-physical-$n" ring.shape $'fuzz=checkpoint\nrun=ring physical explore-all' "$n" \
    --rules physical --explore-all
done
ls -l "$out"
