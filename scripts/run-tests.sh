#!/usr/bin/env bash
# The test job: the same set-up and build as the main job, then every test through ctest.
# PLATEAU_SANITIZERS=1 adds the sanitizer job (scripts/run-sanitizers.sh: ASan + UBSan build, the
# tests again, each fuzz target for PLATEAU_FUZZ_SECONDS). It is not on by default: under
# LeakSanitizer the MPI and viewer tests report allocations inside plug-ins that Open MPI and Mesa
# unload before exit (no library name left to suppress them by), and LeakSanitizer's own tracer
# has crashed at exit after an Embree test; the job stays opt-in until every failure under it is
# understood (docs/design.md §8.2).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
(
  cd "${PLATEAU_BUILD_DIR:-build}"
  ctest --output-on-failure -j "${PLATEAU_JOBS:-$(nproc)}" --timeout 900
)
if [ "${PLATEAU_SANITIZERS:-0}" = "1" ]; then
  ./scripts/run-sanitizers.sh
fi
