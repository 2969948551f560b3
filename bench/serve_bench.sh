#!/usr/bin/env bash
# chop serve under load on the loopback: starts the server on the home example with a
# journal (every accepted call is fdatasynced before its reply), runs bench/serve_bench
# against it, and stops it.  bench/serve_bench.sh [BUILD_DIR] [serve_bench options]
# CHOP_BENCH_JOURNAL=0: no journal. CHOP_BENCH_TLS=1: over HTTPS, with a certificate made
# here with the openssl tool (the bench checks it). CHOP_BENCH_SERVE_ARGS: more options for
# chop serve (say "--keep-finished 0", to see memory grow without the retiring window).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build/release}"
shift || true
home="$root/examples/home-dynamic"
work="$(mktemp -d)"
tls=()
bench_tls=()
if [ "${CHOP_BENCH_TLS:-0}" = 1 ]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout "$work/key.pem" -out "$work/cert.pem" \
    -days 2 -subj "/CN=chop serve bench" -addext "subjectAltName=IP:127.0.0.1" 2>/dev/null
  tls=(--tls-cert "$work/cert.pem" --tls-key "$work/key.pem")
  bench_tls=(--ca "$work/cert.pem")
fi
"$build/chop" serve "$home/domain.jshop" "$home/problem.jshop" --priorities "$home/home.priorities" --durations "$home/home.durations" \
  --port 0 $([ "${CHOP_BENCH_JOURNAL:-1}" = 0 ] || echo --journal "$work/journal") --token-file "$work/token" "${tls[@]}" ${CHOP_BENCH_SERVE_ARGS:-} > "$work/out" &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 100); do grep -q listening "$work/out" 2>/dev/null && break; sleep 0.05; done
port="$(sed -n 's/.*127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/out" | head -1)"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
"$build/bench/serve_bench" "$port" "$work/token" "$pid" --flush-probe "$work" "${bench_tls[@]}" "$@"
[ -f "$work/journal" ] && echo "journal: $(wc -l < "$work/journal") lines, $(du -k "$work/journal" | cut -f1) KiB" || echo "no journal"
