#!/usr/bin/env bash
# bench/jshop2/build.sh SRC OUT: builds the fastest fair JSHOP2 1.0.3 to compare chop with
# (../shared/reference/anchors.md): the source folder SRC (mas-group/jshop2 at commit 9a37fb8,
# e.g. `git archive 9a37fb8 | tar -x -C SRC`) copied to OUT, the search's step records for the
# GUI removed (every PlanStepInfo made and listed, and the hand-over of the list to JSHOP2GUI),
# the generated problem waiting for its solver thread with join() instead of polling every
# 500 ms, compiled with ANTLR 2 (Debian `antlr`) and OpenJDK into OUT/classes, with
# bench/jshop2/PrintPlans.java. The plans are unchanged. bench/run --jshop2 OUT uses it.
# Nothing of JSHOP2 goes into chop's repository: keep SRC and OUT outside it.
set -euo pipefail
[[ $# -eq 2 ]] || { sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
SRC=$(cd "$1" && pwd) OUT=$2
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ANTLR=${ANTLR_JAR:-/usr/share/java/antlr.jar}
[[ -f $SRC/src/JSHOP2/JSHOP2.java ]] || { echo "build.sh: $SRC/src/JSHOP2/JSHOP2.java not found" >&2; exit 1; }
[[ -f $ANTLR ]] || { echo "build.sh: $ANTLR not found (apt-get install antlr)" >&2; exit 1; }
command -v javac >/dev/null || { echo "build.sh: javac not found (apt-get install openjdk-17-jdk-headless)" >&2; exit 1; }

rm -rf "$OUT"; mkdir -p "$OUT/src" "$OUT/classes"
cp -r "$SRC/src/JSHOP2" "$OUT/src/"
J=$OUT/src/JSHOP2
# Each step record is a block from `newStep = new PlanStepInfo();` to `planStepList.add(newStep);`.
perl -0pi -e '
  s/\n[ \t]*(?:PlanStepInfo )?newStep = new PlanStepInfo\(\);.*?planStepList\.add\(newStep\);//gs;
  s/\n[ \t]*planStepList = new ArrayList<PlanStepInfo>\(\);//g;
  s/\n[ \t]*JSHOP2GUI\.set(?:PlanStepList|NumPlans)\([^;]*\);//g;
' "$J/JSHOP2.java"
perl -0pi -e '
  s/"\\t\\t\\twhile \(thread\.isAlive\(\)\)" \+ endl;\n[ \t]*s \+= "\\t\\t\\t\\tThread\.sleep\(500\);" \+ endl;/"\\t\\t\\tthread.join();" + endl;/
' "$J/InternalDomain.java"
# The edits must all have applied: none of what they remove is left.
if grep -q 'new PlanStepInfo\|planStepList\.add\|JSHOP2GUI\.set' "$J/JSHOP2.java" || grep -q 'Thread.sleep(500)' "$J/InternalDomain.java"; then
  echo "build.sh: this JSHOP2 source is not the one expected (commit 9a37fb8): the step records could not be removed" >&2; exit 1
fi
javac -nowarn -encoding ISO-8859-1 -cp "$ANTLR" -d "$OUT/classes" "$J"/*.java "$HERE/PrintPlans.java" 2>"$OUT/javac.log" ||
  { cat "$OUT/javac.log" >&2; exit 1; }
ln -sf "$ANTLR" "$OUT/classes/antlr.jar"
echo "JSHOP2 (without the GUI step records) in $OUT/classes"
