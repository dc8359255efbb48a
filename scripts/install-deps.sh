#!/usr/bin/env bash
# Installs, from Debian 12, every package plansim's modules build, test or run with.
# Only what is missing is installed, so a second run costs one dpkg query.
# The whole set is installed now, for every module, so that later modules never
# change how a machine is set up.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake pkg-config git ca-certificates clang-format
  # tests and benchmarks; clang and its runtimes for the ASan+UBSan and libFuzzer build
  libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-14-dev
  # core libraries: JSON, command line, logging
  nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  # sim/: ODE physics, OMPL path planning (links only with these Boost parts), Eigen, assimp
  libode-dev libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libeigen3-dev libassimp-dev assimp-utils
  # assets/importer/: ROS map_server's YAML
  libyaml-cpp-dev
  # render/: OSMesa offscreen GL (never libGL beside it), OpenCV image and video IO, ffprobe
  libosmesa6-dev libglm-dev libopencv-dev ffmpeg
  # server/: speech (espeak-ng synthesis, pocketsphinx recognition), HTTP, SQLite
  libespeak-ng-dev espeak-ng-data libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us
  libcpp-httplib-dev libsqlite3-dev sqlite3 curl
  # the HTTP benchmark's load generator; jq for the README's curl lines
  wrk jq
  # campaigns on a cluster (plansim-campaign submit --slurm) and the one-node Slurm test
  slurm-wlm munge
  # the web viewer's browser tests (tests/browser): headless chromium, and a font for its screenshots
  chromium fonts-dejavu-core
)
# node and npm run the browser tests' puppeteer-core. Debian's only where no
# node is there: a nodesource nodejs conflicts with Debian's npm package.
if ! command -v node >/dev/null; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "install-deps: installing ${#missing[@]} missing package(s): ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#packages[@]} packages present"
fi

# puppeteer-core, as pinned by tests/browser/package-lock.json (it downloads no browser).
browser_tests="$(dirname "$0")/../tests/browser"
if [[ ! -d "$browser_tests/node_modules/puppeteer-core" ]]; then
  echo "install-deps: npm ci in tests/browser"
  (cd "$browser_tests" && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
