#!/usr/bin/env bash
# bench/ipc/summary.sh: the tables of a bench/ipc/competition.sh run.
#
# usage: bench/ipc/summary.sh [--limit S] RESULTS.tsv
#
# Per set and domain: problems; how chop's runs ended (a plan; a plan the competition's
# verifier accepts in its strict mode; no plan with exit 1, a proof; no plan with exit
# 13, after pruning that can lose plans; the time limit; the memory limit); solved by
# chop (its plan accepted by the competition's
# verifier, pandaPIparser, in its strict mode) and by HyperTensioN (on the problems it
# ran: "HT run"; accepted in the
# verifier's lenient mode: it writes every name in lower case and '_' for '-', which
# only the lenient mode reads); the IPC agile score of each (a problem solved in t
# seconds scores 1 when t <= 1, else 1 - log(t)/log(S), S the run's time limit);
# on how many of those both solve chop was faster (whole process, wall clock); the
# largest peak memory (MiB) of each. Then the totals, how the unsolved runs ended, and
# the validators' agreement: on every plan of both planners, chop validate against
# pandaPIparser, strict against strict and lenient against lenient, with each
# disagreement listed.
set -euo pipefail
LIMIT=60
LIMIT_GIVEN=0
while (($#)); do
  case $1 in
    --limit) LIMIT=$2; LIMIT_GIVEN=1; shift ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) break ;;
  esac
  shift
done
(($# == 1)) && [[ -f $1 ]] || { echo "usage: bench/ipc/summary.sh [--limit S] RESULTS.tsv" >&2; exit 2; }
# The limit the run used, unless told.
if [[ $LIMIT_GIVEN == 0 && -f $(dirname "$1")/limit ]]; then LIMIT=$(cat "$(dirname "$1")/limit"); fi

awk -F'\t' -v limit="$LIMIT" '
function score(t) { if (t <= 1) return 1; if (t > limit) return 0; return 1 - log(t) / log(limit) }
function mib(k) { return k == "-" || k == "" ? 0 : k / 1024 }
NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
{
  set = $col["set"]; dom = $col["domain"]; key = set SUBSEP dom
  if (!(set in seen_set)) { seen_set[set] = 1; sets[++nsets] = set }
  if (!(key in seen_dom)) { seen_dom[key] = 1; doms[set, ++ndoms[set]] = dom }
  n[key]++
  cs = $col["chop_s"] + 0; hs = $col["ht_s"] + 0
  chop_ok = $col["chop"] == "plan" && $col["chop_pp"] == "true" && cs <= limit
  ht_ran = $col["ht"] != "-"
  ht_ok = $col["ht"] == "plan" && $col["ht_pp_lenient"] == "true" && hs <= limit
  if (ht_ran) { ht_any[set] = 1; hr[key]++ }
  # How the runs of chop ended: a plan, exit 1 (no plan exists: a proof), exit 13 (no plan
  # after pruning that can lose plans), the time limit, the memory limit.
  if ($col["chop"] == "plan") cplan[key]++
  else if ($col["chop"] == "no-plan") cnone[key]++
  else if ($col["chop"] == "incomplete") cinc[key]++
  else if ($col["chop"] == "timeout") ctime[key]++
  else if ($col["chop"] == "memory") cmemout[key]++
  if (chop_ok) { cn[key]++; csc[key] += score(cs) }
  if (ht_ok) { hn[key]++; hsc[key] += score(hs) }
  if (chop_ok && ht_ok) { both[key]++; if (cs < hs) faster[key]++ }
  if (ht_ok && !chop_ok) ht_only[key] = ht_only[key] " " $col["problem"]
  if ($col["chop"] == "plan" && $col["chop_pp"] != "true") unverified[set] = unverified[set] " " dom "/" $col["problem"] "(" $col["chop_pp"] ")"
  if (mib($col["chop_kib"]) > cmem[key]) cmem[key] = mib($col["chop_kib"])
  if (ht_ran && mib($col["ht_kib"]) > hmem[key]) hmem[key] = mib($col["ht_kib"])
  ends[set, "chop " $col["chop"]]++
  if (ht_ran) ends[set, "ht " $col["ht"]]++
  # Agreement of the validators, on every plan of both planners.
  for (who = 0; who < 2; who++) {
    p = who ? "ht" : "chop"
    if ($col[p] != "plan") continue
    plans[set]++
    pp = $col[p "_pp"]; ppl = $col[p "_pp_lenient"]; cv = $col[p "_cv"]; cvl = $col[p "_cv_lenient"]
    if (pp == cv) agree[set]++; else disagree[set] = disagree[set] "\n    strict  " p " " dom "/" $col["problem"] ": pandaPIparser " pp ", chop validate " cv
    if (ppl == cvl) agree_l[set]++; else disagree[set] = disagree[set] "\n    lenient " p " " dom "/" $col["problem"] ": pandaPIparser " ppl ", chop validate " cvl
  }
  if ($col["same_as"] != "-") same[set]++
  if ($col["load"] != "-" && $col["same_as"] == "-") { load_sum[set] += $col["load"]; load_n[set]++; if ($col["load"] > load_max[set]) load_max[set] = $col["load"] }
}
END {
  for (s = 1; s <= nsets; s++) {
    set = sets[s]
    printf "\n## %s (time limit %d s)\n\n", set, limit
    head = "| domain | problems | chop plans | verified (strict) | no plan, proved | no plan, not proved | timeouts | memory-outs | chop score | chop peak MiB |"
    rule = "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    if (set in ht_any) { head = head " HT run | HT solved | HT score | both | chop faster | HT peak MiB |"; rule = rule " ---: | ---: | ---: | ---: | ---: | ---: |" }
    print head; print rule
    T = TP = TC = TN = TI = TT = TM = TH = TR = TCS = THS = TB = TF = TCM = THM = 0
    for (d = 1; d <= ndoms[set]; d++) {
      dom = doms[set, d]; key = set SUBSEP dom
      printf "| %s | %d | %d | %d | %d | %d | %d | %d | %.2f | %.0f |", dom, n[key], cplan[key], cn[key], cnone[key], cinc[key], ctime[key], cmemout[key], csc[key], cmem[key]
      if (set in ht_any) {
        if (hr[key]) printf " %d | %d | %.2f | %d | %d | %.0f |", hr[key], hn[key], hsc[key], both[key], faster[key], hmem[key]
        else printf " 0 | - | - | - | - | - |"
      }
      printf "\n"
      T += n[key]; TP += cplan[key]; TC += cn[key]; TN += cnone[key]; TI += cinc[key]; TT += ctime[key]; TM += cmemout[key]
      TH += hn[key]; TR += hr[key]; TCS += csc[key]; THS += hsc[key]; TB += both[key]; TF += faster[key]
      if (cmem[key] > TCM) TCM = cmem[key]; if (hmem[key] > THM) THM = hmem[key]
    }
    printf "| **total** | %d | %d | %d | %d | %d | %d | %d | %.2f | %.0f |", T, TP, TC, TN, TI, TT, TM, TCS, TCM
    if (set in ht_any) printf " %d | %d | %.2f | %d | %d | %.0f |", TR, TH, THS, TB, TF, THM
    printf "\n"
    printf "\nruns that ended otherwise:"
    for (k in ends) { split(k, a, SUBSEP); if (a[1] == set && a[2] !~ / plan$/) printf " %s: %d;", a[2], ends[k] }
    printf "\n"
    if (set in ht_any) {
      printf "solved by HyperTensioN, not by chop:"
      for (d = 1; d <= ndoms[set]; d++) { key = set SUBSEP doms[set, d]; if (key in ht_only) printf " %s:%s;", doms[set, d], ht_only[key] }
      printf "\n"
    }
    if (set in unverified) printf "chop plans the strict verifier did not accept:%s\n", unverified[set]
    printf "validators on %d plans: chop validate agrees with pandaPIparser on %d strict, %d lenient%s\n", plans[set], agree[set], agree_l[set], (set in disagree) ? "; disagreements:" disagree[set] : ""
    if (same[set]) printf "%d problems have the files of a problem run before, and repeat its result\n", same[set]
    if (load_n[set]) printf "load average (1 min) at the start of each problem: mean %.1f, max %.1f\n", load_sum[set] / load_n[set], load_max[set]
  }
}' "$1"
