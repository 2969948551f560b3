"""Helpers for the tests of `chop serve`: start the server on a free port of the
loopback, call it, and check every reply against the contract in docs/serve-api.yaml."""
import http.client
import json
import os
import re
import shutil
import ssl
import subprocess
import tempfile
import time

SOURCE = os.environ.get("CHOP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.environ.get("CHOP_TOOL", os.path.join(SOURCE, "build", "release", "chop"))
HOME = os.path.join(SOURCE, "examples", "home-dynamic")


def home_args():
    return [os.path.join(HOME, "domain.jshop"), os.path.join(HOME, "problem.jshop"),
            "--priorities", os.path.join(HOME, "home.priorities"),
            "--durations", os.path.join(HOME, "home.durations")]


class Server:
    """A `chop serve` process on the home example. With `tokens` (a tokens file) and no
    `token_file`, calls need an explicit token; with `tls` (cert, key), it serves HTTPS and
    the calls check its certificate against `cert`."""

    def __init__(self, workdir, journal=None, extra=(), token_file=None, tokens=None, tls=None):
        self.workdir = workdir
        self.journal = journal
        self.token_file = token_file or (None if tokens else os.path.join(workdir, "token"))
        args = [TOOL, "serve", *home_args(), "--port", "0", *extra]
        if self.token_file:
            args += ["--token-file", self.token_file]
        if tokens:
            args += ["--tokens", tokens]
        self.tls_context = None
        if tls:
            args += ["--tls-cert", tls[0], "--tls-key", tls[1]]
            self.tls_context = ssl.create_default_context(cafile=tls[0])  # verifies: the test's own CA, no blanket trust
        if journal:
            args += ["--journal", journal]
        self.stderr = open(os.path.join(workdir, "server.err"), "ab")
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=self.stderr)
        self.port = None
        deadline = time.time() + 30
        while time.time() < deadline:
            line = self.proc.stdout.readline().decode()
            if not line:
                raise RuntimeError("chop serve stopped before listening: " + self.err_text())
            m = re.match(r"chop serve: listening on (https?)://([^:]+):(\d+)", line)
            if m:
                self.scheme, self.port = m.group(1), int(m.group(3))
                break
        if self.port is None:
            raise RuntimeError("chop serve did not say where it listens")
        self.token = None
        if self.token_file:
            with open(self.token_file) as f:
                self.token = f.read().strip()

    def connection(self, timeout=10):
        if self.tls_context:
            return http.client.HTTPSConnection("127.0.0.1", self.port, timeout=timeout, context=self.tls_context)
        return http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)

    def err_text(self):
        self.stderr.flush()
        with open(self.stderr.name, "rb") as f:
            return f.read().decode(errors="replace")

    def call(self, method, path, body=None, token=True, headers=None, raw=None, timeout=10):
        """Returns (status, headers, parsed JSON or text or None). `token`: True for the
        token file's, a string for that token, None for none."""
        conn = self.connection(timeout)
        h = dict(headers or {})
        if token is True:
            h["Authorization"] = "Bearer " + self.token
        elif token:
            h["Authorization"] = "Bearer " + token
        data = raw
        if body is not None:
            data = json.dumps(body).encode()
            h.setdefault("Content-Type", "application/json")
        if data is None and method in ("POST", "PUT", "PATCH", "DELETE"):
            data = b""
        try:
            conn.request(method, path, body=data, headers=h)
            r = conn.getresponse()
            text = r.read().decode(errors="replace")
            hdrs = {k.lower(): v for k, v in r.getheaders()}
        finally:
            conn.close()
        parsed = None
        if text and hdrs.get("content-type", "").startswith("application/json"):
            parsed = json.loads(text)
        elif text:
            parsed = text
        return r.status, hdrs, parsed

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.proc.stdout.close()
        self.stderr.close()

    def kill(self):
        self.proc.kill()
        self.proc.wait()
        self.proc.stdout.close()
        self.stderr.close()


class Contract:
    """docs/serve-api.yaml, as JSON Schemas for each (method, route, status)."""

    def __init__(self):
        try:
            import yaml  # python3-yaml
            import jsonschema  # python3-jsonschema
        except ImportError as e:
            skip(f"{e.name} is missing (scripts/deps.sh test installs it)")
        self.jsonschema = jsonschema
        with open(os.path.join(SOURCE, "docs", "serve-api.yaml")) as f:
            self.doc = yaml.safe_load(f)
        self.components = {"schemas": {k: self._convert(v) for k, v in self.doc["components"]["schemas"].items()}}

    def _convert(self, s):
        """OpenAPI 3.0's `nullable` in JSON Schema terms."""
        if isinstance(s, list):
            return [self._convert(x) for x in s]
        if not isinstance(s, dict):
            return s
        out = {k: self._convert(v) for k, v in s.items() if k not in ("nullable", "example", "description")}
        if s.get("nullable"):
            return {"anyOf": [out, {"type": "null"}]}
        return out

    def _route(self, path):
        for template in self.doc["paths"]:
            pattern = "^" + re.sub(r"\{[^}]+\}", r"[^/]+", template) + "$"
            if re.match(pattern, path.split("?")[0]):
                return template
        raise AssertionError("no route of the contract matches " + path)

    def _resolve(self, node):
        while isinstance(node, dict) and "$ref" in node:
            parts = node["$ref"].lstrip("#/").split("/")
            node = self.doc
            for p in parts:
                node = node[p]
        return node

    def check(self, method, path, status, body, content_type=""):
        op = self.doc["paths"][self._route(path)][method.lower()]
        responses = op["responses"]
        if str(status) not in responses:
            raise AssertionError(f"{method} {path}: status {status} is not in the contract ({sorted(responses)})")
        resp = self._resolve(responses[str(status)])
        content = resp.get("content")
        if not content:
            if body not in (None, ""):
                raise AssertionError(f"{method} {path} {status}: the contract has no body, the reply has {body!r}")
            return
        media = next(iter(content))
        if media != "application/json":
            assert content_type.startswith(media), f"{method} {path} {status}: expected {media}, got {content_type}"
            return
        schema = dict(self._convert(content[media]["schema"]))
        schema["components"] = self.components
        self.jsonschema.validate(body, schema)


def skip(why):
    """A missing prerequisite: skipped (CTest's code 77), but a failure under CI=true."""
    import sys
    print("skipped: " + why)
    sys.exit(1 if os.environ.get("CI") == "true" else 77)


def report(failures):
    """Prints each failure and the closing count; the script's exit status."""
    for f in failures:
        print("FAIL: " + f)
    print(f"{0 if failures else 1} passed, {1 if failures else 0} failed")
    return 1 if failures else 0


def journal_lines(path):
    """The journal's lines, parsed: up to the zero bytes that a running (or killed) server
    keeps written ahead of its last line."""
    with open(path, "rb") as f:
        data = f.read().split(b"\0", 1)[0]
    return [json.loads(line) for line in data.decode().splitlines()]


def tempdir():
    return tempfile.mkdtemp(prefix="chop-serve-test-")


def make_certificate(directory):
    """A self-signed certificate for 127.0.0.1 made with the openssl tool: (cert, key)."""
    if not shutil.which("openssl"):
        skip("the openssl tool is missing (scripts/deps.sh test installs it)")
    cert, key = os.path.join(directory, "cert.pem"), os.path.join(directory, "key.pem")
    subprocess.run(["openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes",
                    "-keyout", key, "-out", cert, "-days", "2", "-subj", "/CN=chop serve test",
                    "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost"], check=True, capture_output=True)
    return cert, key


def new_credential(tokens, role, name):
    """`chop serve --new-credential ROLE NAME --tokens FILE`: the token it prints."""
    r = subprocess.run([TOOL, "serve", "--new-credential", role, name, "--tokens", tokens], capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"--new-credential {role} {name}: {r.returncode} {r.stderr}")
    return r.stdout.strip()
