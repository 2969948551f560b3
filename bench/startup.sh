#!/usr/bin/env bash
# bench/startup.sh [CHOP] [ROUNDS]: the start-up of chop, whole process, wall clock, against
# /bin/true: `chop --version`, and `chop plan` on the paper's home request (examples/home)
# without and with its priority table. ROUNDS rounds (default 20) alternate the commands, each
# round 10 runs of each after 2 warm-ups (hyperfine -N, no shell); prints per command the median
# of all runs and the median over the rounds of (command - /bin/true) in the same round, then,
# when perf and valgrind are there, processor time, page faults and instructions.
# CHOP defaults to build/release/chop. The machine's load average is printed before and after:
# measure when it is low.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CHOP=${1:-$ROOT/build/release/chop}
ROUNDS=${2:-20}
HOME_EX=$ROOT/examples/home
command -v hyperfine >/dev/null && command -v jq >/dev/null || { echo "startup.sh: needs hyperfine and jq (apt-get install hyperfine jq)" >&2; exit 1; }
WORK=$(mktemp -d /tmp/chop-startup-XXXXXX)
trap 'rm -rf "$WORK"' EXIT

names=(true version plan plan_priorities)
cmds=("/bin/true"
  "$CHOP --version"
  "$CHOP plan $HOME_EX/domain.jshop $HOME_EX/problem.jshop"
  "$CHOP plan $HOME_EX/domain.jshop $HOME_EX/problem.jshop --priorities $HOME_EX/home.priorities --schedule")
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 0; r < ROUNDS; r++)); do
  for i in "${!names[@]}"; do
    hyperfine -N --warmup 2 --runs 10 --style none --export-json "$WORK/$r.${names[$i]}.json" "${cmds[$i]}" >/dev/null 2>&1
    jq -r '.results[0].times[]' "$WORK/$r.${names[$i]}.json" >>"$WORK/${names[$i]}.all"
    jq -r '.results[0].median' "$WORK/$r.${names[$i]}.json" >>"$WORK/${names[$i]}.rounds"
  done
done
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)"
median() { sort -g | awk '{v[NR]=$1} END{printf "%.3f", 1000*((NR%2)?v[(NR+1)/2]:(v[NR/2]+v[NR/2+1])/2)}'; }
printf '%-16s %12s %22s\n' command "median (ms)" "over /bin/true (ms)"
for n in "${names[@]}"; do
  over=$(paste "$WORK/$n.rounds" "$WORK/true.rounds" | awk '{print $1-$2}' | median)
  printf '%-16s %12s %22s\n' "$n" "$(median <"$WORK/$n.all")" "$over"
done
if command -v perf >/dev/null && perf stat -e task-clock true >/dev/null 2>&1; then
  echo "perf stat -r 200 (task-clock = processor time; page faults):"
  for i in "${!names[@]}"; do
    # shellcheck disable=SC2086
    perf stat -r 200 -x, -e task-clock,page-faults ${cmds[$i]} 2>&1 >/dev/null | awk -F, -v n="${names[$i]}" '
      $3=="task-clock"{t=$1} $3=="page-faults"{p=$1} END{printf "  %-16s %8.3f ms %6d page faults\n", n, t, p}'
  done
fi
if command -v valgrind >/dev/null; then
  echo "instructions (valgrind --tool=callgrind), of them in the dynamic loader (ld-linux):"
  for i in 1 2; do
    # shellcheck disable=SC2086
    valgrind --tool=callgrind --callgrind-out-file="$WORK/cg" ${cmds[$i]} >/dev/null 2>&1
    callgrind_annotate --inclusive=yes "$WORK/cg" 2>/dev/null | awk -v n="${names[$i]}" '
      /PROGRAM TOTALS/{gsub(",","",$1); tot=$1} /rtld.c:_dl_start /{gsub(",","",$1); ld=$1}
      END{printf "  %-16s %10d instructions, %10d in the loader\n", n, tot, ld}'
  done
fi
