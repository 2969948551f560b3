#!/usr/bin/env bash
# bench/ipc/run.sh: chop on a copy of the HTN competition's problems (HDDL), each plan checked.
#
# usage: bench/ipc/run.sh [--limit SECONDS] [--chop PATH] [--out DIR] [--flags "..."] DIR
#
# DIR holds one folder per domain, each with HDDL files: the domain (a file without
# `(problem`; `domain.hddl` if there are several, or `NAME-domain.hddl` for problem
# `NAME.hddl`) and its problems. The competition's files carry no licence to copy them,
# so none is in this repository: point DIR at a copy of your own (for example the
# total-order folder of github.com/panda-planner-dev/ipc2020-domains, flattened so that
# each domain folder holds its domain and problem files).
#
# For every problem, one after another (never in parallel, so times are not shared):
#   chop plan DOMAIN PROBLEM --format ipc --stats --time-limit SECONDS [FLAGS]
# then `chop validate DOMAIN PROBLEM PLAN` on the plan it printed. Prints a table
#   domain  problem  result  seconds  search  nodes  MiB
# where result is solved (plan found and valid), INVALID (found, rejected by validate),
# timeout, no-plan, input-error (with chop's first message in OUT/*.err), or crash;
# seconds is the wall time of the whole `chop plan` process (start, reading, search,
# writing), search, nodes and MiB chop's own --stats (search seconds, peak memory). Then totals: problems, solved, median time of the
# solved, and the solved count per domain. Plans and messages stay in OUT (default
# a temporary folder, printed at the end).
set -euo pipefail

LIMIT=30
CHOP=
OUT=
FLAGS=
while (($#)); do
  case $1 in
    --limit) LIMIT=$2; shift ;;
    --chop) CHOP=$2; shift ;;
    --out) OUT=$2; shift ;;
    --flags) FLAGS=$2; shift ;;
    -h|--help) sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench/ipc/run.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
  shift
done
if (($# != 1)) || [[ ! -d $1 ]]; then
  echo "usage: bench/ipc/run.sh [--limit SECONDS] [--chop PATH] [--out DIR] [--flags \"...\"] DIR (a folder of domain folders)" >&2
  exit 2
fi
SET=$(cd "$1" && pwd)
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ -z $CHOP ]]; then
  for c in "$ROOT/build/release/chop" "$ROOT/build-bench/chop"; do [[ -x $c ]] && { CHOP=$c; break; }; done
fi
[[ -n $CHOP && -x $CHOP ]] || { echo "bench/ipc/run.sh: no chop binary (build chop_tool, or pass --chop PATH)" >&2; exit 2; }
[[ -n $OUT ]] || OUT=$(mktemp -d /tmp/chop-ipc.XXXXXX)
mkdir -p "$OUT"

is_problem() { grep -qi '(problem' "$1"; }

# The domain file for problem $2 in folder $1.
domain_for() {
  local dir=$1 prob=$2 base
  base=${prob%.hddl}
  if [[ -f $dir/$base-domain.hddl ]]; then echo "$dir/$base-domain.hddl"; return; fi
  if [[ -f $dir/domain.hddl ]]; then echo "$dir/domain.hddl"; return; fi
  local f
  for f in "$dir"/*.hddl; do is_problem "$f" || { echo "$f"; return; }; done
}

# The first number after "LABEL: " in a --stats file, or "-".
stat_of() { local v; v=$(sed -n "s/^$2: \([0-9.]*\).*/\1/p" "$1" | head -1); echo "${v:--}"; }

echo "chop: $CHOP ($(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?'))"
echo "set: $SET, limit ${LIMIT}s, flags: ${FLAGS:-(defaults)}"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg), cores: $(nproc)"
printf '%-28s %-28s %-12s %8s %8s %10s %8s\n' domain problem result seconds search nodes MiB
declare -A SOLVED_IN TOTAL_IN
SOLVED_TIMES=() SEARCH_TIMES=()
TOTAL=0 SOLVED=0 INVALID=0
for dir in "$SET"/*/; do
  dir=${dir%/}
  dom=$(basename "$dir")
  for prob in "$dir"/*.hddl; do
    if ! { [[ -f $prob ]] && is_problem "$prob"; }; then continue; fi
    p=$(basename "$prob")
    domain=$(domain_for "$dir" "$p")
    [[ -n $domain ]] || { printf '%-28s %-28s %-12s\n' "$dom" "$p" no-domain; continue; }
    key="$OUT/$dom.${p%.hddl}"
    TOTAL=$((TOTAL + 1)); TOTAL_IN[$dom]=$((${TOTAL_IN[$dom]:-0} + 1))
    start=$(date +%s.%N)
    set +e
    # shellcheck disable=SC2086  # FLAGS is a list of options
    timeout -k 5 $((${LIMIT%.*} * 2 + 10)) "$CHOP" plan "$domain" "$prob" --format ipc --stats --time-limit "$LIMIT" $FLAGS >"$key.ipc" 2>"$key.err"
    code=$?
    set -e
    secs=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.3f", b - a}')
    case $code in
      0)
        if "$CHOP" validate "$domain" "$prob" "$key.ipc" >"$key.validate" 2>&1; then
          result=solved SOLVED=$((SOLVED + 1)); SOLVED_IN[$dom]=$((${SOLVED_IN[$dom]:-0} + 1)); SOLVED_TIMES+=("$secs"); SEARCH_TIMES+=("$(stat_of "$key.err" time)")
        else
          result=INVALID INVALID=$((INVALID + 1))
        fi ;;
      1) result=no-plan ;;
      10|124|137) result=timeout ;;
      11|12) result=limit ;;
      20) result=input-error ;;
      *) result="crash($code)" ;;
    esac
    printf '%-28s %-28s %-12s %8.2f %8s %10s %8s\n' "$dom" "$p" "$result" "$secs" "$(stat_of "$key.err" time)" "$(stat_of "$key.err" nodes)" "$(stat_of "$key.err" 'peak memory')"
  done
done
# The median of the numbers given as arguments, or "-".
median_of() {
  (($#)) || { echo -; return; }
  printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {printf "%.4f", (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'
}
echo
echo "total: $TOTAL problems, $SOLVED solved (every plan accepted by chop validate), $INVALID invalid"
echo "median of the solved: $(median_of "${SOLVED_TIMES[@]}") s wall (the process), $(median_of "${SEARCH_TIMES[@]}") s search"
echo -n "solved per domain:"
for dom in $(printf '%s\n' "${!TOTAL_IN[@]}" | sort); do echo -n " $dom ${SOLVED_IN[$dom]:-0}/${TOTAL_IN[$dom]};"; done
echo
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "plans and messages: $OUT"
