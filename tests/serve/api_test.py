"""`chop serve`: the API's happy paths, every refusal (4xx, nothing changed), the bearer
token on every route, leases, and the journal replayed at restart and by `chop run`.
Every reply is checked against docs/serve-api.yaml."""
import http.client
import json
import os
import stat
import subprocess
import time
import unittest

from serve_support import Contract, Server, TOOL, home_args, journal_lines, tempdir

CONTRACT = Contract()


class ServeCase(unittest.TestCase):
    def setUp(self):
        self.dir = tempdir()
        self.journal = os.path.join(self.dir, "journal")
        self.server = Server(self.dir, journal=self.journal)

    def tearDown(self):
        self.server.stop()

    def call(self, method, path, body=None, expect=None, **kw):
        status, headers, reply = self.server.call(method, path, body, **kw)
        CONTRACT.check(method, path, status, reply, headers.get("content-type", ""))
        if expect is not None:
            self.assertEqual(status, expect, f"{method} {path}: {reply}")
        return status, headers, reply

    def snapshot(self):
        """What a refused call must leave alone: the requests, the plan, the journal."""
        requests = self.call("GET", "/requests", expect=200)[2]
        plan = self.call("GET", "/plan", expect=200)[2]
        with open(self.journal, "rb") as f:
            return requests, plan, f.read()


class HappyPaths(ServeCase):
    def test_a_request_runs_to_done(self):
        _, headers, sub = self.call("POST", "/requests", {"task": "(send_water person1)"}, expect=201)
        self.assertEqual(sub["status"], "waiting")
        self.assertEqual(headers["location"], f"/requests/{sub['id']}")
        req = self.call("GET", f"/requests/{sub['id']}", expect=200)[2]
        self.assertEqual((req["task"], req["category"]), ("(send_water person1)", "real-time"))
        first = self.call("POST", "/actions/next", expect=200)[2]
        self.assertEqual(first["request"], sub["id"], "real-time comes before the daily cleaning")
        self.assertEqual(first["action"], "(" + " ".join([first["name"], *first["args"]]) + ")")
        again = self.call("POST", "/actions/next", expect=200)[2]
        self.assertEqual(again, first, "claiming again while it runs gives the same action")
        plan = self.call("GET", "/plan", expect=200)[2]
        self.assertEqual(plan["running"]["id"], first["id"])
        self.assertTrue(plan["steps"][0]["running"])
        self.call("POST", f"/actions/{first['id']}/done", expect=200)
        while True:
            status, _, a = self.call("POST", "/actions/next")
            if status == 204:
                break
            self.call("POST", f"/actions/{a['id']}/done", expect=200)
        sched = self.call("GET", "/schedule", expect=200)[2]
        self.assertEqual(sched["done"], 2)
        self.assertEqual([r["status"] for r in sched["rows"]], ["done", "done"])
        self.assertEqual(self.call("GET", f"/requests/{sub['id']}", expect=200)[2]["status"], "done")

    def test_failure_world_change_and_cancel(self):
        a = self.call("POST", "/actions/next", expect=200)[2]
        self.call("POST", f"/actions/{a['id']}/failed", {"add": ["(blocked kitchen)"], "why": "a chair"}, expect=200)
        self.assertEqual(self.call("GET", "/requests/0", expect=200)[2]["failures"], 1)
        self.call("POST", "/world", {"delete": ["(blocked kitchen)"]}, expect=200)
        sub = self.call("POST", "/requests", {"task": "(open_tv tv)"}, expect=201)[2]
        self.call("DELETE", f"/requests/{sub['id']}", expect=200)
        self.assertEqual(self.call("GET", f"/requests/{sub['id']}", expect=200)[2]["status"], "cancelled")
        kinds = self.call("GET", "/task-kinds", expect=200)[2]["kinds"]
        self.assertIn({"name": "emergency_fall", "arity": 1, "category": "emergency", "rank": 1, "table_time": 5.0}, kinds)
        self.call("GET", "/health", expect=200)
        ops = [line["op"] for line in journal_lines(self.journal)]
        self.assertEqual(ops, ["next", "failed", "world", "submit", "cancel"])

    def test_a_deadline_is_journaled_and_judged(self):
        sub = self.call("POST", "/requests", {"task": "(open_tv tv)", "within": 3600}, expect=201)[2]
        req = self.call("GET", f"/requests/{sub['id']}", expect=200)[2]
        self.assertAlmostEqual(req["deadline"], req["arrival"] + 3600, places=3)
        tight = self.call("POST", "/requests", {"task": "(send_water person1)", "within": 0}, expect=201)[2]
        while True:
            status, _, a = self.call("POST", "/actions/next")
            if status == 204:
                break
            self.call("POST", f"/actions/{a['id']}/done", expect=200)
        sched = self.call("GET", "/schedule", expect=200)[2]
        rows = {r["request"]: r for r in sched["rows"]}
        self.assertTrue(rows[sub["id"]]["met"], "an hour is enough to switch the TV on")
        self.assertTrue(rows[tight["id"]]["missed"], "no water arrives within 0 s")
        self.assertGreater(rows[tight["id"]]["lateness"], 0)
        self.assertIsNone(rows[0]["deadline"], "the problem's own task has no deadline")
        self.assertEqual((sched["deadlines"], sched["met"], sched["missed"]), (2, 1, 1))
        submits = [line for line in journal_lines(self.journal) if line["op"] == "submit"]
        self.assertEqual([round(line["deadline"] - line["t"], 3) for line in submits], [3600, 0])

    def test_idempotency_key_applies_once(self):
        key = {"Idempotency-Key": "morning-1"}
        first = self.call("POST", "/requests", {"task": "(open_tv tv)"}, expect=201, headers=key)[2]
        status, headers, again = self.call("POST", "/requests", {"task": "(open_tv tv)"}, headers=key)
        self.assertEqual((status, again["id"], headers.get("idempotent-replayed")), (200, first["id"], "true"))
        self.assertEqual(len(self.call("GET", "/requests", expect=200)[2]["requests"]), 2)

    def test_events_stream(self):
        self.call("POST", "/requests", {"task": "(open_tv tv)"}, expect=201)
        import http.client
        conn = http.client.HTTPConnection("127.0.0.1", self.server.port, timeout=5)
        conn.request("GET", "/events", headers={"Authorization": "Bearer " + self.server.token})
        r = conn.getresponse()
        self.assertEqual(r.status, 200)
        self.assertTrue(r.getheader("Content-Type").startswith("text/event-stream"))
        events = []
        while len(events) < 2:
            line = r.fp.readline().decode()
            if line.startswith("data: "):
                events.append(json.loads(line[6:]))
        conn.close()
        self.assertEqual([(e["kind"], e["request"]) for e in events], [("arrive", 0), ("arrive", 1)])


class Streams(unittest.TestCase):
    """Live /events streams each hold a worker thread; they must never take the last ones
    the robot's calls need."""

    def open_stream(self, s):
        conn = http.client.HTTPConnection("127.0.0.1", s.port, timeout=5)
        conn.request("GET", "/events", headers={"Authorization": "Bearer " + s.token})
        return conn, conn.getresponse()

    def test_streams_leave_threads_for_calls(self):
        d = tempdir()
        s = Server(d, extra=["--threads", "20"])  # 20 threads: 16 kept for calls, 4 for streams
        streams = []
        try:
            for _ in range(4):
                conn, r = self.open_stream(s)
                self.assertEqual(r.status, 200)
                streams.append(conn)
            conn, r = self.open_stream(s)
            body = json.loads(r.read())
            conn.close()
            CONTRACT.check("GET", "/events", r.status, body, r.getheader("Content-Type"))
            self.assertEqual((r.status, r.getheader("Retry-After")), (503, "5"))
            self.assertIn("raise --threads", body["error"]["message"])
            for i in range(12):  # the calls go on while every stream place is taken
                self.assertEqual(s.call("POST", "/requests", {"task": "(open_tv tv)"})[0], 201)
            streams.pop().close()
            deadline = time.time() + 5
            while True:  # the closed stream's place comes back once its next write fails
                s.call("POST", "/requests", {"task": "(open_tv tv)"})
                conn, r = self.open_stream(s)
                if r.status == 200 or time.time() > deadline:
                    break
                r.read()
                conn.close()
                time.sleep(0.05)
            self.assertEqual(r.status, 200, "a stream's place is given back when it ends")
            streams.append(conn)
        finally:
            for c in streams:
                c.close()
            s.stop()


class Refusals(ServeCase):
    CASES = [
        # (method, path, body bytes, content type, status, message fragment)
        ("POST", "/requests", b'{"task": ', "application/json", 400, "request body:1:10: error: malformed JSON"),
        ("POST", "/requests", b'["(open_tv tv)"]', "application/json", 400, "expected a JSON object, found array"),
        ("POST", "/requests", b'{"tsak": "(open_tv tv)"}', "application/json", 400, "unknown field 'tsak'"),
        ("POST", "/requests", b'{"task": 3}', "application/json", 400, 'expected a field "task"'),
        ("POST", "/requests", b'{"task": "(fly_away me)"}', "application/json", 422, "request:1:2: error: expected a task of domain"),
        ("POST", "/requests", b'{"task": "(open_tv)"}', "application/json", 422, "request:1:"),
        ("POST", "/requests", b'{"task": "(open_tv ?x)"}', "application/json", 422, "request:1:10: error: expected a constant"),
        ("POST", "/requests", b'{"task": "(open_tv tv)"}', "text/plain", 415, "expected Content-Type: application/json"),
        ("POST", "/requests", b'{"task": "(open_tv tv)", "within": -1}', "application/json", 400,
         'request body:1:26: error: expected "within" to be a number of seconds, 0 or more, found -1'),
        ("POST", "/requests", b'{"task": "(open_tv tv)", "within": "soon"}', "application/json", 400, 'found "soon"'),
        ("POST", "/requests", b'{"task": "(open_tv tv)", "within": 1e400}', "application/json", 400,
         "request body:1:36: error: malformed JSON: the number 1e400 is out of range"),
        ("POST", "/world", b'{"add": ["(blocked ?room)"]}', "application/json", 422, "world.add[0]:1:10"),
        ("POST", "/world", b'{"add": "(blocked kitchen)"}', "application/json", 400, "'add' must be an array"),
        ("POST", "/actions/1/failed", b'{"add": [1]}', "application/json", 400, "'add' must be an array of atoms given as strings"),
        ("GET", "/requests/99", None, None, 404, "no request has id 99"),
        ("GET", "/requests/x", None, None, 404, "no request has id 'x'"),
        ("DELETE", "/requests/99", None, None, 404, "no request has id 99"),
        ("POST", "/actions/99/done", None, None, 404, "no action has id 99"),
        ("POST", "/actions/99/failed", None, None, 404, "no action has id 99"),
    ]

    def check_refusal(self, method, path, raw, ctype, status, fragment):
        before = self.snapshot()
        headers = {"Content-Type": ctype} if ctype else {}
        got, hdrs, reply = self.server.call(method, path, raw=raw, headers=headers)
        self.assertEqual(got, status, f"{method} {path} {raw!r}: {reply}")
        if path in ("/requests", "/world") or path.startswith("/requests/") or path.startswith("/actions/"):
            CONTRACT.check(method, path, got, reply, hdrs.get("content-type", ""))
        self.assertIn(fragment, reply["error"]["rendered"])
        self.assertEqual(self.snapshot(), before, f"{method} {path} changed something")

    def test_every_refusal_changes_nothing(self):
        for case in self.CASES:
            with self.subTest(case=case[:3]):
                self.check_refusal(*case)

    def test_state_errors(self):
        a = self.call("POST", "/actions/next", expect=200)[2]
        self.call("POST", f"/actions/{a['id']}/done", expect=200)
        self.check_refusal("POST", f"/actions/{a['id']}/done", None, None, 409, "is not running")
        self.check_refusal("POST", f"/actions/{a['id']}/failed", None, None, 409, "is not running")
        sub = self.call("POST", "/requests", {"task": "(open_tv tv)"}, expect=201)[2]
        self.call("DELETE", f"/requests/{sub['id']}", expect=200)
        self.check_refusal("DELETE", f"/requests/{sub['id']}", None, None, 409, "has finished (cancelled)")

    def test_body_over_one_mebibyte(self):
        before = self.snapshot()
        body = b'{"task": "' + b"a" * (1 << 20) + b'"}'
        status, _, reply = self.server.call("POST", "/requests", raw=body, headers={"Content-Type": "application/json"})
        self.assertEqual(status, 413)
        CONTRACT.check("POST", "/requests", status, reply)
        self.assertEqual(self.snapshot(), before)

    def test_unknown_route_and_method(self):
        status, _, reply = self.server.call("GET", "/nothing")
        self.assertEqual(status, 404)
        self.assertIn("no such route", reply["error"]["message"])
        status, headers, reply = self.server.call("PUT", "/requests", raw=b"")
        self.assertEqual((status, headers.get("allow")), (405, "GET, POST"))


class Auth(ServeCase):
    ROUTES = [("GET", "/requests", None), ("POST", "/requests", {"task": "(open_tv tv)"}), ("GET", "/requests/0", None),
              ("DELETE", "/requests/0", None), ("POST", "/actions/next", None), ("POST", "/actions/1/done", None),
              ("POST", "/actions/1/failed", {"add": []}), ("POST", "/world", {"add": ["(blocked kitchen)"]}),
              ("GET", "/plan", None), ("GET", "/schedule", None), ("GET", "/task-kinds", None), ("GET", "/events", None)]

    def test_every_route_needs_the_token(self):
        before = self.snapshot()
        wrong = "0" * len(self.server.token)
        for method, path, body in self.ROUTES:
            for token, headers in ((None, {}), (wrong, {}), (None, {"Authorization": "Basic " + self.server.token}),
                                   (None, {"Cookie": "chop_token=" + wrong})):
                with self.subTest(route=(method, path), token=token, headers=headers):
                    status, hdrs, reply = self.server.call(method, path, body, token=token, headers=headers)
                    self.assertEqual(status, 401)
                    CONTRACT.check(method, path, status, reply)
                    self.assertEqual(hdrs.get("www-authenticate"), "Bearer")
                    self.assertNotIn(self.server.token, json.dumps(reply))
        self.assertEqual(self.snapshot(), before)

    def test_health_needs_no_token_and_says_nothing_more(self):
        status, _, reply = self.server.call("GET", "/health", token=None)
        self.assertEqual((status, reply), (200, {"status": "ok"}))

    def test_page_sign_in_by_cookie(self):
        status, _, page = self.server.call("GET", "/", token=None)
        self.assertEqual(status, 401)
        self.assertIn('<form method="post" action="/login">', page)
        status, _, _ = self.server.call("GET", "/?token=" + "0" * 64, token=None)
        self.assertEqual(status, 401)
        status, headers, _ = self.server.call("GET", "/?token=" + self.server.token, token=None)
        self.assertEqual((status, headers["location"]), (303, "/"))
        cookie = headers["set-cookie"]
        self.assertIn("HttpOnly", cookie)
        self.assertIn("SameSite=Strict", cookie)
        jar = {"Cookie": cookie.split(";")[0]}
        status, _, page = self.server.call("GET", "/", token=None, headers=jar)
        self.assertEqual(status, 200)
        self.assertIn("new EventSource(\"/events\")", page)
        self.assertNotRegex(page, r"(src|href)=\"https?:", "the page loads nothing from elsewhere")
        self.assertEqual(self.server.call("GET", "/requests", token=None, headers=jar)[0], 200)
        status, headers, _ = self.server.call("POST", "/login", token=None, raw=("token=" + self.server.token).encode(),
                                              headers={"Content-Type": "application/x-www-form-urlencoded"})
        self.assertEqual(status, 303)
        # The query token is for the page and /events only.
        self.assertEqual(self.server.call("GET", "/requests?token=" + self.server.token, token=None)[0], 401)

    def test_generated_token_file_is_private(self):
        self.server.stop()
        path = os.path.join(self.dir, "new-token")
        self.server = Server(self.dir, journal=self.journal, token_file=path)
        mode = stat.S_IMODE(os.stat(path).st_mode)
        self.assertEqual(mode, 0o600)
        self.assertRegex(self.server.token, r"^[0-9a-f]{64}$")


class Leases(unittest.TestCase):
    def test_an_unreported_action_is_failed_and_replanned(self):
        d = tempdir()
        journal = os.path.join(d, "journal")
        s = Server(d, journal=journal, extra=["--lease-min", "0.3", "--lease-factor", "0"])
        try:
            a = s.call("POST", "/actions/next")[2]
            time.sleep(0.8)
            self.assertEqual(s.call("POST", f"/actions/{a['id']}/done")[0], 409, "the lease ran out")
            self.assertEqual(s.call("GET", "/requests/0")[2]["failures"], 1)
            b = s.call("POST", "/actions/next")[2]
            self.assertGreater(b["id"], a["id"])
            lines = journal_lines(journal)
            self.assertEqual(lines[1]["op"], "failed")
            self.assertTrue(lines[1]["why"].startswith("lease expired"))
        finally:
            s.stop()


def run_tool(*args):
    return subprocess.run([TOOL, *args], capture_output=True, text=True)


class Journal(unittest.TestCase):
    def morning(self, s):
        s.call("POST", "/requests", {"task": "(send_water person1)"})
        for i in range(12):
            status, _, a = s.call("POST", "/actions/next")
            if status == 204:
                break
            if i == 3:
                s.call("POST", f"/actions/{a['id']}/failed", {"add": ["(blocked kitchen)"]})
                s.call("POST", "/world", {"delete": ["(blocked kitchen)"]})
            else:
                s.call("POST", f"/actions/{a['id']}/done")
            if i == 9:
                s.call("POST", "/world", {"add": ["(on-floor person2)"]})
                s.call("POST", "/requests", {"task": "(emergency_fall person2)"})
        s.call("POST", "/requests", {"task": "(open_tv tv)"})

    def test_restart_rebuilds_the_same_state(self):
        d = tempdir()
        journal = os.path.join(d, "journal")
        s = Server(d, journal=journal)
        self.morning(s)
        before = [s.call("GET", p)[2] for p in ("/requests", "/plan")]
        s.kill()
        with open(journal, "rb") as f:
            self.assertIn(b"\0", f.read(), "a killed server leaves the zeros written ahead of its last line")
        r = run_tool("run", *home_args(), "--journal", journal)
        self.assertEqual(r.returncode, 0, "chop run reads a killed server's journal: " + r.stderr)
        s = Server(d, journal=journal)
        # The same morning on a server that never stopped.
        d2 = tempdir()
        other = Server(d2, journal=os.path.join(d2, "journal"))
        try:
            self.assertEqual([s.call("GET", p)[2] for p in ("/requests", "/plan")], before)
            self.morning(other)
            a, b = s.call("POST", "/actions/next")[2], other.call("POST", "/actions/next")[2]
            self.assertEqual((a["id"], a["action"], a["request"]), (b["id"], b["action"], b["request"]), "the same next action")
        finally:
            s.stop()
            other.stop()

    def test_chop_run_replays_the_journal(self):
        d = tempdir()
        journal = os.path.join(d, "journal")
        s = Server(d, journal=journal)
        self.morning(s)
        while True:
            status, _, a = s.call("POST", "/actions/next")
            if status == 204:
                break
            s.call("POST", f"/actions/{a['id']}/done")
        live = s.call("GET", "/schedule")[2]
        s.stop()
        r = run_tool("run", *home_args(), "--journal", journal, "--format", "json")
        self.assertEqual(r.returncode, 0, r.stderr)
        replayed = json.loads(r.stdout)["schedules"][0]["requests"]
        keys = ("request", "task", "status", "arrival", "start", "finish", "reason", "actions", "failures", "preemptions")
        norm = lambda row: tuple(None if row[k] is None or row[k] == -1 else row[k] for k in keys)
        self.assertEqual([norm(x) for x in replayed], [norm(x) for x in live["rows"]])
        self.assertTrue(any(x["preemptions"] for x in live["rows"]), "the emergency preempted the cleaning")
        text = run_tool("run", *home_args(), "--journal", journal)
        self.assertIn("preempt", text.stdout)

    def test_torn_last_line_is_dropped_and_bad_lines_are_errors(self):
        d = tempdir()
        journal = os.path.join(d, "journal")
        s = Server(d, journal=journal)
        s.call("POST", "/requests", {"task": "(open_tv tv)"})
        s.kill()
        with open(journal, "r+b") as f:  # a line cut short where the next one was going, before the zeros
            end = f.read().find(b"\0")
            self.assertGreater(end, 0, "a running server keeps zeros written ahead of its last line")
            f.seek(end)
            f.write(b'{"t": 9, "op": "subm')
        s = Server(d, journal=journal)
        try:
            self.assertIn("written only in part", s.err_text())
            self.assertEqual(len(s.call("GET", "/requests")[2]["requests"]), 2)
            s.call("POST", "/requests", {"task": "(send_water person1)"})
        finally:
            s.stop()
        with open(journal) as f:
            lines = f.read().splitlines()
        self.assertEqual([json.loads(x)["op"] for x in lines], ["submit", "submit"], "the torn tail was cut off")
        with open(journal, "w") as f:
            f.write(lines[0] + "\nnot json\n" + lines[1] + "\n")
        r = run_tool("serve", *home_args(), "--port", "0", "--journal", journal, "--token-file", os.path.join(d, "token"))
        self.assertEqual(r.returncode, 20)
        self.assertIn(journal + ":2:2: error: malformed journal line: syntax error", r.stderr)


def run_to_idle(server):
    """Claims and finishes actions until there is nothing to do; returns how many ran."""
    n = 0
    while True:
        status, _, a = server.call("POST", "/actions/next")
        if status == 204:
            return n
        server.call("POST", f"/actions/{a['id']}/done")
        n += 1


class PlanTree(ServeCase):
    def leaves_past_executed(self, plans):
        """The primitive leaves of each part not yet done, in step order, part after part."""
        out = []
        for part in plans:
            plan = part["plan"]
            leaves = [n for n in plan["tree"]["nodes"] if n["primitive"] and n.get("step") is not None]
            for n in leaves:
                self.assertEqual(n["task"], plan["steps"][n["step"] - 1]["action"], "a leaf is its step's action")
                self.assertEqual(n["children"], [])
            out += [n["task"] for n in sorted(leaves, key=lambda n: n["step"]) if n["step"] > part["executed"]]
        return out

    def test_the_plan_has_its_decomposition_whose_leaves_are_the_steps(self):
        self.call("POST", "/requests", {"task": "(send_water person1)"}, expect=201)
        first = self.call("POST", "/actions/next", expect=200)[2]
        for claimed in range(4):
            plan = self.call("GET", "/plan", expect=200)[2]
            self.assertTrue(plan["plans"], "a plan with steps has its decomposition")
            self.assertEqual(self.leaves_past_executed(plan["plans"]), [s["action"] for s in plan["steps"]])
            served = [r for part in plan["plans"] for r in part["requests"]]
            self.assertEqual(len(served), len(set(served)), "each request is served by one part")
            self.assertEqual({s["request"] for s in plan["steps"]}, set(served))
            for part in plan["plans"]:
                self.assertEqual(len(part["roots"]), len(part["requests"]))
                nodes = part["plan"]["tree"]["nodes"]
                for request, roots in zip(part["requests"], part["roots"]):
                    task = self.call("GET", f"/requests/{request}", expect=200)[2]["task"]
                    # Before anything ran, each request's root is its task (later, what was left of it).
                    if claimed == 0:
                        self.assertEqual([nodes[r]["task"] for r in roots], [task])
            self.assertEqual(plan["plans"][0]["requests"][0], first["request"], "the running action's part comes first")
            self.call("POST", f"/actions/{first['id']}/done", expect=200)
            status, _, first = self.call("POST", "/actions/next")
            if status == 204:
                break
        run_to_idle(self.server)
        self.assertEqual(self.call("GET", "/plan", expect=200)[2], {"running": None, "steps": [], "plans": []})


class RetiringWindow(unittest.TestCase):
    def test_finished_requests_beyond_the_window_are_retired_and_answer_410(self):
        d = tempdir()
        journal = os.path.join(d, "journal")
        s = Server(d, journal=journal, extra=["--keep-finished", "2"])
        call = lambda *a, **kw: self.checked(s, *a, **kw)
        try:
            ids = [call("POST", "/requests", {"task": t}, 201)["id"] for t in ("(open_tv tv)", "(send_water person1)", "(open_tv tv)")]
            run_to_idle(s)
            listed = call("GET", "/requests", None, 200)
            total = ids[-1] + 1  # the problem's own requests come first
            self.assertEqual(len(listed["requests"]), 2, "the working set holds the 2 most recently finished")
            self.assertEqual(listed["retired"], total - 2)
            held = {r["id"] for r in listed["requests"]}
            self.assertTrue(all(r["status"] == "done" for r in listed["requests"]))
            old = min(set(range(total)) - held)
            gone = call("GET", f"/requests/{old}", None, 410)
            self.assertEqual((gone["id"], gone["status"]), (old, "retired"))
            self.assertIn(f"request {old} has finished and was retired", gone["error"]["message"])
            call("DELETE", f"/requests/{old}", None, 410)
            self.assertIn("no request has id 99", call("GET", "/requests/99", None, 404)["error"]["message"])
            sched = call("GET", "/schedule", None, 200)
            self.assertEqual((sched["requests"], sched["done"], sched["retired"], len(sched["rows"])), (total, total, total - 2, 2),
                             "the totals count the retired requests")
            before = [call("GET", p, None, 200) for p in ("/requests", "/schedule", "/plan")]
        finally:
            s.kill()
        s = Server(d, journal=journal, extra=["--keep-finished", "2"])
        try:
            after = [self.checked(s, "GET", p, None, 200) for p in ("/requests", "/schedule", "/plan")]
            self.assertEqual(after, before, "the journal rebuilds the same working set, totals and plan")
        finally:
            s.stop()

    def checked(self, server, method, path, body, expect):
        status, headers, reply = server.call(method, path, body)
        CONTRACT.check(method, path, status, reply, headers.get("content-type", ""))
        self.assertEqual(status, expect, f"{method} {path}: {reply}")
        return reply


if __name__ == "__main__":
    unittest.main()
