#!/usr/bin/env python3
"""One care-home robot's skills for `chop serve`, in the Python standard library: claims
its robot's next action (POST /actions/next with {"robot": NAME}, a robot credential's
token), "runs" it by sleeping its expected duration scaled down, and reports it done, or
failed with what the failure changed in the world. One connection, kept open, over HTTPS
when the URL says so (checking the server's certificate against --cacert).

  worker.py --url https://127.0.0.1:8443 --robot r2 --token-file r2.token --cacert cert.pem [--scale 0.1]

Failures: the robot's first mopping fails when --empty-bucket is given (its bucket ran
empty: the world gains (bucket-empty NAME)); the executive then plans a refill. Stops on
SIGTERM, or after --idle-exit seconds with nothing to do."""
import argparse
import http.client
import json
import signal
import ssl
import sys
import time
import urllib.parse

stopping = False


def stop(*_):
    global stopping
    stopping = True


class Api:
    def __init__(self, url, token, cacert):
        u = urllib.parse.urlparse(url)
        self.host, self.port, self.https = u.hostname, u.port, u.scheme == "https"
        self.context = ssl.create_default_context(cafile=cacert) if self.https else None
        self.token = token
        self.conn = None

    def call(self, method, path, body=None, key=None):
        headers = {"Authorization": "Bearer " + self.token, "Content-Type": "application/json"}
        if key:
            headers["Idempotency-Key"] = key
        data = json.dumps(body).encode() if body is not None else b""
        for attempt in range(2):  # a kept-alive connection the server closed: once more on a new one
            if self.conn is None:
                self.conn = (http.client.HTTPSConnection(self.host, self.port, timeout=10, context=self.context) if self.https
                             else http.client.HTTPConnection(self.host, self.port, timeout=10))
            try:
                self.conn.request(method, path, body=data, headers=headers)
                r = self.conn.getresponse()
                text = r.read().decode()
                return r.status, json.loads(text) if text else None
            except (http.client.HTTPException, OSError):
                self.conn.close()
                self.conn = None
                if attempt == 1:
                    raise
        return 0, None


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--url", required=True)
    p.add_argument("--robot", required=True)
    p.add_argument("--token-file", required=True)
    p.add_argument("--cacert", help="the server's certificate (HTTPS)")
    p.add_argument("--scale", type=float, default=0.1, help="seconds of sleep per second of expected duration")
    p.add_argument("--empty-bucket", action="store_true", help="the first mopping fails: the bucket is empty")
    p.add_argument("--idle-exit", type=float, default=0, help="exit after this many idle seconds (0: never)")
    a = p.parse_args()
    signal.signal(signal.SIGTERM, stop)
    api = Api(a.url, open(a.token_file).read().strip(), a.cacert)
    bucket_ran_empty = not a.empty_bucket
    idle_since = time.time()
    while not stopping:
        status, action = api.call("POST", "/actions/next", {"robot": a.robot})
        if status == 204:
            if a.idle_exit and time.time() - idle_since > a.idle_exit:
                break
            time.sleep(0.05)
            continue
        if status != 200:
            print(f"{a.robot}: POST /actions/next: {status} {action}", file=sys.stderr, flush=True)
            time.sleep(0.2)
            continue
        idle_since = time.time()
        time.sleep(action["duration"] * a.scale)
        key = f"outcome-{action['id']}"
        if action["name"] == "!mop" and not bucket_ran_empty:
            bucket_ran_empty = True
            body = {"add": [f"(bucket-empty {a.robot})"], "why": "the bucket is empty"}
            status, _ = api.call("POST", f"/actions/{action['id']}/failed", body, key)
            print(f"{a.robot}: {action['action']} failed: the bucket is empty", flush=True)
        else:
            status, _ = api.call("POST", f"/actions/{action['id']}/done", None, key)
            print(f"{a.robot}: {action['action']} done", flush=True)
        if status == 409:
            print(f"{a.robot}: {action['action']} was taken back (its lease ran out)", flush=True)


if __name__ == "__main__":
    main()
