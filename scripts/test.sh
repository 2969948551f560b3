#!/usr/bin/env bash
# Builds chop and runs every test twice: optimised, then with AddressSanitizer and
# UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh test
jobs=$(nproc)
for config in release asan; do
  flags=(-DCMAKE_BUILD_TYPE=Release)
  [ "$config" = asan ] && flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCHOP_SANITIZE=ON)
  echo "== $config build"
  cmake -S . -B "build/$config" -G Ninja "${flags[@]}" >/dev/null
  cmake --build "build/$config" -j "$jobs"
  echo "== $config tests"
  ctest --test-dir "build/$config" -j "$jobs" --output-on-failure --timeout 600
done
