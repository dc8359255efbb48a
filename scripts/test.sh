#!/usr/bin/env bash
# The README's test command: install what is missing from Debian, configure
# with warnings as errors, build, and run the whole test suite through ctest.
# Fails when any step or any test fails.
#
#   PLANSIM_BUILD_DIR  build folder (default: build-test; run.sh builds in build)
#   extra arguments    go to cmake, e.g. -DPLANSIM_SANITIZE=ON or -DPLANSIM_PLANNING_ONLY=ON
set -euo pipefail
cd "$(dirname "$0")/.."
build="${PLANSIM_BUILD_DIR:-build-test}"
jobs="$(nproc)"

scripts/install-deps.sh
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPLANSIM_WERROR=ON -DPLANSIM_TESTS=ON "$@"
cmake --build "$build" -j"$jobs"
ctest --test-dir "$build" --output-on-failure --no-tests=error -j"$jobs"
