"""The crash test of `chop serve --journal`: a scripted morning (requests, a robot that
claims actions and reports them done or failed, sensors' world changes) is run once
without crashes, then again while the server is killed with SIGKILL at random moments,
at least KILLS times, and started again on the same journal each time. The client
retries the call it was making, with the same Idempotency-Key, as a robot would.

Checked: no acknowledged request or outcome is lost (each is in the final state and the
journal), none is applied twice (one request per submit, at most one outcome per
action), and the final schedule and the actions run equal those of the run without
crashes.

With --https (as CTest runs it) the server serves HTTPS with a certificate the test makes
(the client checks it against that file) and a tokens file: the robot's calls carry a
robot's token, the others a caregiver's, as a deployed robot's would."""
import collections
import http.client
import json
import os
import random
import ssl
import sys
import threading
import time

from serve_support import make_certificate, new_credential, report, Server, tempdir

KILLS = int(os.environ.get("CHOP_CRASH_KILLS", "200"))
SEED = int(os.environ.get("CHOP_CRASH_SEED", "12"))
HTTPS = "--https" in sys.argv[1:]


class Access:
    """How the clients reach the server: over HTTPS with role credentials, or over HTTP
    with the token file's admin token."""

    def __init__(self):
        self.dir = tempdir()
        self.tls = make_certificate(self.dir) if HTTPS else None
        self.tokens = os.path.join(self.dir, "tokens") if HTTPS else None
        self.token = {role: new_credential(self.tokens, role, name) for role, name in (("robot", "r1"), ("caregiver", "nurse"))} if HTTPS else {}

    def server(self, workdir, journal):
        if HTTPS:
            return Server(workdir, journal=journal, tokens=self.tokens, tls=self.tls)
        return Server(workdir, journal=journal, token_file=os.path.join(workdir, "token"))

    def token_of(self, role):
        return self.token[role] if HTTPS else True


ACCESS = None


def script(rounds):
    steps = []
    for k in range(rounds):
        steps += [("submit", "(send_water person1)"), ("work", 3), ("submit", "(open_tv tv)"), ("work", 2),
                  ("world", {"add": ["(on-floor person2)"]}), ("submit", "(emergency_fall person2)"), ("work", 4)]
        if k % 3 == 1:
            steps += [("world", {"add": ["(dirty kitchen)", "(dirty hall)"]}), ("submit", "(cleanhouse house)")]
        steps += [("work", 6)]
        if k % 4 == 2:
            steps += [("submit", "(open_tv tv)"), ("cancel_last", None)]
    steps += [("work", 400)]
    return steps


class Morning:
    """Runs the script against a server, restarting it whenever it dies."""

    def __init__(self, crash, rounds):
        self.dir = tempdir()
        self.journal = os.path.join(self.dir, "journal")
        self.crash = crash
        self.rng = random.Random(SEED)
        self.kills = 0
        self.server = None
        self.timer = None
        self.acked_requests = {}   # key -> (id, task)
        self.acked_outcomes = {}   # action id -> "done" / "failed"
        self.claimed = []          # (action id, action text, request) in order
        self.steps = script(rounds)
        self.calls = 0

    def start(self):
        self.server = ACCESS.server(self.dir, self.journal)
        if self.crash and self.kills < KILLS:  # then the morning ends in peace
            proc = self.server.proc
            self.timer = threading.Timer(self.rng.uniform(0.002, 0.05), proc.kill)
            self.timer.start()

    def restart(self):
        if self.timer:
            self.timer.cancel()
        if self.server.proc.poll() is None:
            self.server.proc.kill()
        self.server.proc.wait()
        if self.server.proc.returncode == -9:
            self.kills += 1
        self.server.stop()
        self.start()

    def call(self, method, path, body=None, key=None):
        """The call, retried across restarts until the server answers it: the robot's
        calls with the robot's credential, the rest with the caregiver's."""
        token = ACCESS.token_of("robot" if path.startswith("/actions/") else "caregiver")
        while True:
            try:
                self.calls += 1
                status, _, reply = self.server.call(method, path, body, token=token, headers={"Idempotency-Key": key} if key else None,
                                                    timeout=5)
                if status >= 500:
                    raise AssertionError(f"{method} {path}: {status} {reply}")
                return status, reply
            except ssl.SSLCertVerificationError:
                raise  # a certificate the client does not trust is no crash to retry over
            except (ConnectionError, OSError, TimeoutError, http.client.HTTPException):
                self.restart()

    def work(self, n):
        for _ in range(n):
            status, a = self.call("POST", "/actions/next")
            if status == 204:
                return False
            assert status == 200, (status, a)
            if not self.claimed or self.claimed[-1][0] != a["id"]:
                self.claimed.append((a["id"], a["action"], a["request"]))
            outcome = "failed" if a["id"] % 7 == 3 else "done"
            body = {"add": [], "why": "the gripper slipped"} if outcome == "failed" else None
            status, reply = self.call("POST", f"/actions/{a['id']}/{outcome}", body, key=f"outcome-{a['id']}")
            assert status == 200, (status, reply)
            self.acked_outcomes[a["id"]] = outcome
        return True

    def run(self):
        self.start()
        last = None
        for i, (kind, arg) in enumerate(self.steps):
            if kind == "submit":
                status, reply = self.call("POST", "/requests", {"task": arg}, key=f"submit-{i}")
                assert status in (200, 201), (status, reply)
                self.acked_requests[f"submit-{i}"] = (reply["id"], arg)
                last = reply["id"]
            elif kind == "cancel_last":
                status, reply = self.call("DELETE", f"/requests/{last}", key=f"cancel-{i}")
                assert status in (200, 409), (status, reply)  # 409: it had finished already
            elif kind == "world":
                status, reply = self.call("POST", "/world", arg, key=f"world-{i}")
                assert status == 200, (status, reply)
            elif kind == "work":
                self.work(arg)
        if self.timer:
            self.timer.cancel()
        # A last restart, in case the timer fired after the last call.
        self.restart() if self.server.proc.poll() is not None else None
        self.schedule = self.call("GET", "/schedule")[1]
        self.requests = self.call("GET", "/requests")[1]["requests"]
        self.server.stop()
        with open(self.journal) as f:
            self.lines = [json.loads(line) for line in f]


def outcome(rows):
    keys = ("request", "task", "status", "reason", "actions", "failures", "preemptions")
    return [tuple(r[k] for k in keys) for r in rows]


def main():
    global ACCESS
    ACCESS = Access()
    t0 = time.time()
    rounds = int(os.environ.get("CHOP_CRASH_ROUNDS", "8"))
    calm = Morning(crash=False, rounds=rounds)
    calm.run()
    crashed = Morning(crash=True, rounds=rounds)
    while True:
        crashed.run()
        if crashed.kills >= KILLS:
            break
        # Too few kills in one morning (a fast machine): a longer morning, kills so far kept.
        kills = crashed.kills
        rounds *= 2
        calm = Morning(crash=False, rounds=rounds)
        calm.run()
        crashed = Morning(crash=True, rounds=rounds)
        crashed.kills = 0
        print(f"only {kills} kills in the morning; again with {rounds} rounds", flush=True)

    failures = []
    # Lost: every acknowledged request is there, with its task.
    by_id = {r["id"]: r for r in crashed.requests}
    lost_requests = [k for k, (rid, task) in crashed.acked_requests.items() if by_id.get(rid, {}).get("task") != task]
    # Applied twice: one request per submit (and the problem's), one journal line per key.
    submits = [line for line in crashed.lines if line["op"] == "submit"]
    twice_requests = len(crashed.requests) - (1 + len(crashed.acked_requests))
    keys = collections.Counter(line.get("key") for line in crashed.lines if line.get("key"))
    twice_keys = [k for k, n in keys.items() if n > 1]
    # Outcomes: each acknowledged one in the journal, and no action reported twice.
    reported = collections.Counter(line["action"] for line in crashed.lines if line["op"] in ("done", "failed"))
    journal_outcome = {line["action"]: line["op"] for line in crashed.lines if line["op"] in ("done", "failed")}
    lost_outcomes = [a for a, o in crashed.acked_outcomes.items() if journal_outcome.get(a) != o]
    twice_outcomes = [a for a, n in reported.items() if n > 1]
    if lost_requests:
        failures.append(f"lost requests: {lost_requests}")
    if twice_requests or twice_keys:
        failures.append(f"requests applied twice: {twice_requests}, keys twice: {twice_keys}")
    if lost_outcomes:
        failures.append(f"lost outcomes: {lost_outcomes}")
    if twice_outcomes:
        failures.append(f"outcomes applied twice: {twice_outcomes}")
    if outcome(crashed.schedule["rows"]) != outcome(calm.schedule["rows"]):
        failures.append("the final schedule differs from the run without crashes")
        for a, b in zip(outcome(crashed.schedule["rows"]), outcome(calm.schedule["rows"])):
            if a != b:
                failures.append(f"  crashed {a}\n  calm    {b}")
                break
    if crashed.claimed != calm.claimed:
        failures.append("the actions run differ from the run without crashes")
    if calm.schedule["unfinished"] != 0:
        failures.append("the morning did not finish")
    print(f"crash test{' over HTTPS, robot and caregiver credentials' if HTTPS else ''}: {crashed.kills} kills (SIGKILL), {crashed.calls} calls; "
          f"{len(crashed.acked_requests)} requests and {len(crashed.acked_outcomes)} outcomes acknowledged, "
          f"{len(submits)} submits in the journal; lost {len(lost_requests) + len(lost_outcomes)}, "
          f"applied twice {max(0, twice_requests) + len(twice_keys) + len(twice_outcomes)}; "
          f"{len(crashed.claimed)} actions, schedule of {len(crashed.schedule['rows'])} requests "
          f"({crashed.schedule['done']} done, {crashed.schedule['impossible']} impossible, {crashed.schedule['cancelled']} cancelled) "
          f"{'equal to' if outcome(crashed.schedule['rows']) == outcome(calm.schedule['rows']) else 'DIFFERENT from'} the run without crashes; "
          f"{time.time() - t0:.1f} s", flush=True)
    return report(failures)


if __name__ == "__main__":
    sys.exit(main())
