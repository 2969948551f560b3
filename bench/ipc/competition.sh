#!/usr/bin/env bash
# bench/ipc/competition.sh: chop and HyperTensioN on whole HTN competition sets, every
# plan checked by the competition's verifier (pandaPIparser) and by chop validate, in
# its strict and its lenient mode.
#
# usage: bench/ipc/competition.sh [--limit S] [--memory-limit MIB] [--chop PATH]
#          [--hypertension DIR] [--ruby PATH] [--verifier PATH] [--out DIR]
#          [--only REGEX] [--chop-only NAME]... [--ht-from RESULTS] [--flags "..."]
#          NAME=DIR...
#
# Each NAME=DIR is a set: DIR holds one folder per domain (for example the
# total-order folder of github.com/panda-planner-dev/ipc2020-domains or of
# github.com/ipc2023-htn/ipc2023-domains), each with its domain and problem files
# (HDDL; a problem file holds `(problem`, and may end in .pddl). The domain of problem
# NAME.hddl is NAME-domain.hddl, else domain.hddl, else the folder's one other file.
# None of these files is in this repository: bring your own copies. HyperTensioN
# (--hypertension, a checkout of github.com/Maumagnaguagno/HyperTensioN) runs with
# Debian's ruby as in the competition, `Hype.rb -IPC DOMAIN PROBLEM typredicate pullup
# dejavu run`, in a scratch folder (it writes its compiled files beside the inputs);
# --chop-only NAME skips it on that set (chop's partial-order search on the
# partial-order sets). --ht-from RESULTS takes HyperTensioN's columns (its result,
# time, memory and the verdicts on its plans) from an earlier run's results.tsv instead
# of running it again (HyperTensioN is the same program; the report must say so). The
# verifier is pandaPIparser built from
# github.com/panda-planner-dev/pandaPIparser (Debian's flex, bison, gengetopt).
#
# One process at a time, never in parallel: per problem chop and HyperTensioN in turn,
# which one first alternating from problem to problem, each under the same wall-clock
# limit (default 60 s) and memory limit (default 8192 MiB: chop's --memory-limit;
# HyperTensioN's address space, with 2 GiB more for Ruby's stack). Times and peak
# memory are the whole process's, from /usr/bin/time. A problem whose domain and
# problem files are byte for byte those of a problem run before (IPC 2023 repeats most
# of IPC 2020's) is not run again: its line copies that result and names it.
#
# Results go to OUT/results.tsv, one line per problem (columns in its header), plans
# and messages to OUT/<set>/; a run stopped half-way continues where it stopped when
# started again with the same --out. bench/ipc/summary.sh OUT/results.tsv prints the
# tables: per domain, solved and IPC agile score of each planner, chop faster on how
# many of those both solve, peak memory, and the validators' agreement.
set -euo pipefail

LIMIT=60
MEMORY=8192
CHOP=
HT=
RUBY=ruby
VERIFIER=
OUT=
ONLY=
FLAGS=
CHOP_ONLY=()
HT_FROM=
while (($#)); do
  case $1 in
    --limit) LIMIT=$2; shift ;;
    --memory-limit) MEMORY=$2; shift ;;
    --chop) CHOP=$2; shift ;;
    --hypertension) HT=$2; shift ;;
    --ruby) RUBY=$2; shift ;;
    --verifier) VERIFIER=$2; shift ;;
    --out) OUT=$2; shift ;;
    --only) ONLY=$2; shift ;;
    --chop-only) CHOP_ONLY+=("$2"); shift ;;
    --ht-from) HT_FROM=$2; shift ;;
    --flags) FLAGS=$2; shift ;;
    -h|--help) sed -n '2,39p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "bench/ipc/competition.sh: unknown option '$1'" >&2; exit 2 ;;
    *) break ;;
  esac
  shift
done
(($#)) || { echo "usage: bench/ipc/competition.sh [options] NAME=DIR... (see --help)" >&2; exit 2; }
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
if [[ -z $CHOP ]]; then
  for c in "$ROOT/build/release/chop" "$ROOT/build-bench/chop"; do [[ -x $c ]] && { CHOP=$c; break; }; done
fi
[[ -n $CHOP && -x $CHOP ]] || { echo "bench/ipc/competition.sh: no chop binary (build chop_tool, or pass --chop PATH)" >&2; exit 2; }
[[ -n $VERIFIER && -x $VERIFIER ]] || { echo "bench/ipc/competition.sh: pass --verifier PATH (pandaPIparser)" >&2; exit 2; }
if [[ -n $HT ]]; then
  [[ -f $HT/Hype.rb ]] || { echo "bench/ipc/competition.sh: no Hype.rb in '$HT'" >&2; exit 2; }
  command -v "$RUBY" >/dev/null || { echo "bench/ipc/competition.sh: no '$RUBY' (HyperTensioN needs Ruby)" >&2; exit 2; }
  HT=$(cd "$HT" && pwd)
fi
[[ -x /usr/bin/time ]] || { echo "bench/ipc/competition.sh: needs /usr/bin/time (Debian package 'time')" >&2; exit 2; }
[[ -n $OUT ]] || OUT=$(mktemp -d /tmp/chop-competition.XXXXXX)
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
RESULTS=$OUT/results.tsv
COLUMNS_LINE="set	domain	problem	hash	same_as	chop	chop_s	chop_kib	chop_len	ht	ht_s	ht_kib	ht_len	chop_pp	chop_pp_lenient	chop_cv	chop_cv_lenient	ht_pp	ht_pp_lenient	ht_cv	ht_cv_lenient	load"
[[ -s $RESULTS ]] || echo "$COLUMNS_LINE" >"$RESULTS"
echo "$LIMIT" >"$OUT/limit"  # for bench/ipc/summary.sh

is_problem() { grep -qi '(problem' "$1"; }
domain_for() {
  local dir=$1 prob=$2 base f
  base=${prob%.*}
  if [[ -f $dir/$base-domain.hddl ]]; then echo "$dir/$base-domain.hddl"; return; fi
  if [[ -f $dir/domain.hddl ]]; then echo "$dir/domain.hddl"; return; fi
  for f in "$dir"/*.hddl; do [[ -f $f ]] && ! is_problem "$f" && { echo "$f"; return; }; done
}

# Runs "$@" under the limits; sets CODE, SECS (wall) and KIB (peak resident).
measure() {
  local out=$1 err=$2 tfile=$3
  shift 3
  set +e
  /usr/bin/time -f '%e %M' -o "$tfile" timeout -k 2 "$LIMIT" "$@" >"$out" 2>"$err"
  CODE=$?
  set -e
  read -r SECS KIB < <(tail -1 "$tfile" 2>/dev/null || echo "- -")
  [[ $SECS =~ ^[0-9.]+$ ]] || SECS=$LIMIT
  [[ $KIB =~ ^[0-9]+$ ]] || KIB=0
}

# The verifier on a plan: true, false, crash or timeout.
verify() {
  local domain=$1 prob=$2 plan=$3 log=$4
  shift 4
  set +e
  timeout -k 2 300 "$VERIFIER" -C "$@" --verify "$domain" "$prob" "$plan" >"$log" 2>&1
  local code=$?
  set -e
  if grep -q '^Plan verification result: true' "$log"; then echo true
  elif grep -q '^Plan verification result: false' "$log"; then echo false
  elif ((code == 124 || code == 137)); then echo timeout
  else echo crash
  fi
}
# chop validate on a plan: true, false or error(code).
validate() {
  local domain=$1 prob=$2 plan=$3 log=$4
  shift 4
  set +e
  timeout -k 2 300 "$CHOP" validate -q "$@" "$domain" "$prob" "$plan" >"$log" 2>&1
  local code=$?
  set -e
  case $code in 0) echo true ;; 2) echo false ;; *) echo "error($code)" ;; esac
}
plan_length() { sed -n '/^==>/,/^root/p' "$1" | grep -c '^[0-9]' || true; }

# The four verdicts on a plan file, tab-separated (pandaPIparser strict, lenient; chop validate strict, lenient).
verdicts() {
  local domain=$1 prob=$2 plan=$3 stem=$4
  printf '%s\t%s\t%s\t%s' "$(verify "$domain" "$prob" "$plan" "$stem.pp")" "$(verify "$domain" "$prob" "$plan" "$stem.pp-lenient" --lenient)" \
    "$(validate "$domain" "$prob" "$plan" "$stem.cv")" "$(validate "$domain" "$prob" "$plan" "$stem.cv-lenient" --lenient)"
}

run_chop() {
  local domain=$1 prob=$2 stem=$3
  # shellcheck disable=SC2086  # FLAGS is a list of options
  # The search stops itself a second before the limit, so that its statistics are written.
  measure "$stem.chop.ipc" "$stem.chop.err" "$stem.chop.time" "$CHOP" plan "$domain" "$prob" --format ipc --stats --time-limit "$((LIMIT - 1))" --memory-limit "$MEMORY" $FLAGS
  case $CODE in
    0) CHOP_RESULT=plan ;;
    1) CHOP_RESULT=no-plan ;;
    10|124|137) CHOP_RESULT=timeout ;;
    11|12) CHOP_RESULT=limit ;;
    13) CHOP_RESULT=incomplete ;;
    14) CHOP_RESULT=memory ;;
    20) CHOP_RESULT=input-error ;;
    *) CHOP_RESULT="crash($CODE)" ;;
  esac
  CHOP_S=$SECS CHOP_KIB=$KIB
  CHOP_LEN=- CHOP_V="-	-	-	-"
  if [[ $CHOP_RESULT == plan ]]; then
    CHOP_LEN=$(plan_length "$stem.chop.ipc")
    CHOP_V=$(verdicts "$domain" "$prob" "$stem.chop.ipc" "$stem.chop")
  fi
}

run_ht() {
  local domain=$1 prob=$2 stem=$3 work
  HT_RESULT=- HT_S=- HT_KIB=- HT_LEN=- HT_V="-	-	-	-"
  [[ $RUN_HT == 1 ]] || return 0
  if [[ -n $HT_FROM ]]; then
    local line
    line=$(awk -F'\t' -v k="$KEY" '$1 "/" $2 "/" $3 == k {print; exit}' "$HT_FROM")
    [[ -n $line ]] || return 0
    IFS=$'\t' read -r -a c <<<"$line"
    HT_RESULT=${c[9]} HT_S=${c[10]} HT_KIB=${c[11]} HT_LEN=${c[12]}
    HT_V="${c[17]}	${c[18]}	${c[19]}	${c[20]}"
    return 0
  fi
  [[ -n $HT ]] || return 0
  # A scratch folder: HyperTensioN writes its compiled domain and problem beside them,
  # and wants both files to end alike.
  work=$(mktemp -d "$OUT/ht-work.XXXXXX")
  cp "$domain" "$work/domain.hddl"
  cp "$prob" "$work/problem.hddl"
  local mem_kib=$(((MEMORY + 2048) * 1024))
  measure "$stem.ht.out" "$stem.ht.err" "$stem.ht.time" bash -c \
    "cd '$work' && ulimit -v $mem_kib && RUBY_THREAD_VM_STACK_SIZE=$((1 << 30)) exec '$RUBY' --disable=all -s '$HT/Hype.rb' -IPC domain.hddl problem.hddl typredicate pullup dejavu run"
  rm -rf "$work"
  if ((CODE == 124 || CODE == 137)); then HT_RESULT=timeout
  elif grep -q '^==>' "$stem.ht.out"; then HT_RESULT=plan
  elif grep -q 'Planning failed' "$stem.ht.out" "$stem.ht.err"; then HT_RESULT=no-plan
  elif grep -qi 'NoMemoryError\|failed to allocate memory\|stack level too deep' "$stem.ht.out" "$stem.ht.err"; then HT_RESULT=memory
  else HT_RESULT="error($CODE)"
  fi
  HT_S=$SECS HT_KIB=$KIB
  if [[ $HT_RESULT == plan ]]; then
    sed -n '/^==>/,/^<==/p' "$stem.ht.out" >"$stem.ht.ipc"
    HT_LEN=$(plan_length "$stem.ht.ipc")
    HT_V=$(verdicts "$domain" "$prob" "$stem.ht.ipc" "$stem.ht")
  fi
}

declare -A DONE HASHED
while IFS=$'\t' read -r set dom prob hash same rest; do
  [[ $set == set ]] && continue
  DONE["$set/$dom/$prob"]=1
  [[ $same == - ]] && HASHED[$hash]="$set/$dom/$prob"
done <"$RESULTS"

echo "chop: $CHOP ($(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo '?')); HyperTensioN: ${HT_FROM:+results of }${HT_FROM:-${HT:-not run}}; verifier: $VERIFIER"
echo "limit ${LIMIT}s and ${MEMORY} MiB per planner and problem; results: $RESULTS"
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg), cores: $(nproc)"
INDEX=0
for spec in "$@"; do
  name=${spec%%=*}
  dir=${spec#*=}
  [[ $name != "$spec" && -d $dir ]] || { echo "bench/ipc/competition.sh: expected NAME=DIR, found '$spec'" >&2; exit 2; }
  RUN_HT=1
  for c in "${CHOP_ONLY[@]}"; do [[ $c == "$name" ]] && RUN_HT=0; done
  mkdir -p "$OUT/$name"
  for ddir in "$dir"/*/; do
    ddir=${ddir%/}
    dom=$(basename "$ddir")
    for prob in "$ddir"/*.hddl "$ddir"/*.pddl; do
      [[ -f $prob ]] && is_problem "$prob" || continue
      p=$(basename "$prob")
      p=${p%.*}
      key="$name/$dom/$p"
      [[ -n $ONLY && ! $dom/$p =~ $ONLY ]] && continue
      [[ -n ${DONE[$key]:-} ]] && continue
      domain=$(domain_for "$ddir" "$(basename "$prob")")
      [[ -n $domain ]] || { echo "$key: no domain file" >&2; continue; }
      hash=$(cat "$domain" "$prob" | sha256sum | cut -c1-16)
      if [[ -n ${HASHED[$hash]:-} ]]; then
        # The same files as a problem run already: copy its result.
        line=$(awk -F'\t' -v k="${HASHED[$hash]}" '$1 "/" $2 "/" $3 == k {print; exit}' "$RESULTS")
        rest=$(cut -f6- <<<"$line")
        if [[ $RUN_HT == 0 ]]; then rest=$(awk -F'\t' 'BEGIN{OFS="\t"} {$5="-";$6="-";$7="-";$8="-";$13="-";$14="-";$15="-";$16="-"; print}' <<<"$rest"); fi
        printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$dom" "$p" "$hash" "${HASHED[$hash]}" "$rest" >>"$RESULTS"
        echo "$key: same files as ${HASHED[$hash]}"
        continue
      fi
      stem="$OUT/$name/$dom.$p"
      KEY=$key
      load=$(cut -d' ' -f1 /proc/loadavg)
      if ((INDEX % 2 == 0)); then
        run_chop "$domain" "$prob" "$stem"
        run_ht "$domain" "$prob" "$stem"
      else
        run_ht "$domain" "$prob" "$stem"
        run_chop "$domain" "$prob" "$stem"
      fi
      INDEX=$((INDEX + 1))
      printf '%s\t%s\t%s\t%s\t-\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$name" "$dom" "$p" "$hash" \
        "$CHOP_RESULT" "$CHOP_S" "$CHOP_KIB" "$CHOP_LEN" "$HT_RESULT" "$HT_S" "$HT_KIB" "$HT_LEN" "$CHOP_V" "$HT_V" "$load" >>"$RESULTS"
      HASHED[$hash]=$key
      printf '%-60s chop %-10s %7ss  ht %-10s %7ss  (load %s)\n' "$key" "$CHOP_RESULT" "$CHOP_S" "$HT_RESULT" "$HT_S" "$load"
    done
  done
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "results: $RESULTS (tables: bench/ipc/summary.sh $RESULTS)"
