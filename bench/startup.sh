#!/usr/bin/env bash
# bench/startup.sh [CHOP] [ROUNDS] [DATA]: the start-up of chop, whole process, wall clock,
# against /bin/true: `chop --version`, and `chop plan` on the paper's home request
# (examples/home) without and with its priority table. ROUNDS rounds (default 20) alternate
# the commands, each round 10 runs of each after 2 warm-ups (hyperfine -N: no shell). Prints a
# Markdown table: per command the median of all its runs, the median over the rounds of
# (command - /bin/true) in the same round, and, when perf counts them and valgrind is
# there, processor time and page faults (perf stat -r 200) and instructions (callgrind),
# with those the dynamic loader runs before main (mapping, relocating). DATA, when given, gets
# "name median over" lines (seconds). CHOP defaults to build/release/chop. The load average
# is printed before and after: measure when it is low.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
CHOP=${1:-$ROOT/build/release/chop}
ROUNDS=${2:-20}
DATA=${3:-}
HOME_EX=$ROOT/examples/home
command -v hyperfine >/dev/null && command -v jq >/dev/null || { echo "startup.sh: needs hyperfine and jq (apt-get install hyperfine jq)" >&2; exit 1; }
WORK=$(mktemp -d /tmp/chop-startup-XXXXXX)
trap 'rm -rf "$WORK"' EXIT

names=(true version plan plan_priorities)
labels=("/bin/true" "chop --version" "chop plan (home)" "chop plan --priorities --schedule (home)")
cmds=("/bin/true"
  "$CHOP --version"
  "$CHOP plan $HOME_EX/domain.jshop $HOME_EX/problem.jshop"
  "$CHOP plan $HOME_EX/domain.jshop $HOME_EX/problem.jshop --priorities $HOME_EX/home.priorities --schedule")
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)" >&2
for ((r = 0; r < ROUNDS; r++)); do
  for i in "${!names[@]}"; do
    hyperfine -N --warmup 2 --runs 10 --style none --export-json "$WORK/$r.${names[$i]}.json" "${cmds[$i]}" >/dev/null 2>&1
    jq -r '.results[0].times[]' "$WORK/$r.${names[$i]}.json" >>"$WORK/${names[$i]}.all"
    jq -r '.results[0].median' "$WORK/$r.${names[$i]}.json" >>"$WORK/${names[$i]}.rounds"
  done
done
echo "load average after:  $(cut -d' ' -f1-3 /proc/loadavg)" >&2
median() { sort -g | awk '{v[NR]=$1} END{printf "%.6f", (NR%2)?v[(NR+1)/2]:(v[NR/2]+v[NR/2+1])/2}'; }
ms() { awk -v t="$1" 'BEGIN{printf "%.2f ms", t*1000}'; }
perf_ok=0
command -v perf >/dev/null && perf stat -e task-clock true >/dev/null 2>&1 && perf_ok=1
echo "| command | wall, median of $((ROUNDS * 10)) | over /bin/true, median of $ROUNDS rounds | processor time | page faults | instructions | of them in the dynamic loader at start |"
echo "|---|---:|---:|---:|---:|---:|---:|"
[[ -n $DATA ]] && : >"$DATA"
for i in "${!names[@]}"; do
  n=${names[$i]}
  med=$(median <"$WORK/$n.all")
  over=$(paste "$WORK/$n.rounds" "$WORK/true.rounds" | awk '{print $1-$2}' | median)
  [[ -n $DATA ]] && echo "$n $med $over" >>"$DATA"
  cpu="–" faults="–" instr="–" loader="–"
  if ((perf_ok)); then
    # shellcheck disable=SC2086
    read -r cpu faults < <(perf stat -r 200 -x, -e task-clock,page-faults ${cmds[$i]} 2>&1 >/dev/null |
      awk -F, '$3=="task-clock"{t=$1} $3=="page-faults"{p=$1} END{printf "%.2f_ms %d\n", t, p}')
    cpu=${cpu/_/ }
  fi
  if command -v valgrind >/dev/null; then
    # shellcheck disable=SC2086
    valgrind --tool=callgrind --callgrind-out-file="$WORK/cg" ${cmds[$i]} >/dev/null 2>&1
    read -r instr loader < <(callgrind_annotate --inclusive=yes "$WORK/cg" 2>/dev/null | awk '
      /PROGRAM TOTALS/{gsub(",","",$1); tot=$1} /rtld.c:_dl_start /{gsub(",","",$1); ld=$1}
      END{printf "%d %d\n", tot, ld}')
  fi
  echo "| ${labels[$i]} | $(ms "$med") | $(ms "$over") | $cpu | $faults | $instr | $loader |"
done
