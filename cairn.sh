#!/usr/bin/env bash
# cairn's two set-up commands (README, "Quick start"):
#   ./cairn.sh demo   install what is missing, build, and run the main job on shapes/default.shape
#   ./cairn.sh test   install what is missing, build, and run the whole test suite through ctest
# Both are idempotent: a second run installs nothing and rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")"

# Everything cairn needs from Debian 12, compiler and CMake included (a minimal Debian has neither).
# OMPL's CMake config needs the three Boost components listed after it.
PACKAGES=(
  build-essential cmake
  libcgal-dev libgmp-dev libmpfr-dev
  libompl-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
  libboost-graph-dev libeigen3-dev
  catch2 libcli11-dev nlohmann-json3-dev
  spin time
  # xmllint: the tests check that every SVG cairn writes is well-formed XML.
  libxml2-utils
  # The symbolic engines: CaDiCaL (SAT, linked) and ABC (PDR, run as a child process).
  libcadical-dev
  berkeley-abc
)
BUILD_DIR=${CAIRN_BUILD_DIR:-build}
JOBS=${CAIRN_JOBS:-$(nproc 2>/dev/null || echo 2)}

log() { printf '[cairn.sh] %s\n' "$*" >&2; }

install_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    log "all ${#PACKAGES[@]} Debian packages are installed"
    return
  fi
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { log "not root and no sudo: install ${missing[*]} by hand"; exit 2; }
    sudo=(sudo)
  fi
  log "installing ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build() {
  if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
    log "configuring $BUILD_DIR (Release)"
    cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
  fi
  log "building with $JOBS jobs"
  cmake --build "$BUILD_DIR" -j "$JOBS"
}

# Runs one cairn command of the demo; exit 1 (a problem, a counterexample) is a result worth
# showing, anything above it is a failure of the demo.
run_cairn() {
  log "cairn $*"
  local code=0
  "$BUILD_DIR/cairn" "$@" || code=$?
  if [ "$code" -gt 1 ]; then
    log "cairn $* failed with exit code $code"
    exit "$code"
  fi
  echo
}

demo() {
  local shape=shapes/default.shape
  run_cairn validate "$shape" --algorithm 1A
  # A proof over every order of attachment, then the naive rule's shortest counterexample.
  run_cairn verify "$shape" --rules row
  run_cairn verify "$shape" --rules physical
  run_cairn report "$shape" --out "$BUILD_DIR/default-report.html" --rules row,physical
  # Ten robots build it with the paper's Alg 1A, then a plan for two robots with OMPL drops.
  run_cairn simulate "$shape" --algorithm 1A --robots 10 --runs 3 --snapshots "$BUILD_DIR/default-snapshots"
  run_cairn plan "$shape" --rules row --robots 2 --svg "$BUILD_DIR/default-plan.svg"
  log "the report with pictures is $BUILD_DIR/default-report.html"
  log "the plan is drawn in $BUILD_DIR/default-plan.svg, the build in $BUILD_DIR/default-snapshots/"
}

case "${1:-}" in
  demo)
    install_packages
    build
    demo
    ;;
  test)
    install_packages
    build
    log "running the test suite"
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  *)
    echo "usage: ./cairn.sh demo | test" >&2
    exit 2
    ;;
esac
