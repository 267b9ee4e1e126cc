#!/usr/bin/env bash
# cairn's two set-up commands (README, "Quick start"):
#   ./cairn.sh demo   install what is missing, build, and run the main job on shapes/default.shape
#   ./cairn.sh test   install what is missing, build, and run the whole test suite through ctest;
#                     then a subset of the unit tests and each fuzzer (60 s), built with clang,
#                     ASan and UBSan
#   ./cairn.sh sanitize   only that sanitized subset of the unit tests
#   ./cairn.sh install [PREFIX]   build, then install the binary, the Python module, the shapes and
#                     the docs under PREFIX (default /usr/local; README, "Install")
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
  # `verify --mpi`: Open MPI (mpirun and the library).
  openmpi-bin libopenmpi-dev
  # The libFuzzer targets of tests/fuzz are built with clang (libFuzzer ships with its runtime).
  clang
  libclang-rt-14-dev
  # The browser test renders `cairn report` pages headless and checks the screenshot (python3
  # reads the PNG and the pages' XML).
  chromium python3
  # The Python module (python/, README "From Python") and its tests; NumPy for arrays of cells.
  pybind11-dev python3-dev python3-pytest python3-numpy
)
BUILD_DIR=${CAIRN_BUILD_DIR:-build}
# The sanitized configuration of `./cairn.sh test` (README, "Fuzzing and sanitizers").
FUZZ_DIR=${CAIRN_FUZZ_DIR:-build-fuzz}
FUZZ_SECONDS=${CAIRN_FUZZ_SECONDS:-60}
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
  # Ten robots build it with the paper's Alg 1A, then a plan for two robots with OMPL drops.
  run_cairn simulate "$shape" --algorithm 1A --robots 10 --runs 3 --snapshots "$BUILD_DIR/default-snapshots"
  run_cairn plan "$shape" --rules row --robots 2 --svg "$BUILD_DIR/default-plan.svg"
  log "the plan is drawn in $BUILD_DIR/default-plan.svg, the build in $BUILD_DIR/default-snapshots/"
  # Last, the full report: validation, both rule sets, every algorithm simulated, the plan, and
  # the commands behind each figure; a folder gives the page and its index.
  run_cairn report "$shape" --rules row,physical -o "$BUILD_DIR/default-report/"
  log "the full report is $BUILD_DIR/default-report/default.html"
  log "its index is $BUILD_DIR/default-report/index.html"
  # The same from Python (README, "From Python"), with the interpreter the module was built for.
  local python
  python=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")
  if [ -n "$python" ] && ls "$BUILD_DIR"/python/cairn/_cairn*.so >/dev/null 2>&1; then
    log "PYTHONPATH=$BUILD_DIR/python $python examples/verify_design.py $shape $BUILD_DIR/python-example"
    PYTHONPATH="$BUILD_DIR/python" "$python" examples/verify_design.py "$shape" "$BUILD_DIR/python-example"
  else
    log "the Python module was not built (see the configure output for why)"
  fi
}

# The sanitizer build: clang with AddressSanitizer and UndefinedBehaviorSanitizer
# (CAIRN_FUZZ=ON implies both), one tree for the fuzzers and the sanitized unit tests so that the
# libraries are compiled once. Any sanitizer report aborts the test that tripped it.
configure_sanitized() {
  if [ ! -f "$FUZZ_DIR/CMakeCache.txt" ]; then
    log "configuring $FUZZ_DIR (clang, Release, CAIRN_FUZZ=ON: ASan, UBSan and libFuzzer)"
    cmake -S . -B "$FUZZ_DIR" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ -DCAIRN_FUZZ=ON
  fi
}

# The unit tests under the sanitizers: a documented subset, to keep CI within its budget. Every
# test of the parser, validation, rule sets, explorer, replay, robots, simulator, CLI and circuit,
# and the fuzz regressions. Left out: tests that measure the process as the OS sees it
# (test_reliability: ASan's shadow memory defeats RSS and ulimit -v), that drive external tools
# (SPIN, ABC), the OMPL drop planner's (its library is not instrumented), and the three longest
# exhaustive sweeps; all of them run in the normal build.
sanitizer_tests() {
  configure_sanitized
  local targets=(cairn cairn_fuzz_regress test_parser test_validation test_perimeter test_rules
                 test_replay test_verifier test_alg1 test_alg2 test_swarm test_simulate test_cli
                 test_symbolic_circuit)
  log "building the sanitized unit tests in $FUZZ_DIR with $JOBS jobs"
  cmake --build "$FUZZ_DIR" -j "$JOBS" --target "${targets[@]}" || return 1
  log "running the unit tests under ASan and UBSan"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$FUZZ_DIR" --output-on-failure -j "$JOBS" \
      -R '^(test_(parser|validation|perimeter|rules|replay|verifier|alg1|alg2|swarm|simulate|cli|symbolic_circuit):|fuzz regressions)' \
      -E 'every valid design of at most 40 cells|wide path|alg2-fixed is correct and equals row on the library'
}

# The libFuzzer targets, each run for FUZZ_SECONDS from its seed corpus.
fuzzing() {
  configure_sanitized
  log "building the fuzzers in $FUZZ_DIR with $JOBS jobs"
  cmake --build "$FUZZ_DIR" -j "$JOBS" --target fuzz_shape fuzz_replay fuzz_robot fuzz_certificate \
    fuzz_checkpoint || return 1
  log "fuzzing each target for $FUZZ_SECONDS s"
  tests/fuzz/run-fuzzers.sh "$FUZZ_DIR" "$FUZZ_SECONDS"
}

# Runs the three parts of the test run, each to its end even when an earlier one failed, and
# prints one summary line per part; fails when any part failed.
test_all() {
  local unit=ok san=ok fuzz=ok start=$SECONDS t0
  t0=$SECONDS
  build && { log "running the test suite"; ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"; } || unit=FAILED
  local unit_s=$((SECONDS - t0))
  t0=$SECONDS
  sanitizer_tests || san=FAILED
  local san_s=$((SECONDS - t0))
  t0=$SECONDS
  fuzzing || fuzz=FAILED
  local fuzz_s=$((SECONDS - t0))
  log "summary: build and unit tests: $unit ($unit_s s)"
  log "summary: unit tests under ASan and UBSan ($FUZZ_DIR): $san ($san_s s)"
  log "summary: fuzzers, $FUZZ_SECONDS s each ($FUZZ_DIR): $fuzz ($fuzz_s s)"
  log "summary: whole test run $((SECONDS - start)) s"
  [ "$unit" = ok ] && [ "$san" = ok ] && [ "$fuzz" = ok ]
}

case "${1:-}" in
  demo)
    install_packages
    build
    demo
    ;;
  test)
    install_packages
    test_all
    ;;
  install)
    install_packages
    build
    prefix=${2:-/usr/local}
    log "installing into $prefix"
    cmake --install "$BUILD_DIR" --prefix "$prefix"
    ;;
  sanitize)
    # Only the unit-test subset under AddressSanitizer and UndefinedBehaviorSanitizer (a part
    # of `test`).
    install_packages
    sanitizer_tests
    ;;
  *)
    echo "usage: ./cairn.sh demo | test | sanitize | install [PREFIX]" >&2
    exit 2
    ;;
esac
