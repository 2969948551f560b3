#!/usr/bin/env bash
# Builds chop and runs the home-robot demo: the plan without and with priorities,
# and the schedule that shows what the people waiting gain.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh build
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DCHOP_BUILD_TESTS=OFF >/dev/null
cmake --build build/release --target chop_tool
bash examples/home/demo.sh build/release/chop
