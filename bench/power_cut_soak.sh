#!/usr/bin/env bash
# The power-cut soak of `chop serve --journal`: tests/serve/power_cut_test.py with many
# more cuts than the test command runs (it runs 40): each SIGKILL of the server, at a
# random moment under four concurrent clients, is made a power cut that drops or tears
# every journal byte no completed fdatasync covered (the LD_PRELOAD shim
# tests/serve/journal_shim.cpp logs the writes and flushes), and the restarted server is
# checked against every acknowledged call (docs/serve.md, "Durability, proved").
#   bench/power_cut_soak.sh [BUILD_DIR] [CUTS] [SEED]      defaults: build/release 500 23
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build/release}"
cuts="${2:-500}"
seed="${3:-23}"
shim="$build/tests/serve/libchop_journal_shim.so"
[ -x "$build/chop" ] && [ -f "$shim" ] || { echo "build chop_tool and chop_journal_shim in $build first" >&2; exit 2; }
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
CHOP_TOOL="$build/chop" CHOP_SOURCE_DIR="$root" CHOP_JOURNAL_SHIM="$shim" CHOP_POWER_CUTS="$cuts" CHOP_POWER_CUT_SEED="$seed" \
  python3 "$root/tests/serve/power_cut_test.py"
