#!/usr/bin/env bash
# The test job: the same set-up and build as the main job, then every test through ctest, then the
# sanitizer job (scripts/run-sanitizers.sh: ASan + UBSan build, the tests again, each fuzz target
# for PLATEAU_FUZZ_SECONDS; docs/design.md §8.2). PLATEAU_SANITIZERS=0 skips the sanitizer job.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
(
  cd "${PLATEAU_BUILD_DIR:-build}"
  ctest --output-on-failure -j "${PLATEAU_JOBS:-$(nproc)}" --timeout 900
)
if [ "${PLATEAU_SANITIZERS:-1}" = "1" ]; then
  ./scripts/run-sanitizers.sh
fi
