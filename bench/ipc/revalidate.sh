#!/usr/bin/env bash
# bench/ipc/revalidate.sh: runs chop validate (strict and lenient) again on every plan of a
# bench/ipc/competition.sh run, with another chop binary, and rewrites those columns.
#
# usage: bench/ipc/revalidate.sh [--chop PATH] OUT NAME=DIR...
#
# OUT is the run's folder (results.tsv and the plans); NAME=DIR the same sets as the run
# (to find each plan's domain and problem files). The verifier's columns are kept: its
# verdict on a plan does not change. Lines that copy another problem's result are
# rewritten from that problem's line.
set -euo pipefail
CHOP=
while (($#)); do
  case $1 in
    --chop) CHOP=$2; shift ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
  shift
done
(($# >= 2)) && [[ -f $1/results.tsv ]] || { echo "usage: bench/ipc/revalidate.sh [--chop PATH] OUT NAME=DIR..." >&2; exit 2; }
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
[[ -n $CHOP ]] || CHOP=$ROOT/build/release/chop
[[ -x $CHOP ]] || { echo "bench/ipc/revalidate.sh: no chop binary '$CHOP'" >&2; exit 2; }
OUT=$1
shift
declare -A SETS
for spec in "$@"; do SETS[${spec%%=*}]=${spec#*=}; done

is_problem() { grep -qi '(problem' "$1"; }
domain_for() {
  local dir=$1 prob=$2 base f
  base=${prob%.*}
  if [[ -f $dir/$base-domain.hddl ]]; then echo "$dir/$base-domain.hddl"; return; fi
  if [[ -f $dir/domain.hddl ]]; then echo "$dir/domain.hddl"; return; fi
  for f in "$dir"/*.hddl; do [[ -f $f ]] && ! is_problem "$f" && { echo "$f"; return; }; done
}
validate() {
  set +e
  timeout -k 2 300 "$CHOP" validate -q "$@" >/dev/null 2>&1
  local code=$?
  set -e
  case $code in 0) echo true ;; 2) echo false ;; *) echo "error($code)" ;; esac
}

declare -A FIXED
tmp=$(mktemp)
while IFS=$'\t' read -r -a f; do
  if [[ ${f[0]} == set ]]; then (IFS=$'\t'; echo "${f[*]}") >>"$tmp"; continue; fi
  key="${f[0]}/${f[1]}/${f[2]}"
  if [[ ${f[4]} != - && -n ${FIXED[${f[4]}]:-} ]]; then
    IFS=$'\t' read -r -a o <<<"${FIXED[${f[4]}]}"
    f[15]=${o[15]} f[16]=${o[16]}
    [[ ${f[9]} == - ]] || { f[19]=${o[19]} f[20]=${o[20]}; }
  elif [[ ${f[4]} == - && -n ${SETS[${f[0]}]:-} ]]; then
    dir=${SETS[${f[0]}]}/${f[1]}
    prob=
    for ext in hddl pddl; do [[ -f $dir/${f[2]}.$ext ]] && prob=$dir/${f[2]}.$ext; done
    domain=$(domain_for "$dir" "$(basename "$prob")")
    stem="$OUT/${f[0]}/${f[1]}.${f[2]}"
    if [[ ${f[5]} == plan ]]; then f[15]=$(validate "$domain" "$prob" "$stem.chop.ipc"); f[16]=$(validate --lenient "$domain" "$prob" "$stem.chop.ipc"); fi
    if [[ ${f[9]} == plan ]]; then f[19]=$(validate "$domain" "$prob" "$stem.ht.ipc"); f[20]=$(validate --lenient "$domain" "$prob" "$stem.ht.ipc"); fi
    FIXED[$key]=$(IFS=$'\t'; echo "${f[*]}")
  fi
  (IFS=$'\t'; echo "${f[*]}") >>"$tmp"
done <"$OUT/results.tsv"
mv "$tmp" "$OUT/results.tsv"
echo "revalidated with $CHOP"
