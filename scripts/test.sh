#!/usr/bin/env bash
# Builds chop and runs every CTest test twice: optimised (build/release), then with
# AddressSanitizer and UndefinedBehaviorSanitizer (build/asan). Warnings are errors.
# Every test suite, whatever runs it, is registered with CTest; this script only builds
# and calls ctest, and fails when a build ran no test at all.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh test
jobs=$(nproc)
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
summary=()
for config in release asan; do
  flags=(-DCMAKE_BUILD_TYPE=Release)
  # -O1 and line tables only (-g1): what the sanitizers' authors advise, and a third less
  # compile time than -O2 -g; reports still name file and line.
  [ "$config" = asan ] && flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DCHOP_SANITIZE=ON)
  echo "== $config build"
  # Tests and tools on explicitly: a cache left by another configure cannot turn them off.
  cmake -S . -B "build/$config" -G Ninja "${flags[@]}" "${launcher[@]}" \
    -DCHOP_BUILD_TESTS=ON -DCHOP_BUILD_TOOLS=ON -DCHOP_WERROR=ON >/dev/null
  cmake --build "build/$config" -j "$jobs"
  echo "== $config tests"
  log="build/$config/ctest.log"
  set +e
  ctest --test-dir "build/$config" -j "$jobs" --output-on-failure --timeout 600 --no-tests=error 2>&1 | tee "$log"
  status=${PIPESTATUS[0]}
  set -e
  # ctest's closing line: "100% tests passed, 0 tests failed out of 312".
  ran=$(sed -n 's/.*tests failed out of \([0-9]*\).*/\1/p' "$log" | tail -1)
  skipped=$(grep -c '\*\*\*Skipped' "$log" || true)
  summary+=("$config: ${ran:-0} tests, of which $skipped skipped; ctest exit status $status")
  [ "$status" -eq 0 ] || { printf '%s\n' "${summary[@]}"; exit "$status"; }
done
echo "== summary"
printf '%s\n' "${summary[@]}"
