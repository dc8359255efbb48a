#!/usr/bin/env bash
# CI's sanitizer slice: planning/, the readers of untrusted input and web_api/'s
# connection park built with clang under AddressSanitizer and
# UndefinedBehaviorSanitizer (build-sanitize); planning/'s tests, the park's
# in-process tests (tests/web_api/) and the fuzz corpora replayed there, then
# every fuzz target for FUZZ_SECONDS each (default 60). Fails on any test failure, any
# sanitizer report and any fuzz finding.
#
#   FUZZ_SECONDS  seconds per fuzz target (0 skips fuzzing)
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-sanitize
seconds="${FUZZ_SECONDS:-60}"

scripts/install-deps.sh >/dev/null
cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPLANSIM_WERROR=ON \
  -DPLANSIM_FUZZ=ON -DPLANSIM_PLANNING_ONLY=ON -DPLANSIM_TESTS=ON -DPLANSIM_BENCH=OFF
cmake --build "$build" -j"$(nproc)"
# halt_on_error: a report fails the test that caused it, not a later one.
ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$build" --output-on-failure --no-tests=error -j"$(nproc)"
if ((seconds > 0)); then
  PLANSIM_FUZZ_BUILD_DIR="$build" PLANSIM_FUZZ_TESTS=ON scripts/fuzz.sh all "$seconds"
fi
