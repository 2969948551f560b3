#!/usr/bin/env bash
# The care-home morning, live: `chop serve` over HTTPS on examples/carehome (three robots),
# one worker process per robot, each with its robot's credential; a caregiver posts the
# morning's requests and Anna's fall with curl and a caregiver's token while the robots
# work. Prints the final schedule (which robot served each request) and checks it equals
# `chop run --journal` over this run's journal, and that the emergency went to a robot
# that can lift.
#   examples/carehome-live/run.sh [path/to/chop]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
care="$here/../carehome"
chop="${1:-$here/../../build/release/chop}"
work="$(mktemp -d)"
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; rm -rf "$work"' EXIT
files=("$care/domain.jshop" "$care/problem.jshop" --priorities "$care/carehome.priorities" --durations "$care/carehome.durations")

# The server's certificate (self-signed, for 127.0.0.1) and one credential per robot and a caregiver's.
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout "$work/key.pem" -out "$work/cert.pem" \
  -days 2 -subj "/CN=chop carehome" -addext "subjectAltName=IP:127.0.0.1" 2>/dev/null
for who in "robot r1" "robot r2" "robot r3" "caregiver nurse"; do
  set -- $who
  "$chop" serve --new-credential "$1" "$2" --tokens "$work/tokens" > "$work/$2.token" 2>/dev/null
done

"$chop" serve "${files[@]}" --port 0 --journal "$work/journal" --tokens "$work/tokens" \
  --tls-cert "$work/cert.pem" --tls-key "$work/key.pem" > "$work/server.out" &
server_pid=$!
pids+=("$server_pid")
for _ in $(seq 100); do grep -q listening "$work/server.out" 2>/dev/null && break; sleep 0.05; done
url="$(sed -n 's/^chop serve: listening on //p' "$work/server.out")"
echo "server: $url (journal $work/journal)"
auth="Authorization: Bearer $(cat "$work/nurse.token")"
get() { curl -sS --cacert "$work/cert.pem" -H "$auth" "$url$1"; }
post() { curl -sS --cacert "$work/cert.pem" -H "$auth" -H 'Content-Type: application/json' -X POST "$url$1" -d "$2"; echo; }

for r in r1 r2 r3; do
  extra=()
  [ "$r" = r2 ] && extra=(--empty-bucket)  # r2's first mopping fails: its bucket is empty
  python3 "$here/worker.py" --url "$url" --robot "$r" --token-file "$work/$r.token" --cacert "$work/cert.pem" --scale 0.05 "${extra[@]}" \
    > "$work/$r.out" 2>&1 &
  pids+=($!)
done

sleep 0.2; echo "+ Ben asks for tea"; post /requests '{"task": "(bring tea ben)"}'
sleep 0.2; echo "+ Anna is on the floor (sensors), emergency"
post /world '{"add": ["(on-floor anna)"]}'
post /requests '{"task": "(emergency_fall anna)"}'
sleep 0.1; echo "+ Carla wants the TV on and her book"
post /requests '{"task": "(switch_on tv)"}'
post /requests '{"task": "(bring book carla)"}'
sleep 0.2; echo "+ a spill in the lounge"
post /world '{"add": ["(dirty lounge)"]}'
post /requests '{"task": "(clean lounge)"}'
echo "+ the robots (GET /robots):"
get /robots > "$work/robots.json"
python3 - "$work/robots.json" <<'PY'
import json, sys
for r in json.load(open(sys.argv[1]))["robots"]:
    run = r["running"]["action"] if r["running"] else "idle"
    where = " ".join(a for a in r["atoms"] if a.startswith("(at "))
    print(f"  {r['name']}: {run:28} queue {len(r['queue'])}, requests {r['requests']}, {where}")
PY

# Wait until every request has finished.
for _ in $(seq 600); do get /schedule | grep -q '"unfinished":0' && break; sleep 0.1; done
get /schedule > "$work/live-schedule.json"
for p in "${pids[@]:1}"; do kill "$p"; done
kill -TERM "$server_pid"; wait "$server_pid" || true

echo
echo "final schedule (GET /schedule):"
python3 - "$work/live-schedule.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for r in s["rows"]:
    t = lambda x: "    -" if x is None else f"{x:5.2f}"
    print(f"  {r['request']}  {r['task']:24} {r['category']:10} {','.join(r['robots']) or '-':6} arrival {t(r['arrival'])} "
          f"start {t(r['start'])} finish {t(r['finish'])}  {r['status']}" + (f" ({r['reason']})" if r['reason'] else "")
          + (f", preempted {r['preemptions']}x" if r['preemptions'] else "") + (f", {r['failures']} failed" if r['failures'] else ""))
print(f"  {s['done']} done, {s['impossible']} impossible, {s['cancelled']} cancelled, {s['unfinished']} unfinished")
PY
status=0
"$chop" run "${files[@]}" --journal "$work/journal" --format json -o "$work/replay.json" || status=$?
[ "$status" -le 1 ] || { echo "chop run --journal failed ($status)"; exit 1; }  # 1: some request was impossible
python3 - "$work/live-schedule.json" "$work/replay.json" "$work/journal" <<'PY'
import json, sys
live = json.load(open(sys.argv[1]))
replay = json.load(open(sys.argv[2]))["schedules"][0]["requests"]
keys = ("request", "task", "status", "arrival", "start", "finish", "reason", "actions", "failures", "preemptions", "robots")
norm = lambda r: tuple(None if r.get(k) in (None, -1) else r.get(k) for k in keys)
if [norm(r) for r in live["rows"]] != [norm(r) for r in replay]:
    print("DIFFERENT: the live schedule and chop run --journal disagree")
    for a, b in zip(live["rows"], replay):
        if norm(a) != norm(b): print("  live  ", norm(a)); print("  replay", norm(b))
    sys.exit(1)
print(f"chop run --journal over this run's journal gives the same schedule ({len(replay)} requests, robots included)")
if live["unfinished"] or any(r["status"] == "impossible" and not r["reason"] for r in live["rows"]):
    print("some request did not end done or impossible with a reason"); sys.exit(1)
fall = next(r for r in live["rows"] if r["task"] == "(emergency_fall anna)")
if fall["status"] != "done" or not set(fall["robots"]) <= {"r1", "r3"}:
    print(f"the emergency was not done by a robot that can lift: {fall}"); sys.exit(1)
used = {r for row in live["rows"] for r in row["robots"]}
lines = [json.loads(x) for x in open(sys.argv[3])]
print(f"the emergency was done by {', '.join(fall['robots'])} (a robot that can lift); robots that worked: {', '.join(sorted(used))}; "
      f"{sum(x['op'] == 'next' for x in lines)} journaled 'next' lines, each naming its robot: {all('robot' in x for x in lines if x['op'] == 'next')}")
PY
grep -h "failed" "$work"/r?.out | head -3 || true
