"""`chop serve --journal` with several robots under SIGKILL: examples/carehome's robots each
have a worker of their own (a robot credential: it claims `{"robot": NAME}` and reports
its own actions), a caregiver's client submits requests and reports world changes, and the
server is killed at random moments and started again on the same journal, KILLS times.
Every caller retries its call, with the same Idempotency-Key, until it is answered.

Checked: every acknowledged request (its id and task) and every acknowledged outcome (done
or failed, by the robot that ran it) is in the journal (lost 0); one journal line per key
and one submit per acknowledged request (applied twice 0); no action was leased to two
robots (the workers' view and the journal's `next` lines); the journal of the last, clean
stop is plain JSON lines; `chop run --journal` replays it to the schedule the server had.

  fleet_crash_test.py [--https] [--kills N] [--submits N] [--robots 2|3]

The CTest run (serve.crash_fleet) is short; bench/serve_fleet_crash.sh runs it with 200
kills and more."""
import argparse
import collections
import http.client
import json
import os
import random
import subprocess
import sys
import threading
import time

from serve_support import TOOL, Server, carehome_args, make_certificate, new_credential, report, tempdir

TASKS = ("(switch_on tv)", "(switch_on radio)", "(clean room1)", "(bring glasses ben)", "(bring tea anna)")
ROBOTS = ("r1", "r2", "r3")


class Restarting:
    """The server, killed and started again by kill_loop(); callers wait for its next life."""

    def __init__(self, https, robots):
        self.dir = tempdir()
        self.journal = os.path.join(self.dir, "journal")
        self.tokens = os.path.join(self.dir, "tokens")
        self.token = {r: new_credential(self.tokens, "robot", r) for r in robots}
        self.token["caregiver"] = new_credential(self.tokens, "caregiver", "nurse")
        self.tls = make_certificate(self.dir) if https else None
        self.cv = threading.Condition()
        self.life = 0
        self.calls = 0
        self.retries = 0
        self.server = self._start()

    def _start(self):
        return Server(self.dir, journal=self.journal, tokens=self.tokens, tls=self.tls, problem=carehome_args())

    def kill_loop(self, kills, rng, stop):
        done = 0
        while done < kills and not stop.is_set():
            time.sleep(rng.uniform(0.005, 0.08))
            self.server.proc.kill()
            self.server.proc.wait()
            done += 1
            with self.cv:
                self.server.kill()
                self.server = self._start()
                self.life += 1
                self.cv.notify_all()
        return done

    def call(self, who, method, path, body=None, key=None):
        """The call as `who` (a robot's name or "caregiver"), retried in the server's next
        life until it is answered."""
        while True:
            with self.cv:
                server, life = self.server, self.life
                self.calls += 1
            try:
                status, _, reply = server.call(method, path, body, token=self.token[who],
                                               headers={"Idempotency-Key": key} if key else None, timeout=10)
                if status >= 500:
                    raise AssertionError(f"{method} {path}: {status} {reply}")
                return status, reply
            except (ConnectionError, OSError, TimeoutError, http.client.HTTPException):
                with self.cv:
                    self.retries += 1
                    self.cv.wait_for(lambda: self.life != life, timeout=30)


def caregiver(srv, submits, acked, errors):
    try:
        for i in range(submits):
            key = f"s{i}"
            task = TASKS[i % len(TASKS)]
            status, reply = srv.call("caregiver", "POST", "/requests", {"task": task}, key=key)
            assert status in (200, 201), (status, reply)
            acked[key] = (reply["id"], task)
            if i % 10 == 9:  # the lounge gets dirty now and then: a world change of the caregiver's
                status, reply = srv.call("caregiver", "POST", "/world", {"add": ["(dirty lounge)"]}, key=f"w{i}")
                assert status == 200, (status, reply)
            time.sleep(0.01)
    except Exception as e:  # noqa: BLE001 - reported by main()
        errors.append(f"caregiver: {e!r}")


def worker(srv, robot, leased, outcomes, stop, errors):
    """One robot's worker: claims its own actions, reports each done (every fifth failed)."""
    try:
        n = 0
        while not stop.is_set():
            status, a = srv.call(robot, "POST", "/actions/next", {"robot": robot})
            if status == 204:
                time.sleep(0.005)
                continue
            assert status == 200, (status, a)
            assert a["robot"] == robot, f"{robot} was given {a}"
            with srv.cv:
                other = leased.setdefault(a["id"], robot)
            if other != robot:
                errors.append(f"action {a['id']} leased to {other} and {robot}")
            n += 1
            outcome = "failed" if n % 5 == 0 else "done"
            body = {"why": "slipped"} if outcome == "failed" else None
            status, reply = srv.call(robot, "POST", f"/actions/{a['id']}/{outcome}", body, key=f"{outcome}-{a['id']}")
            if status == 409:  # its lease ran out while the server was down: failed by the server
                continue
            assert status == 200, (status, reply)
            outcomes[a["id"]] = (outcome, robot)
    except Exception as e:  # noqa: BLE001 - reported by main()
        errors.append(f"worker {robot}: {e!r}")


def idle(srv):
    s = srv.call("caregiver", "GET", "/schedule")[1]
    return s["unfinished"] == 0


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--https", action="store_true")
    p.add_argument("--kills", type=int, default=int(os.environ.get("CHOP_FLEET_KILLS", "20")))
    p.add_argument("--submits", type=int, default=int(os.environ.get("CHOP_FLEET_SUBMITS", "40")))
    p.add_argument("--robots", type=int, default=3, choices=(2, 3))
    p.add_argument("--seed", type=int, default=int(os.environ.get("CHOP_CRASH_SEED", "22")))
    a = p.parse_args()
    t0 = time.time()
    rng = random.Random(a.seed)
    robots = ROBOTS[:a.robots]  # with two workers, r3 never asks: its requests wait, and the lease rule is not at stake
    srv = Restarting(a.https, robots)
    acked, leased, outcomes, errors = {}, {}, {}, []
    stop, never = threading.Event(), threading.Event()
    giver = threading.Thread(target=caregiver, args=(srv, a.submits, acked, errors))
    workers = [threading.Thread(target=worker, args=(srv, r, leased, outcomes, stop, errors)) for r in robots]
    for t in [giver] + workers:
        t.start()
    kills = srv.kill_loop(a.kills, rng, never)
    giver.join()
    # Let the robots finish what they can (requests only r3 could serve wait with two workers).
    deadline = time.time() + 60
    while time.time() < deadline and not errors:
        if idle(srv) or a.robots == 2:
            break
        time.sleep(0.1)
    stop.set()
    for t in workers:
        t.join()
    state = srv.call("caregiver", "GET", "/schedule")[1]
    srv.server.stop()

    failures = list(errors)
    with open(srv.journal, "rb") as f:
        raw = f.read()
    if b"\0" in raw:
        failures.append("the journal of a clean stop still has the zeros written ahead")
    lines = [json.loads(x) for x in raw.decode().splitlines()]
    submits = {x["key"]: (x["id"], x["task"]) for x in lines if x["op"] == "submit"}
    lost_requests = [k for k, v in acked.items() if submits.get(k) != v]
    twice_requests = sum(x["op"] == "submit" for x in lines) - a.submits
    keys = collections.Counter(x["key"] for x in lines if x.get("key"))
    twice_keys = [k for k, n in keys.items() if n > 1]
    reported = {x["action"]: (x["op"], x.get("robot")) for x in lines if x["op"] in ("done", "failed") and x.get("key")}
    lost_outcomes = sorted(i for i, o in outcomes.items() if reported.get(i) != o)
    given = collections.defaultdict(set)
    for x in lines:
        if x["op"] == "next" and x["action"]:
            given[x["action"]].add(x["robot"])
    two_robots = sorted(i for i, r in given.items() if len(r) > 1)
    if len(acked) != a.submits:
        failures.append(f"{len(acked)} of {a.submits} submits acknowledged")
    if lost_requests or lost_outcomes:
        failures.append(f"lost: requests {lost_requests[:5]}, outcomes {lost_outcomes[:5]}")
    if twice_requests or twice_keys:
        failures.append(f"applied twice: {twice_requests} requests, keys {twice_keys[:5]}")
    if two_robots:
        failures.append(f"actions leased to two robots in the journal: {two_robots[:5]}")
    if kills < a.kills:
        failures.append(f"only {kills} kills")
    per_robot = collections.Counter(r for _, r in outcomes.values())
    if a.robots == 3 and len(per_robot) < 2:
        failures.append(f"the work went to one robot only: {dict(per_robot)}")
    replay = subprocess.run([TOOL, "run", *carehome_args(), "--journal", srv.journal, "--format", "json"], capture_output=True, text=True)
    if replay.returncode not in (0, 1) or not replay.stdout:  # 1: some request was impossible
        failures.append("chop run --journal: " + replay.stderr)
    else:
        replayed = json.loads(replay.stdout)["schedules"][0]["requests"]
        keys_ = ("request", "task", "status", "start", "finish")
        # Unfinished requests' times are a forecast: compared are the status, and the times of the others.
        row = lambda r: tuple(r[k] for k in (keys_ if r["status"] in ("done", "impossible", "cancelled") else keys_[:3]))
        if [row(r) for r in replayed] != [row(r) for r in state["rows"]]:
            diff = [(x, y) for x, y in zip(map(row, replayed), map(row, state["rows"])) if x != y]
            failures.append(f"chop run --journal gives another schedule than the server had: {diff[:3]}")
    print(f"fleet crash test ({'HTTPS' if a.https else 'HTTP'}): {kills} kills (SIGKILL), {len(robots)} robot workers and a caregiver, "
          f"{srv.calls} calls, {srv.retries} retried; {len(acked)} requests and {len(outcomes)} outcomes acknowledged "
          f"({', '.join(f'{r} {n}' for r, n in sorted(per_robot.items()))}), {len(lines)} journal lines, {state['done']} done, "
          f"{state['impossible']} impossible, {state['unfinished']} unfinished; lost {len(lost_requests) + len(lost_outcomes)}, "
          f"applied twice {max(0, twice_requests) + len(twice_keys)}, leased to two robots {len(two_robots)}; {time.time() - t0:.1f} s", flush=True)
    return report(failures)


if __name__ == "__main__":
    sys.exit(main())
