#!/usr/bin/env bash
# The fleet crash soak: tests/serve/fleet_crash_test.py at length (examples/carehome's three
# robots, a worker each, a caregiver's client; the server SIGKILLed at random moments and
# restarted on its journal), over HTTP and then over HTTPS.
#   bench/serve_fleet_crash.sh [BUILD_DIR] [--kills N] [--submits N] [--robots 2|3]
# Default: 250 kills and 400 requests a run. Prints the load average before each run.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build/release}"
shift || true
export CHOP_TOOL="$build/chop" CHOP_SOURCE_DIR="$root"
for scheme in "" --https; do
  echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
  python3 "$root/tests/serve/fleet_crash_test.py" --kills 250 --submits 400 $scheme "$@"
done
