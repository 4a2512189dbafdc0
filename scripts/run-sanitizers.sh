#!/usr/bin/env bash
# The sanitizer job: a clang build with AddressSanitizer + UndefinedBehaviorSanitizer of the
# library, the plateau program and the tests (no notebooks, no benchmarks) in a second build
# directory, every unit and command-line test under it, then each libFuzzer target for a bounded
# time. Called by run-tests.sh (and so by CI); PLATEAU_SANITIZERS=0 skips it.
#   PLATEAU_ASAN_BUILD_DIR  build directory            (default build-asan)
#   PLATEAU_FUZZ_SECONDS    seconds per fuzz target    (default 30)
#   PLATEAU_JOBS            parallel build/test jobs   (default: all cores)
#   PLATEAU_SANITIZER_LONG  1: also the tests labelled long (default 0)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${PLATEAU_ASAN_BUILD_DIR:-build-asan}
JOBS=${PLATEAU_JOBS:-$(nproc)}
FUZZ_SECONDS=${PLATEAU_FUZZ_SECONDS:-30}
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
# intercept_tls_get_addr=0: clang 14's runtime guesses the bounds of a dynamic TLS block (the
# thread_local storage of a library loaded with dlopen: Plateau's modules and what they link)
# from its address, a heuristic for glibc 2.19; on glibc 2.36 it sometimes reads a bogus range
# (LSAN_OPTIONS=verbosity=1 showed "DTLS 6 at 0x000100002248-0x00110000334a") and LeakSanitizer's
# tracer died with signal 11 at exit (2 of 12 runs of the EvolverMesh tests, 2 of 4 of
# `render --preset evolver`). Without the interception the blocks are still scanned as heap:
# glibc allocates them with malloc and the thread's DTV points to them.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
# Label long: the MPI swirl (48 frames, about 4 minutes of both cores of a 2-core machine under
# the sanitizers; tests/cli/mpi.cmake), left out to keep CI within its time.
TEST_EXCLUDE="^(style|fuzz|long)$"
if [ "${PLATEAU_SANITIZER_LONG:-0}" = "1" ]; then TEST_EXCLUDE="^(style|fuzz)$"; fi
cd "$BUILD_DIR"
# The tests keep every shared object loaded (tests/support/keep_libraries_loaded.c): Mesa and
# Open MPI unload plug-ins before exit, and LeakSanitizer then reported the blocks those plug-ins
# still pointed to. The MPI tests also unwind allocations slowly (tests/cli/mpi.cmake).
start=$(date +%s)
LD_PRELOAD="$PWD/lib/libplateau_keep_libraries_loaded.so" \
  ctest --output-on-failure -j "$JOBS" --timeout 1800 -LE "$TEST_EXCLUDE"
echo "sanitizers: unit and command-line tests $(( $(date +%s) - start )) s"
start=$(date +%s)
ctest --output-on-failure -j "$JOBS" -L '^fuzz$' --timeout $(( FUZZ_SECONDS * 3 + 120 ))
echo "sanitizers: fuzzing $(( $(date +%s) - start )) s (${FUZZ_SECONDS} s per target)"
