#!/usr/bin/env bash
# The sanitizer job: a clang build with AddressSanitizer + UndefinedBehaviorSanitizer of the
# library, the plateau program and the tests (no notebooks, no benchmarks) in a second build
# directory, every unit and command-line test under it, then each libFuzzer target for a bounded
# time. Called by run-tests.sh (and so by CI); PLATEAU_SANITIZERS=0 skips it.
#   PLATEAU_ASAN_BUILD_DIR  build directory            (default build-asan)
#   PLATEAU_FUZZ_SECONDS    seconds per fuzz target    (default 60)
#   PLATEAU_JOBS            parallel build/test jobs   (default: all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${PLATEAU_ASAN_BUILD_DIR:-build-asan}
JOBS=${PLATEAU_JOBS:-$(nproc)}
FUZZ_SECONDS=${PLATEAU_FUZZ_SECONDS:-60}
CLANGXX=$(command -v clang++-14 || command -v clang++)
CLANG=$(command -v clang-14 || command -v clang)
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER="$CLANGXX" -DCMAKE_C_COMPILER="$CLANG" "${launcher[@]}" \
    -DPLATEAU_SANITIZE=address,undefined -DPLATEAU_BUILD_FUZZERS=ON \
    -DPLATEAU_BUILD_BENCHMARKS=OFF -DPLATEAU_BUILD_NOTEBOOKS=OFF
fi
cmake -S . -B "$BUILD_DIR" -DPLATEAU_FUZZ_SECONDS="$FUZZ_SECONDS" >/dev/null
start=$(date +%s)
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "sanitizers: build $(( $(date +%s) - start )) s"

# Third-party libraries (Mesa, VTK, Open MPI, OpenImageIO) keep some allocations until exit;
# scripts/lsan.supp names them, so a leak in Plateau's own code still fails its test.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
cd "$BUILD_DIR"
start=$(date +%s)
ctest --output-on-failure -j "$JOBS" --timeout 1800 -LE '^(style|fuzz)$'
echo "sanitizers: unit and command-line tests $(( $(date +%s) - start )) s"
start=$(date +%s)
ctest --output-on-failure -j "$JOBS" -L '^fuzz$' --timeout $(( FUZZ_SECONDS * 3 + 120 ))
echo "sanitizers: fuzzing $(( $(date +%s) - start )) s (${FUZZ_SECONDS} s per target)"
