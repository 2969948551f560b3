"""The group commit of `chop serve --journal` under SIGKILL: several clients submit at
once (so one fdatasync makes several calls' lines durable) while a robot claims and
finishes actions, and the server is killed at random moments and started again on the
same journal, KILLS times. Each client retries its call, with the same Idempotency-Key,
until it is answered, as crash_test.py's client does.

Checked: every acknowledged request (its id and task) and every acknowledged outcome is
in the journal (lost 0); one request per submit and one journal
line per key (applied twice 0); the journal left by the last, clean stop is plain JSON
lines; `chop run --journal` replays it to the state the server had."""
import collections
import http.client
import json
import os
import random
import subprocess
import sys
import threading
import time

from serve_support import report, TOOL, Server, home_args, tempdir

KILLS = int(os.environ.get("CHOP_CONCURRENT_KILLS", "60"))
CLIENTS = 8
SUBMITS = int(os.environ.get("CHOP_CONCURRENT_SUBMITS", "60"))  # per client
TASKS = ("(open_tv tv)", "(send_water person1)")


class Restarting:
    """The server, killed and started again by kill_loop(); clients wait for the next life."""

    def __init__(self):
        self.dir = tempdir()
        self.journal = os.path.join(self.dir, "journal")
        self.cv = threading.Condition()
        self.life = 0
        self.server = self._start()
        self.calls = 0
        self.retries = 0

    def _start(self):
        return Server(self.dir, journal=self.journal, token_file=os.path.join(self.dir, "token"))

    def kill_loop(self, kills, rng):
        done = 0
        while done < kills:
            time.sleep(rng.uniform(0.003, 0.06))
            self.server.proc.kill()
            self.server.proc.wait()
            done += 1
            with self.cv:
                self.server.kill()
                self.server = self._start()
                self.life += 1
                self.cv.notify_all()
        return done

    def call(self, method, path, body=None, key=None):
        """The call, retried in the server's next life until it is answered."""
        while True:
            with self.cv:
                server, life = self.server, self.life
                self.calls += 1
            try:
                status, _, reply = server.call(method, path, body, headers={"Idempotency-Key": key} if key else None, timeout=10)
                if status >= 500:
                    raise AssertionError(f"{method} {path}: {status} {reply}")
                return status, reply
            except (ConnectionError, OSError, TimeoutError, http.client.HTTPException):
                with self.cv:
                    self.retries += 1
                    self.cv.wait_for(lambda: self.life != life, timeout=30)


def submitter(srv, c, acked, errors):
    try:
        for i in range(SUBMITS):
            key = f"c{c}-s{i}"
            task = TASKS[(c + i) % 2]
            status, reply = srv.call("POST", "/requests", {"task": task}, key=key)
            assert status in (200, 201), (status, reply)
            acked[key] = (reply["id"], task)
    except Exception as e:  # noqa: BLE001 - reported by main()
        errors.append(f"client {c}: {e!r}")


def robot(srv, outcomes, stop, errors):
    try:
        while not stop.is_set():
            status, a = srv.call("POST", "/actions/next")
            if status == 204:
                time.sleep(0.002)
                continue
            assert status == 200, (status, a)
            status, reply = srv.call("POST", f"/actions/{a['id']}/done", key=f"done-{a['id']}")
            assert status == 200, (status, reply)
            outcomes.add(a["id"])
    except Exception as e:  # noqa: BLE001 - reported by main()
        errors.append(f"robot: {e!r}")


def main():
    t0 = time.time()
    rng = random.Random(int(os.environ.get("CHOP_CRASH_SEED", "12")))
    srv = Restarting()
    acked, outcomes, errors = {}, set(), []
    stop = threading.Event()
    clients = [threading.Thread(target=submitter, args=(srv, c, acked, errors)) for c in range(CLIENTS)]
    bot = threading.Thread(target=robot, args=(srv, outcomes, stop, errors))
    for t in clients + [bot]:
        t.start()
    kills = srv.kill_loop(KILLS, rng)
    for t in clients:
        t.join()
    stop.set()
    bot.join()
    state = srv.call("GET", "/schedule")[1]
    srv.server.stop()

    failures = list(errors)
    with open(srv.journal, "rb") as f:
        raw = f.read()
    if b"\0" in raw:
        failures.append("the journal of a clean stop still has the zeros written ahead")
    lines = [json.loads(x) for x in raw.decode().splitlines()]
    submits = {x["key"]: (x["id"], x["task"]) for x in lines if x["op"] == "submit"}
    lost_requests = [k for k, v in acked.items() if submits.get(k) != v]
    twice_requests = sum(x["op"] == "submit" for x in lines) - CLIENTS * SUBMITS
    keys = collections.Counter(x["key"] for x in lines if x.get("key"))
    twice_keys = [k for k, n in keys.items() if n > 1]
    journal_done = {x["action"] for x in lines if x["op"] == "done"}
    lost_outcomes = sorted(outcomes - journal_done)
    if len(acked) != CLIENTS * SUBMITS:
        failures.append(f"{len(acked)} of {CLIENTS * SUBMITS} submits acknowledged")
    if lost_requests or lost_outcomes:
        failures.append(f"lost: requests {lost_requests[:5]}, outcomes {lost_outcomes[:5]}")
    if twice_requests or twice_keys:
        failures.append(f"applied twice: {twice_requests} requests, keys {twice_keys[:5]}")
    if kills < KILLS:
        failures.append(f"only {kills} kills")
    replay = subprocess.run([TOOL, "run", *home_args(), "--journal", srv.journal, "--format", "json"], capture_output=True, text=True)
    replayed = json.loads(replay.stdout)["schedules"][0]["requests"] if replay.returncode in (0, 1) and replay.stdout else None
    # chop run exits 1 when some request was impossible, and only then.
    if replayed is None or replay.returncode != (1 if any(r["status"] == "impossible" for r in replayed) else 0):
        failures.append(f"chop run --journal: exit {replay.returncode} " + replay.stderr)
    else:
        if [(r["request"], r["task"], r["status"]) for r in replayed] != [(r["request"], r["task"], r["status"]) for r in state["rows"]]:
            failures.append("chop run --journal gives another schedule than the server had")
    print(f"concurrent crash test: {kills} kills (SIGKILL), {CLIENTS} clients and a robot, {srv.calls} calls, {srv.retries} retried; "
          f"{len(acked)} requests and {len(outcomes)} outcomes acknowledged, {len(lines)} journal lines; "
          f"lost {len(lost_requests) + len(lost_outcomes)}, applied twice {max(0, twice_requests) + len(twice_keys)}; "
          f"{time.time() - t0:.1f} s", flush=True)
    return report(failures)


if __name__ == "__main__":
    sys.exit(main())
