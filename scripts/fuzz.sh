#!/usr/bin/env bash
# Runs the fuzz targets of tests/fuzz/ under ASan+UBSan with libFuzzer:
#   scripts/fuzz.sh TARGET SECONDS     TARGET: pddl_reader, plan_reader,
#                                      mission_spec, mission_text, http_body, http_request, or all
# Builds in build-fuzz (PLANSIM_FUZZ_BUILD_DIR) with clang, planning/ alone.
# Each run starts from the seed corpus tests/fuzz/corpus/TARGET, copied into
# the build folder so the tree is never written to. A crash, leak or hang is
# saved under build-fuzz/findings/TARGET/ and the script fails: copy the input
# into tests/fuzz/corpus/TARGET/, fix the bug, and the test FuzzReplay.TARGET
# keeps it fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
all=(pddl_reader plan_reader mission_spec mission_text http_body http_request)
if (($# != 2)); then
  echo "usage: scripts/fuzz.sh TARGET SECONDS   (TARGET: ${all[*]} or all)" >&2
  exit 2
fi
if [[ "$1" == all ]]; then targets=("${all[@]}"); else targets=("$1"); fi
seconds="$2"
build="${PLANSIM_FUZZ_BUILD_DIR:-build-fuzz}"

cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPLANSIM_FUZZ=ON -DPLANSIM_PLANNING_ONLY=ON -DPLANSIM_TESTS="${PLANSIM_FUZZ_TESTS:-OFF}" -DPLANSIM_BENCH=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target "${targets[@]/#/plansim-fuzz-}"

status=0
for t in "${targets[@]}"; do
  corpus="$build/fuzz-corpus/$t"
  findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$t"/* "$corpus"/
  echo "fuzz: $t for $seconds s"
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: a reader
  # that needs more memory than this for 64 KiB of input is a finding too.
  if ! "$build/tests/fuzz/plansim-fuzz-$t" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" 2>"$build/fuzz-$t.log"; then
    tail -n 40 "$build/fuzz-$t.log" >&2
    echo "fuzz: $t found a crash, leak or hang: $(ls "$findings")" >&2
    status=1
  else
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build/fuzz-$t.log" | sed "s/^/fuzz: $t: /"
  fi
done
exit "$status"
