#!/usr/bin/env bash
# bench/jshop2/prepare.sh CLASSES DIR DOMAIN PROBLEM [PLANS]: JSHOP2's preparation steps for one
# problem in the empty folder DIR (translate the domain, then the problem, to Java, and compile
# them), with the JSHOP2 of bench/jshop2/build.sh (its OUT/classes). PLANS is the planner's -r
# option: -r (first plan, the default), -ra (all) or -rN. Prints the problem's class name; the
# plan run (the part bench/run times) is then
#   java -Xss512m -Xmx8g -cp CLASSES:DIR PrintPlans CLASS
set -euo pipefail
[[ $# -ge 4 ]] || { sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
CLASSES=$(cd "$1" && pwd) DIR=$2 DOMAIN=$3 PROBLEM=$4 PLANS=${5:--r}
mkdir -p "$DIR"; DIR=$(cd "$DIR" && pwd)
CP=$CLASSES:$CLASSES/antlr.jar
cp "$DOMAIN" "$DIR/domain.jshop"; cp "$PROBLEM" "$DIR/problem.jshop"
cd "$DIR"
{ java -cp "$CP" JSHOP2.InternalDomain domain.jshop && java -cp "$CP" JSHOP2.InternalDomain "$PLANS" problem.jshop; } >translate.log 2>&1 ||
  { cat translate.log >&2; exit 1; }
class=$(grep -l 'public static LinkedList<Plan> getPlans()' ./*.java | head -1)
[[ -n $class ]] || { echo "prepare.sh: JSHOP2 wrote no problem class in $DIR" >&2; exit 1; }
javac -J-Xss512m -nowarn -cp "$CP" ./*.java >javac.log 2>&1 || { head -20 javac.log >&2; exit 1; }
class=${class#./}; echo "${class%.java}"
