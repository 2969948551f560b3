#!/usr/bin/env bash
# bench/ipc/compare.sh: chop against HyperTensioN on a copy of the HTN competition's problems.
#
# usage: bench/ipc/compare.sh [--limit SECONDS] [--repeat N] [--only REGEX] [--chop PATH]
#                             [--ruby PATH] [--out DIR] DIR HYPERTENSION_DIR
#
# DIR holds one folder per domain with its HDDL domain and problem files (as for
# bench/ipc/run.sh); HYPERTENSION_DIR is a checkout of HyperTensioN (the folder with
# Hype.rb). Neither is part of this repository: the user supplies both.
#
# For every problem, one after another (never in parallel), each planner N times:
#   chop plan DOMAIN PROBLEM --format ipc --time-limit SECONDS
#   ruby --disable=all Hype.rb DOMAIN PROBLEM typredicate pullup dejavu run
# (the second is how HyperTensioN ran in the 2020 competition, see its docs/IPC.md),
# each under the same wall-clock limit (timeout SECONDS), the time of each being the wall
# time of the whole process, the median of the N runs. chop's plan is checked with
# `chop validate`; a plan that fails the check counts as unsolved. HyperTensioN counts as
# solved when it exits 0 and prints a `==>` plan block; its plan is also given to
# `chop validate` (column ht-valid) for information only.
#
# Prints: domain, problem, chop seconds, HyperTensioN seconds, ratio (chop / HT), who
# solved (both, chop, ht, none), whether chop validate accepts HyperTensioN's plan and
# HyperTensioN's result (solved, no-plan, timeout, error: its message is in OUT); then the totals: solved by each, chop faster on how many
# of those both solved, the median ratio, and the load average at start and end.
# --only REGEX keeps the problems whose "domain/problem" matches (e.g. to repeat the close
# cases). Plans and messages stay in OUT (default a temporary folder, printed at the end).
set -euo pipefail

LIMIT=30 REPEAT=1 ONLY= CHOP= RUBY=ruby OUT=
while (($#)); do
  case $1 in
    --limit) LIMIT=$2; shift ;;
    --repeat) REPEAT=$2; shift ;;
    --only) ONLY=$2; shift ;;
    --chop) CHOP=$2; shift ;;
    --ruby) RUBY=$2; shift ;;
    --out) OUT=$2; shift ;;
    -h|--help) sed -n '2,29p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench/ipc/compare.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
  shift
done
usage="usage: bench/ipc/compare.sh [--limit S] [--repeat N] [--only REGEX] [--chop PATH] [--ruby PATH] [--out DIR] DIR HYPERTENSION_DIR"
if (($# != 2)); then echo "$usage" >&2; exit 2; fi
[[ -d $1 ]] || { echo "bench/ipc/compare.sh: '$1' is not a folder of domain folders" >&2; exit 2; }
[[ -f $2/Hype.rb ]] || { echo "bench/ipc/compare.sh: no Hype.rb in '$2' (give the HyperTensioN checkout)" >&2; exit 2; }
SET=$(cd "$1" && pwd)
HT=$(cd "$2" && pwd)
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ -z $CHOP ]]; then
  for c in "$ROOT/build/release/chop" "$ROOT/build-bench/chop"; do [[ -x $c ]] && { CHOP=$c; break; }; done
fi
[[ -n $CHOP && -x $CHOP ]] || { echo "bench/ipc/compare.sh: no chop binary (build chop_tool, or pass --chop PATH)" >&2; exit 2; }
command -v "$RUBY" >/dev/null || { echo "bench/ipc/compare.sh: no '$RUBY' (HyperTensioN needs Ruby; pass --ruby PATH)" >&2; exit 2; }
[[ -n $OUT ]] || OUT=$(mktemp -d /tmp/chop-vs-ht.XXXXXX)
mkdir -p "$OUT"

is_problem() { grep -qi '(problem' "$1"; }

# The domain file for problem $2 in folder $1 (the same rule as bench/ipc/run.sh).
domain_for() {
  local dir=$1 prob=$2 base f
  base=${prob%.hddl}
  if [[ -f $dir/$base-domain.hddl ]]; then echo "$dir/$base-domain.hddl"; return; fi
  if [[ -f $dir/domain.hddl ]]; then echo "$dir/domain.hddl"; return; fi
  for f in "$dir"/*.hddl; do is_problem "$f" || { echo "$f"; return; }; done
}

# Runs "$@" under the limit with stdout to $OUT_FILE, stderr to $ERR_FILE; sets SECS and CODE.
timed() {
  local start
  start=$(date +%s.%N)
  set +e
  timeout -k 2 "$LIMIT" "$@" >"$OUT_FILE" 2>"$ERR_FILE"
  CODE=$?
  set -e
  SECS=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {printf "%.3f", b - a}')
}

# The median of the numbers given as arguments, or "-".
median_of() {
  (($#)) || { echo -; return; }
  printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {printf "%.3f", (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'
}

# chop on one problem, $REPEAT times: sets CHOP_SECS (median) and CHOP_OK (1 if every run
# found a plan that chop validate accepts).
run_chop() {
  local domain=$1 prob=$2 key=$3 i times=()
  CHOP_OK=1
  for ((i = 0; i < REPEAT; i++)); do
    OUT_FILE=$key.chop.ipc ERR_FILE=$key.chop.err
    timed "$CHOP" plan "$domain" "$prob" --format ipc --time-limit "$LIMIT"
    times+=("$SECS")
    if ((CODE != 0)) || ! "$CHOP" validate "$domain" "$prob" "$key.chop.ipc" >"$key.chop.validate" 2>&1; then CHOP_OK=0; fi
  done
  CHOP_SECS=$(median_of "${times[@]}")
}

# HyperTensioN on one problem, $REPEAT times: sets HT_SECS, HT_OK and HT_VALID.
run_ht() {
  local domain=$1 prob=$2 key=$3 i times=()
  HT_OK=1 HT_VALID=- HT_RESULT=solved
  for ((i = 0; i < REPEAT; i++)); do
    OUT_FILE=$key.ht.out ERR_FILE=$key.ht.err
    (cd "$HT" && timed "$RUBY" --disable=all Hype.rb "$domain" "$prob" typredicate pullup dejavu run; echo "$SECS $CODE" >"$key.ht.time")
    read -r SECS CODE <"$key.ht.time"
    times+=("$SECS")
    if ((CODE == 124 || CODE == 137)); then HT_OK=0 HT_RESULT=timeout
    elif grep -q '^Planning failed' "$key.ht.out" "$key.ht.err"; then HT_OK=0 HT_RESULT=no-plan
    elif ((CODE != 0)) || ! grep -q '^==>' "$key.ht.out"; then HT_OK=0 HT_RESULT=error
    fi
  done
  HT_SECS=$(median_of "${times[@]}")
  if ((HT_OK)); then
    sed -n '/^==>/,/^<==/p' "$key.ht.out" >"$key.ht.ipc"
    if "$CHOP" validate "$domain" "$prob" "$key.ht.ipc" >"$key.ht.validate" 2>&1; then HT_VALID=yes; else HT_VALID=no; fi
  fi
}

echo "chop: $CHOP ($(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')); HyperTensioN: $HT; $($RUBY --version)"
echo "set: $SET, limit ${LIMIT}s, median of $REPEAT run(s) each, wall time of the whole process"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg), cores: $(nproc)"
printf '%-22s %-26s %8s %8s %8s %-6s %-8s %-8s\n' domain problem chop-s ht-s ratio solved ht-valid ht-result
TOTAL=0 CHOP_SOLVED=0 HT_SOLVED=0 BOTH=0 CHOP_FASTER=0
RATIOS=()
for dir in "$SET"/*/; do
  dir=${dir%/}
  dom=$(basename "$dir")
  for prob in "$dir"/*.hddl; do
    if ! { [[ -f $prob ]] && is_problem "$prob"; }; then continue; fi
    p=$(basename "$prob" .hddl)
    if [[ -n $ONLY ]] && ! [[ $dom/$p =~ $ONLY ]]; then continue; fi
    domain=$(domain_for "$dir" "$p.hddl")
    [[ -n $domain ]] || { printf '%-22s %-26s no domain file\n' "$dom" "$p"; continue; }
    key="$OUT/$dom.$p"
    TOTAL=$((TOTAL + 1))
    run_chop "$domain" "$prob" "$key"
    run_ht "$domain" "$prob" "$key"
    ((CHOP_OK)) && CHOP_SOLVED=$((CHOP_SOLVED + 1))
    ((HT_OK)) && HT_SOLVED=$((HT_SOLVED + 1))
    ratio=-
    if ((CHOP_OK && HT_OK)); then
      solved=both BOTH=$((BOTH + 1))
      ratio=$(awk -v c="$CHOP_SECS" -v h="$HT_SECS" 'BEGIN {printf "%.2f", c / h}')
      RATIOS+=("$ratio")
      if awk -v c="$CHOP_SECS" -v h="$HT_SECS" 'BEGIN {exit !(c < h)}'; then CHOP_FASTER=$((CHOP_FASTER + 1)); fi
    elif ((CHOP_OK)); then solved=chop
    elif ((HT_OK)); then solved=ht
    else solved=none
    fi
    ((CHOP_OK)) || CHOP_SECS="$CHOP_SECS!"
    ((HT_OK)) || HT_SECS="$HT_SECS!"
    printf '%-22s %-26s %8s %8s %8s %-6s %-8s %-8s\n' "$dom" "$p" "$CHOP_SECS" "$HT_SECS" "$ratio" "$solved" "$HT_VALID" "$HT_RESULT"
  done
done
echo
echo "total: $TOTAL problems; solved by chop: $CHOP_SOLVED (each plan accepted by chop validate), by HyperTensioN: $HT_SOLVED"
echo "both solved: $BOTH; chop faster on $CHOP_FASTER of them; median ratio chop/HT: $(median_of "${RATIOS[@]}")"
echo "(a time with ! is a run that did not solve: timeout, failure or error; see OUT)"
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "plans and messages: $OUT"
