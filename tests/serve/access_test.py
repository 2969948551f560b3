"""`chop serve`'s credentials, roles and HTTPS: every route x role x (the role's token,
an unknown token, none) gets the status of TABLE (which docs/serve.md shows and
docs/serve-api.yaml documents: each status among the route's responses, its x-roles the
roles that succeed); a refused call changes nothing; the tokens file's format and its
errors (file:line:col); `chop serve --new-credential`; --token-file as an admin; HTTPS
with the test's own certificate, plain HTTP to its port refused cleanly, bad certificate
and key files named; the warning for an address other than loopback without TLS."""
import hashlib
import http.client
import json
import os
import re
import secrets
import socket
import stat
import subprocess
import unittest

from serve_support import (Contract, Server, SOURCE, TOOL, home_args, journal_lines, make_certificate, new_credential,
                           tempdir)

CONTRACT = Contract()
ROLES = ("robot", "caregiver", "viewer", "admin")
COLUMNS = ROLES + ("unknown token", "no token")

# What each route answers to each credential: the role's own token, an unknown token,
# none. The success statuses are those of a call the server can carry out (an action
# running for done/failed, an open request for DELETE). docs/serve.md has this table.
TABLE = [
    ("GET", "/health", (200, 200, 200, 200, 200, 200)),
    ("GET", "/", (403, 200, 200, 200, 401, 401)),
    ("POST", "/login", (403, 303, 303, 303, 401, 401)),
    ("POST", "/logout", (303, 303, 303, 303, 303, 303)),
    ("GET", "/me", (200, 200, 200, 200, 401, 401)),
    ("POST", "/requests", (403, 201, 403, 201, 401, 401)),
    ("GET", "/requests", (403, 200, 200, 200, 401, 401)),
    ("GET", "/requests/{id}", (403, 200, 200, 200, 401, 401)),
    ("DELETE", "/requests/{id}", (403, 200, 403, 200, 401, 401)),
    ("POST", "/actions/next", (200, 403, 403, 200, 401, 401)),
    ("POST", "/actions/{id}/done", (200, 403, 403, 200, 401, 401)),
    ("POST", "/actions/{id}/failed", (200, 403, 403, 200, 401, 401)),
    ("POST", "/world", (200, 200, 403, 200, 401, 401)),
    ("GET", "/plan", (403, 200, 200, 200, 401, 401)),
    ("GET", "/schedule", (403, 200, 200, 200, 401, 401)),
    ("GET", "/task-kinds", (403, 200, 200, 200, 401, 401)),
    ("GET", "/axis", (403, 200, 200, 200, 401, 401)),
    ("GET", "/events", (403, 200, 200, 200, 401, 401)),
]


def roles_text(roles):
    """["a", "b", "c"] -> "a, b or c"."""
    return ", ".join(roles[:-1]) + " or " + roles[-1] if len(roles) > 1 else roles[0]


def markdown_table():
    lines = ["| route | " + " | ".join(COLUMNS) + " |", "| --- " * (len(COLUMNS) + 1) + "|"]
    for method, route, statuses in TABLE:
        lines.append(f"| `{method} {route}` | " + " | ".join(str(s) for s in statuses) + " |")
    return "\n".join(lines)


class Credentials:
    """A tokens file with one credential of each role, made by --new-credential."""

    def __init__(self, directory, robot_name="r1"):
        self.path = os.path.join(directory, "tokens")
        names = {"robot": robot_name, "caregiver": "nurse", "viewer": "kiosk", "admin": "boss"}
        self.token = {role: new_credential(self.path, role, names[role]) for role in ROLES}
        self.token["unknown token"] = secrets.token_hex(32)
        self.token["no token"] = None


class RouteRoleTable(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempdir()
        cls.creds = Credentials(cls.dir)
        cls.tls = make_certificate(cls.dir)
        cls.journal = os.path.join(cls.dir, "journal")
        cls.server = Server(cls.dir, journal=cls.journal, tokens=cls.creds.path, tls=cls.tls)
        cls.admin = cls.creds.token["admin"]

    @classmethod
    def tearDownClass(cls):
        cls.server.stop()

    def admin_call(self, method, path, body=None):
        return self.server.call(method, path, body, token=self.admin)

    def running_action(self):
        status, _, a = self.admin_call("POST", "/actions/next")
        if status == 204:
            self.admin_call("POST", "/requests", {"task": "(open_tv tv)"})
            status, _, a = self.admin_call("POST", "/actions/next")
        self.assertEqual(status, 200)
        return a["id"]

    def prepare(self, method, route, token):
        """The call for one cell: (path, json body, raw body, headers)."""
        headers = {"Authorization": "Bearer " + token} if token else {}
        if route == "/login":
            return "/login", None, ("token=" + token if token else "").encode(), {"Content-Type": "application/x-www-form-urlencoded"}
        if route == "/requests/{id}":
            if method == "DELETE":
                return f"/requests/{self.admin_call('POST', '/requests', {'task': '(open_tv tv)'})[2]['id']}", None, None, headers
            return "/requests/0", None, None, headers
        if route.startswith("/actions/{id}/"):
            body = {"why": "the test says so"} if route.endswith("failed") else None
            return route.replace("{id}", str(self.running_action())), body, None, headers
        if route == "/requests" and method == "POST":
            return route, {"task": "(open_tv tv)"}, None, headers
        if route == "/world":
            return route, {"delete": ["(blocked kitchen)"]}, None, headers
        if route == "/axis":
            return "/axis?end=14", None, None, headers
        return route, None, None, headers

    def stream_status(self, headers):
        conn = self.server.connection(timeout=10)
        try:
            conn.request("GET", "/events", headers=headers)
            r = conn.getresponse()
            body = None if r.status == 200 else json.loads(r.read())
            return r.status, {k.lower(): v for k, v in r.getheaders()}, body
        finally:
            conn.close()

    def state(self):
        with open(self.journal, "rb") as f:
            data = f.read().split(b"\0", 1)[0]
        return self.admin_call("GET", "/requests")[2], self.admin_call("GET", "/plan")[2], data

    def test_every_route_role_and_token(self):
        seen = []
        for method, route, expected in TABLE:
            row = []
            for column, want in zip(COLUMNS, expected):
                with self.subTest(route=f"{method} {route}", credential=column):
                    path, body, raw, headers = self.prepare(method, route, self.creds.token[column])
                    before = self.state()
                    if route == "/events":
                        status, hdrs, reply = self.stream_status(headers)
                    else:
                        status, hdrs, reply = self.server.call(method, path, body, token=None, headers=headers, raw=raw)
                    row.append(status)
                    CONTRACT.check(method, path, status, reply, hdrs.get("content-type", ""))
                    self.assertEqual(status, want, f"{method} {path} as {column}: {reply}")
                    if status in (401, 403):
                        self.assertEqual(self.state(), before, f"the refused {method} {path} as {column} changed something")
                    if status == 401 and route not in ("/", "/login"):
                        self.assertEqual(hdrs.get("www-authenticate"), "Bearer")
                    if status == 403 and isinstance(reply, dict):
                        self.assertEqual(reply["role"], column)
                        self.assertIn(reply["role"], ROLES)
                        self.assertNotIn(column, reply["needs"])
                        self.assertIn("needs the role " + roles_text(reply["needs"]), reply["error"]["message"])
            seen.append((method, route, tuple(row)))
        self.assertEqual(seen, TABLE)

    def test_the_yaml_names_the_roles_that_succeed(self):
        for method, route, expected in TABLE:
            op = CONTRACT.doc["paths"][route][method.lower()]
            allowed = [role for role, status in zip(ROLES, expected) if status < 400]
            if route in ("/health", "/logout"):
                self.assertNotIn("x-roles", op, f"{method} {route} needs no credential")
                continue
            with self.subTest(route=f"{method} {route}"):
                self.assertEqual(op.get("x-roles"), allowed, f"{method} {route}: docs/serve-api.yaml's x-roles")
                for status in set(expected):
                    self.assertIn(str(status), op["responses"], f"{method} {route} answers {status}")

    def test_docs_show_the_table(self):
        with open(os.path.join(SOURCE, "docs", "serve.md")) as f:
            self.assertIn(markdown_table(), f.read(), "docs/serve.md's route x role table (print it with markdown_table())")

    def test_forbidden_names_the_roles_needed(self):
        status, _, reply = self.server.call("POST", "/actions/next", token=self.creds.token["viewer"])
        self.assertEqual((status, reply["role"], reply["name"], reply["needs"]), (403, "viewer", "kiosk", ["robot", "admin"]))
        self.assertEqual(reply["error"]["message"], "the credential 'kiosk' has the role viewer; this call (actions) needs the role robot or admin")
        status, _, reply = self.server.call("DELETE", "/requests/0", token=self.creds.token["robot"])
        self.assertEqual((status, reply["needs"]), (403, ["caregiver", "admin"]))

    def test_me_says_who_and_what(self):
        expected = {"robot": ["world", "actions"], "caregiver": ["read", "submit", "cancel", "world"], "viewer": ["read"],
                    "admin": ["read", "submit", "cancel", "world", "actions"]}
        for role, may in expected.items():
            status, _, me = self.server.call("GET", "/me", token=self.creds.token[role])
            self.assertEqual((status, me["role"], me["may"]), (200, role, may))

    def test_the_page_cookie_carries_the_role(self):
        for role, page in (("viewer", 200), ("caregiver", 200), ("robot", 403)):
            status, headers, reply = self.server.call("GET", "/?token=" + self.creds.token[role], token=None)
            if page == 403:
                self.assertEqual(status, 403)
                self.assertIn("has the role robot: the page needs the role caregiver, viewer or admin", reply)
                continue
            self.assertEqual(status, 303)
            cookie = headers["set-cookie"]
            self.assertIn("Secure", cookie, "over HTTPS the cookie is sent over HTTPS only")
            jar = {"Cookie": cookie.split(";")[0]}
            self.assertEqual(self.server.call("GET", "/", token=None, headers=jar)[0], 200)
            self.assertEqual(self.server.call("GET", "/me", token=None, headers=jar)[2]["role"], role)
            want = 201 if role == "caregiver" else 403
            self.assertEqual(self.server.call("POST", "/requests", {"task": "(open_tv tv)"}, token=None, headers=jar)[0], want)
        status, headers, _ = self.server.call("POST", "/logout", token=None)
        self.assertEqual((status, headers["location"]), (303, "/"))
        self.assertIn("Max-Age=0", headers["set-cookie"])

    def test_axis_ticks_are_the_run_pages(self):
        viewer = self.creds.token["viewer"]
        cases = {"14": [0, 2, 4, 6, 8, 10, 12, 14], "81": [0, 10, 20, 30, 40, 50, 60, 70, 80], "3": [0, 0.5, 1, 1.5, 2, 2.5, 3]}
        for end, ticks in cases.items():
            status, _, reply = self.server.call("GET", "/axis?end=" + end, token=viewer)
            CONTRACT.check("GET", "/axis", status, reply)
            self.assertEqual((status, reply["ticks"]), (200, ticks), end)
        for bad in ("", "x", "-1", "inf", "1e13"):
            status, _, reply = self.server.call("GET", "/axis?end=" + bad, token=viewer)
            CONTRACT.check("GET", "/axis", status, reply)
            self.assertEqual(status, 400, bad)
            self.assertIn("expected ?end=SECONDS", reply["error"]["message"])


class SoleRobot(unittest.TestCase):
    def test_any_robot_credential_controls_the_sole_robot_and_the_token_file_is_an_admin(self):
        d = tempdir()
        creds = Credentials(d, robot_name="r9")  # the problem names no r9: with one robot, the name does not matter
        s = Server(d, tokens=creds.path, token_file=os.path.join(d, "admin-token"))
        try:
            robot = creds.token["robot"]
            status, _, a = s.call("POST", "/actions/next", token=robot)
            self.assertEqual(status, 200)
            self.assertEqual(s.call("POST", f"/actions/{a['id']}/done", token=robot)[0], 200)
            self.assertEqual(s.call("GET", "/me")[2], {"role": "admin", "name": "admin", "may": ["read", "submit", "cancel", "world", "actions"]},
                             "--token-file's token is one admin credential")
            self.assertEqual(s.call("POST", "/requests", {"task": "(open_tv tv)"})[0], 201)
            self.assertEqual(s.call("POST", "/actions/next")[0], 200)
            self.assertEqual(s.call("GET", "/requests", token=robot)[0], 403, "a robot reads nothing")
        finally:
            s.stop()


def serve(*args, timeout=30):
    return subprocess.run([TOOL, "serve", *args], capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


def serve_home(*args):
    return serve(*home_args(), "--port", "0", *args)


class TokensFile(unittest.TestCase):
    HASH = "sha256:" + hashlib.sha256(b"a-token-of-the-test-0123456789").hexdigest()
    CASES = [
        # (the file, the error)
        ("robt r1 " + HASH + "\n", ":1:1: error: expected a role (robot, caregiver, viewer or admin), found 'robt'"),
        ("# robots\n\nrobot\n", ":3:6: error: expected the credential's name after its role (a line is 'ROLE NAME TOKEN'), found the end of the line"),
        ("robot r/1 " + HASH + "\n", ":1:7: error: expected a name of letters, digits and '_', '-', '.', '@' (at most 64), found the character '/'"),
        ("robot r1\n", ":1:9: error: expected the token's hash ('sha256:' and 64 hex digits) after the name, found the end of the line"),
        ("robot r1 sha256:abc\n", ":1:17: error: expected 64 hex digits after 'sha256:' (the SHA-256 of the token), found 3"),
        ("robot r1 sha256:" + "g" * 64 + "\n", ":1:17: error: expected a hex digit of the SHA-256, found 'g'"),
        ("viewer v short\n", ":1:10: error: expected 'sha256:' and the 64 hex digits of the token's SHA-256 (or a token of 16 characters or more), found 'short'"),
        ("admin a " + HASH + " extra\n", ":1:81: error: expected the end of the line after the token (or a '#' comment), found 'extra'"),
        ("admin a " + HASH + "\r\nviewer b " + HASH + "\n", ":2:10: error: the same token as the credential of "),
        ("\n# nobody yet\n", "has no credentials, so nobody could call the server"),
    ]

    def test_bad_lines_are_positioned_errors(self):
        d = tempdir()
        path = os.path.join(d, "tokens")
        for text, error in self.CASES:
            with self.subTest(text=text):
                with open(path, "w", newline="") as f:
                    f.write(text)
                r = serve_home("--tokens", path)
                self.assertEqual(r.returncode, 20, r.stderr)
                self.assertIn((path if error.startswith(":") else "") + error, r.stderr)
                self.assertNotIn("listening", r.stdout)
        r = serve_home("--tokens", os.path.join(d, "missing"))
        self.assertEqual(r.returncode, 20)
        self.assertIn("cannot read the tokens file '" + os.path.join(d, "missing") + "'", r.stderr)

    def test_comments_blank_lines_and_a_token_in_clear(self):
        d = tempdir()
        path = os.path.join(d, "tokens")
        clear = "a-token-of-the-test-0123456789"
        with open(path, "w") as f:
            f.write("# the ward's credentials\n\n  caregiver nurse " + self.HASH + "  # the night nurse\n"
                    "viewer hall " + "b" * 20 + "\n")
        s = Server(d, tokens=path)
        try:
            self.assertIn(path + ":4:13: warning: a token in clear: write its hash 'sha256:" + hashlib.sha256(b"b" * 20).hexdigest() + "' in its place",
                          s.err_text())
            self.assertEqual(s.call("GET", "/me", token=clear)[2]["name"], "nurse", "a hash line: its token signs in")
            self.assertEqual(s.call("GET", "/me", token="b" * 20)[2]["role"], "viewer", "a token in clear signs in too")
            self.assertEqual(s.call("GET", "/me", token=self.HASH)[0], 401, "the hash itself is no token")
        finally:
            s.stop()


class NewCredential(unittest.TestCase):
    def test_prints_the_token_once_and_appends_its_hash(self):
        d = tempdir()
        path = os.path.join(d, "tokens")
        r = serve("--new-credential", "robot", "r1", "--tokens", path)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stdout, r"^[0-9a-f]{64}\n$", "the token alone on standard output")
        token = r.stdout.strip()
        line = "robot r1 sha256:" + hashlib.sha256(token.encode()).hexdigest()
        with open(path) as f:
            self.assertEqual(f.read(), line + "\n")
        self.assertEqual(stat.S_IMODE(os.stat(path).st_mode), 0o600)
        self.assertIn(line, r.stderr, "the line appended is said")
        self.assertNotIn(token, r.stderr)
        second = new_credential(path, "viewer", "kiosk")
        self.assertNotEqual(second, token)
        config = os.path.join(d, "serve.toml")
        with open(config, "w") as f:
            f.write('domain = "%s"\nproblem = "%s"\npriorities = "%s"\ntokens = "%s"\n' % (*home_args()[:2], home_args()[3], path))
        r = serve("--config", config, "--new-credential", "caregiver", "nurse")
        self.assertEqual(r.returncode, 0, "the tokens file from --config: " + r.stderr)
        self.assertRegex(r.stdout, r"^[0-9a-f]{64}\n$")
        with open(path) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[0], line, "the first credential is kept")
        self.assertEqual([x.split()[:2] for x in lines], [["robot", "r1"], ["viewer", "kiosk"], ["caregiver", "nurse"]])

    def test_refusals(self):
        d = tempdir()
        path = os.path.join(d, "tokens")
        for args, code, error in (
                (["--new-credential", "nurse", "n", "--tokens", path], 20, "expected a role (robot, caregiver, viewer or admin), found 'nurse'"),
                (["--new-credential", "robot", "r/1", "--tokens", path], 20, "found the character '/' in the name 'r/1'"),
                (["--new-credential", "robot", "r1"], 20, "--new-credential needs --tokens FILE")):
            with self.subTest(args=args):
                r = serve(*args)
                self.assertEqual((r.returncode, r.stdout), (code, ""), r.stderr)
                self.assertIn(error, r.stderr)
        self.assertFalse(os.path.exists(path), "nothing written")
        with open(path, "w") as f:
            f.write("admin a sha256:12\n")
        r = serve("--new-credential", "robot", "r1", "--tokens", path)
        self.assertEqual((r.returncode, r.stdout), (20, ""))
        self.assertIn(path + ":1:16: error: expected 64 hex digits", r.stderr)
        with open(path) as f:
            self.assertEqual(f.read(), "admin a sha256:12\n", "nothing appended to a bad file")
        r = serve("--tokens", path)
        self.assertEqual(r.returncode, 30, "no DOMAIN: a usage error")
        self.assertIn("--priorities is required", r.stderr)


class Https(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempdir()
        cls.tls = make_certificate(cls.dir)

    def test_plain_http_to_the_https_port_fails_cleanly(self):
        s = Server(self.dir, tls=self.tls)
        try:
            self.assertEqual(s.scheme, "https")
            for _ in range(20):
                conn = http.client.HTTPConnection("127.0.0.1", s.port, timeout=5)
                with self.assertRaises((http.client.HTTPException, ConnectionError, OSError)):
                    conn.request("GET", "/health")
                    conn.getresponse().read()
                conn.close()
            # A client that connects and says nothing, then leaves.
            socket.create_connection(("127.0.0.1", s.port), timeout=5).close()
            self.assertEqual(s.call("GET", "/health", token=None)[:3:2], (200, {"status": "ok"}), "the server goes on serving")
            self.assertEqual(s.call("POST", "/requests", {"task": "(open_tv tv)"})[0], 201)
            self.assertIsNone(s.proc.poll())
            self.assertEqual(s.err_text(), "", "nothing alarming in the server's log")
        finally:
            s.stop()

    def test_a_client_without_the_ca_is_refused(self):
        import ssl
        s = Server(self.dir, tls=self.tls)
        try:
            conn = http.client.HTTPSConnection("127.0.0.1", s.port, timeout=5, context=ssl.create_default_context())
            with self.assertRaises(ssl.SSLCertVerificationError):
                conn.request("GET", "/health")
            conn.close()
            self.assertEqual(s.call("GET", "/health", token=None)[0], 200)
        finally:
            s.stop()

    def test_bad_certificate_and_key_files_are_named(self):
        d = tempdir()
        cert, key = self.tls
        other_cert, other_key = make_certificate(d)
        garbage = os.path.join(d, "garbage.pem")
        with open(garbage, "w") as f:
            f.write("not a certificate\n")
        locked = os.path.join(d, "locked.pem")
        subprocess.run(["openssl", "pkey", "-in", key, "-out", locked, "-aes256", "-passout", "pass:secret"], check=True, capture_output=True)
        missing = os.path.join(d, "missing.pem")
        for c, k, error in ((missing, key, f"--tls-cert '{missing}': cannot read it: No such file"),
                            (cert, missing, f"--tls-key '{missing}': cannot read it: No such file"),
                            (garbage, key, f"--tls-cert '{garbage}': not a PEM certificate"),
                            (key, key, f"--tls-cert '{key}': not a PEM certificate"),
                            (cert, garbage, f"--tls-key '{garbage}': not a PEM private key without a pass phrase"),
                            (cert, locked, f"--tls-key '{locked}': not a PEM private key without a pass phrase"),
                            (cert, other_key, f"--tls-key '{other_key}': not the key of the certificate in '{cert}'")):
            with self.subTest(cert=c, key=k):
                r = serve_home("--tls-cert", c, "--tls-key", k, "--token-file", os.path.join(d, "token"))
                self.assertEqual(r.returncode, 20, r.stderr)
                self.assertIn("chop serve: error: " + error, r.stderr)
                self.assertNotIn("listening", r.stdout)
        r = serve_home("--tls-cert", cert)
        self.assertEqual(r.returncode, 30)
        self.assertIn("--tls-cert requires --tls-key", r.stderr)

    def test_the_warning_for_an_address_other_than_loopback(self):
        d = tempdir()
        for extra, warned in ((["--listen", "0.0.0.0"], True), (["--listen", "0.0.0.0", "--tls-cert", self.tls[0], "--tls-key", self.tls[1]], False),
                              ([], False)):
            with self.subTest(extra=extra):
                Server(d, extra=extra).stop()
                with open(os.path.join(d, "server.err")) as f:
                    text = f.read()
                os.remove(os.path.join(d, "server.err"))
                line = "chop serve: warning: listening on 0.0.0.0 without TLS (--tls-cert, --tls-key): tokens travel in clear"
                (self.assertIn if warned else self.assertNotIn)(line, text)


if __name__ == "__main__":
    unittest.main()
