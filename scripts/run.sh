#!/usr/bin/env bash
# The README's run command: install what is missing from Debian, configure
# (Release), build, and run plansim on the exam-reminder scenario.
#
# Until the server exists, "run" means the command-line tool: it plans the
# exam-reminder mission and prints the plan. When the server lands, this
# script starts it instead.
#
#   PLANSIM_BUILD_DIR  build folder (default: build)
#   extra arguments    go to cmake
set -euo pipefail
cd "$(dirname "$0")/.."
build="${PLANSIM_BUILD_DIR:-build}"

scripts/install-deps.sh
# Warnings never stop a user's build (scripts/test.sh and CI make them errors,
# in their own build folder).
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPLANSIM_WERROR=OFF "$@"
cmake --build "$build" -j"$(nproc)"

exec "$build/planning/plansim" plan pddl/exam_reminder/domain.pddl pddl/exam_reminder/problem.pddl
