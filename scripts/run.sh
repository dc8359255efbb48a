#!/usr/bin/env bash
# The README's run command: install what is missing from Debian, configure
# (Release), build, and start plansim-server on http://127.0.0.1:8080 with
# the campus world (its data in plansim-data/). Ctrl-C stops it; missions
# still running are recorded as interrupted.
#
#   PLANSIM_BUILD_DIR  build folder (default: build)
#   extra arguments    go to cmake
#   PLANSIM_HOST, PLANSIM_PORT, PLANSIM_DATA, PLANSIM_WORKERS, PLANSIM_TOKEN, ...
#                      configure the server (plansim-server --help)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${PLANSIM_BUILD_DIR:-build}"

scripts/install-deps.sh
# Warnings never stop a user's build (scripts/test.sh and CI make them errors,
# in their own build folder).
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DPLANSIM_WERROR=OFF "$@"
cmake --build "$build" -j"$(nproc)"

exec "$build/server/plansim-server"
