"""The power-cut test of `chop serve --journal`: durability proved, not assumed.

A SIGKILL alone cannot tell a server that flushes its journal from one that does not:
the kernel keeps whatever was written. So the server runs under an LD_PRELOAD shim
(journal_shim.cpp) that logs every journal write and flush and every reply, and each
kill is made a power cut: the test rebuilds the journal file as a disk would hold it
after losing power at that moment, keeping the writes a completed fdatasync covers and,
of the others, none, a prefix (torn at a random byte), or a random choice of them, each
possibly torn. Then the server starts again on that file.

Each cut: clients submit requests, a robot claims actions and reports them done or
failed, a sensor reports world changes, each call with its own Idempotency-Key, until a
kill at a random moment. Checked for every cut:
- every reply that followed journal writes of its thread came after a flush covering
  them (the shim's R records), and every acknowledged call's line has such a reply;
- the restarted server starts: it refuses nothing it wrote;
- the journal it holds begins with every line the flushes covered, byte for byte;
- every acknowledged call is in it (by key; a claimed action by its "next" line), its
  retry with the same key is answered from the journal (Idempotent-Replayed), and every
  acknowledged request is there with its task (GET /requests/{id});
- the shim saw no journal call it does not model.

CHOP_POWER_CUTS cuts (default 40; bench/power_cut_soak.sh runs 500 and more), seed
CHOP_POWER_CUT_SEED. CHOP_JOURNAL_SHIM is the shim's path (CTest passes it)."""
import http.client
import json
import os
import random
import shutil
import struct
import sys
import threading
import time

from serve_support import report, Server, skip, tempdir

CUTS = int(os.environ.get("CHOP_POWER_CUTS", "40"))
SEED = int(os.environ.get("CHOP_POWER_CUT_SEED", "23"))
SHIM = os.environ.get("CHOP_JOURNAL_SHIM", "")
CUTS_PER_JOURNAL = 10  # then a new journal, so that replay at start stays short
TASKS = ("(send_water person1)", "(open_tv tv)", "(emergency_fall person2)", "(cleanhouse house)")
WORLD = ({"add": ["(on-floor person2)"]}, {"add": ["(dirty kitchen)"]}, {"delete": ["(dirty hall)"]})
RECORD = struct.Struct("<cIQQQ")


def read_log(path):
    """The shim's records: (type, tid, seq, offset, length, data)."""
    out = []
    with open(path, "rb") as f:
        raw = f.read()
    pos = 0
    while pos + RECORD.size <= len(raw):
        kind, tid, seq, offset, length = RECORD.unpack_from(raw, pos)
        pos += RECORD.size
        data = b""
        if kind == b"P":
            if pos + length > len(raw):
                break  # the kill came while the shim wrote this record: the write is unflushed anyway
            data = raw[pos:pos + length]
            pos += length
        out.append((kind.decode(), tid, seq, offset, length, data))
    return out


def apply(image, record, keep=None):
    """One journal write (or its first `keep` bytes) on a bytearray holding the file."""
    kind, _, _, offset, length, data = record
    if kind == "T":
        del image[offset:]
        image.extend(b"\0" * (offset - len(image)))
        return
    n = length if keep is None else keep
    if n <= 0:
        return
    if offset > len(image):
        image.extend(b"\0" * (offset - len(image)))
    image[offset:offset + n] = data[:n] if kind == "P" else b"\0" * n


def lines_of(image):
    """The whole lines before the first zero byte, as bytes with their newlines."""
    text = bytes(image).split(b"\0", 1)[0]
    return text[:text.rfind(b"\n") + 1]


def power_cut(base, records, rng):
    """The file a disk holds after a power cut at the end of the log, and the part of it
    that the completed flushes covered. Unflushed writes: all dropped, kept up to a
    random byte, or each kept, torn or dropped at random."""
    durable = max([r[2] for r in records if r[0] == "E"], default=0)
    writes = [r for r in records if r[0] in "PZT"]
    image = bytearray(base)
    for r in writes:
        if r[2] <= durable:
            apply(image, r)
    flushed = lines_of(image)
    pending = [r for r in writes if r[2] > durable]
    mode = rng.choice(("drop", "tear", "scatter"))
    if mode == "tear" and pending:
        cut = rng.randint(0, sum(r[4] for r in pending))
        for r in pending:
            if cut <= 0:
                break
            apply(image, r, min(cut, r[4]))
            cut -= r[4]
    elif mode == "scatter":
        for r in pending:
            roll = rng.random()
            if roll < 0.4:
                apply(image, r)
            elif roll < 0.7:
                apply(image, r, rng.randint(0, r[4]))
    return bytes(image), flushed, mode, len(pending)


class Cut:
    """One life of the server: the calls made and acknowledged until the kill."""

    def __init__(self, server, number, rng):
        self.server = server
        self.number = number
        self.rng = random.Random(rng.random())
        self.lock = threading.Lock()
        self.acked = []        # (key or None, op, detail): calls answered 2xx that changed something
        self.claimed = set()   # action ids handed to the robot in this life
        self.dead = threading.Event()

    def call(self, method, path, body=None, key=None):
        headers = {"Idempotency-Key": key} if key else None
        try:
            return self.server.call(method, path, body, headers=headers, timeout=5)[::2]
        except (ConnectionError, OSError, TimeoutError, http.client.HTTPException):
            self.dead.set()
            return None, None

    def ack(self, key, op, detail):
        with self.lock:
            self.acked.append((key, op, detail))

    def submitter(self, who):
        n = 0
        while not self.dead.is_set():
            key, task = f"cut{self.number}-s{who}-{n}", self.rng.choice(TASKS)
            status, reply = self.call("POST", "/requests", {"task": task}, key)
            if status == 201:
                self.ack(key, "submit", (reply["id"], task))
            elif status is not None:
                raise AssertionError(f"POST /requests: {status} {reply}")
            n += 1

    def robot(self):
        n = 0
        while not self.dead.is_set():
            status, a = self.call("POST", "/actions/next")
            if status == 204:
                time.sleep(0.001)
                continue
            if status is None:
                return
            assert status == 200, (status, a)
            if a["id"] not in self.claimed:
                self.claimed.add(a["id"])
                self.ack(None, "next", a["id"])
            outcome = "failed" if self.rng.random() < 0.2 else "done"
            key = f"cut{self.number}-r{n}"
            body = {"why": "slipped"} if outcome == "failed" else None
            status, reply = self.call("POST", f"/actions/{a['id']}/{outcome}", body, key)
            if status == 200:
                self.ack(key, outcome, a["id"])
            elif status is not None:
                raise AssertionError(f"POST /actions/{a['id']}/{outcome}: {status} {reply}")
            n += 1

    def sensor(self):
        n = 0
        while not self.dead.is_set():
            key, change = f"cut{self.number}-w{n}", self.rng.choice(WORLD)
            status, reply = self.call("POST", "/world", change, key)
            if status == 200:
                self.ack(key, "world", change)
            elif status is not None:
                raise AssertionError(f"POST /world: {status} {reply}")
            n += 1
            time.sleep(0.002)

    def run(self, errors):
        def guarded(f, *args):
            try:
                f(*args)
            except Exception as e:  # noqa: BLE001 - reported by main()
                errors.append(f"cut {self.number}: {e!r}")
                self.dead.set()
        threads = [threading.Thread(target=guarded, args=(self.submitter, w)) for w in range(2)]
        threads += [threading.Thread(target=guarded, args=(self.robot,)), threading.Thread(target=guarded, args=(self.sensor,))]
        for t in threads:
            t.start()
        time.sleep(self.rng.uniform(0.005, 0.08))
        self.server.proc.kill()  # SIGKILL
        self.server.proc.wait()
        self.dead.set()
        for t in threads:
            t.join()


def line_ends(text):
    """Each journal line of `text` parsed, with the offset just past its newline."""
    out, pos = [], 0
    for raw in text.split(b"\n")[:-1]:
        pos += len(raw) + 1
        out.append((json.loads(raw), pos))
    return out


def start(workdir, journal, log):
    """`chop serve` under the shim, logging to `log`."""
    env = {"LD_PRELOAD": SHIM, "CHOP_SHIM_JOURNAL": journal, "CHOP_SHIM_LOG": log,
           # An ASan build: the shim is preloaded ahead of the sanitizer's runtime.
           "ASAN_OPTIONS": (os.environ.get("ASAN_OPTIONS", "") + ":verify_asan_link_order=0").lstrip(":")}
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        return Server(workdir, journal=journal, token_file=os.path.join(workdir, "token"))
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k)
            else:
                os.environ[k] = v


class Tally:
    def __init__(self):
        self.cuts = self.acked = self.checked_replies = self.flushed_lines = self.lost = 0
        self.modes = {}


def check_cut(cut, base, records, failures, tally):
    """The shim's view of one life: replies after flushes, nothing unmodelled."""
    tag = f"cut {cut.number}"
    for r in records:
        if r[0] == "X":
            failures.append(f"{tag}: the server made a journal call the shim does not model (code {r[3]})")
    late = [r[3] for r in records if r[0] == "R" and r[4] != 1]
    if late:
        failures.append(f"{tag}: {len(late)} replies went to a socket before the journal lines they follow were flushed "
                        f"(lines ending at bytes {', '.join(map(str, late[:5]))}{', ...' if len(late) > 5 else ''})")
    written = bytearray(base)
    for r in records:
        if r[0] in "PZT":
            apply(written, r)
    ends = {}  # a call's identity (its key; a claim: ("next", action)) -> where its line ends
    for line, end in line_ends(lines_of(written)):
        ident = ("next", line["action"]) if line["op"] == "next" else line.get("key")
        if ident:
            ends.setdefault(ident, end)
    replies = {r[3] for r in records if r[0] == "R" and r[4] == 1}
    earlier = len(lines_of(base))  # the lines of earlier lives end up to here
    unwritten, unflushed = [], []
    for key, op, detail in cut.acked:
        end = ends.get(key if key else ("next", detail))
        if end is None:
            if key:
                unwritten.append(f"{op} {key}")
            continue  # a claim of an action already running: its line is from an earlier life
        if end <= earlier:
            continue  # written in an earlier life
        if end not in replies:
            unflushed.append(f"{op} {key or detail}")
        else:
            tally.checked_replies += 1
    if unwritten:
        failures.append(f"{tag}: {len(unwritten)} acknowledged calls were never written to the journal: " + ", ".join(unwritten[:5]))
    if unflushed:
        failures.append(f"{tag}: {len(unflushed)} acknowledged calls had no reply after a flush covering their line: "
                        + ", ".join(unflushed[:5]) + (", ..." if len(unflushed) > 5 else ""))


def check_restart(prev, server, journal, flushed, failures, tally):
    """The restarted server against the cut before: what it holds and answers."""
    tag = f"restart after cut {prev.number}"
    with open(journal, "rb") as f:
        held = lines_of(f.read())
    if not held.startswith(flushed):
        failures.append(f"{tag}: the journal lost lines that a flush covered ({len(flushed)} bytes flushed, {len(held)} held)")
        tally.lost += 1
    tally.flushed_lines += flushed.count(b"\n")
    lines = [line for line, _ in line_ends(held)]
    keys = {line["key"] for line in lines if line.get("key")}
    claims = {line["action"] for line in lines if line["op"] == "next"}
    missing = []
    for key, op, detail in prev.acked:
        tally.acked += 1
        if (key and key not in keys) or (not key and detail not in claims):
            missing.append(f"{op} {key or detail}")
    if missing:
        failures.append(f"{tag}: {len(missing)} of {len(prev.acked)} acknowledged calls are not in the journal: "
                        + ", ".join(missing[:5]) + (", ..." if len(missing) > 5 else ""))
        tally.lost += len(missing)
    submits = [(k, d) for k, op, d in prev.acked if op == "submit"]
    gone = []
    for key, (rid, task) in submits:
        status, _, reply = server.call("GET", f"/requests/{rid}")
        if status != 410 and (status != 200 or reply["task"] != task):
            gone.append(f"{rid} {task}: {status} {reply.get('task', reply) if isinstance(reply, dict) else reply}")
    if gone:
        failures.append(f"{tag}: {len(gone)} acknowledged requests are not held: GET /requests/" + "; ".join(gone[:3]))
    for key, op, detail in random.Random(prev.number).sample(prev.acked, min(3, len(prev.acked))):
        if not key:
            continue
        if op == "submit":
            call = ("POST", "/requests", {"task": detail[1]})
        elif op in ("done", "failed"):
            call = ("POST", f"/actions/{detail}/{op}", {"why": "slipped"} if op == "failed" else None)
        else:
            call = ("POST", "/world", detail)
        status, headers, reply = server.call(*call, headers={"Idempotency-Key": key})
        if status != 200 or headers.get("idempotent-replayed") != "true":
            failures.append(f"{tag}: the retry of acknowledged {op} {key} was not answered from the journal: {status} {reply}")
            tally.lost += 1


def last_restart(prev, workdir, journal, flushed, failures, tally):
    """The restart after the last cut on a journal: checked, then stopped cleanly."""
    try:
        server = start(workdir, journal, os.path.join(workdir, "shim-last.log"))
    except RuntimeError as e:
        failures.append(f"after cut {prev.number}: the server refused the journal a power cut left: {e}")
        return
    check_restart(prev, server, journal, flushed, failures, tally)
    server.stop()


def main():
    if not SHIM or not os.path.exists(SHIM):
        skip("the journal shim (CHOP_JOURNAL_SHIM) is not built")
    t0 = time.time()
    rng = random.Random(SEED)
    failures, errors = [], []
    tally = Tally()
    workdir = journal = None
    prev = flushed = None
    for number in range(CUTS):
        if number % CUTS_PER_JOURNAL == 0:
            if prev is not None:  # the last cut on this journal: its restart, before the next journal
                last_restart(prev, workdir, journal, flushed, failures, tally)
                shutil.rmtree(workdir, ignore_errors=True)
            workdir = tempdir()
            journal = os.path.join(workdir, "journal")
            prev = flushed = None
        log = os.path.join(workdir, f"shim-{number}.log")
        with open(journal, "ab") as f:
            pass
        with open(journal, "rb") as f:
            base = f.read()
        try:
            server = start(workdir, journal, log)
        except RuntimeError as e:
            failures.append(f"cut {number}: the server refused the journal a power cut left: {e}")
            prev = None
            break
        if prev is not None:
            check_restart(prev, server, journal, flushed, failures, tally)
        cut = Cut(server, number, rng)
        cut.run(errors)
        server.kill()  # dead already: closes its pipes
        records = read_log(log)
        check_cut(cut, base, records, failures, tally)
        image, flushed, mode, pending = power_cut(base, records, rng)
        tally.modes[mode] = tally.modes.get(mode, 0) + 1
        with open(journal, "wb") as f:
            f.write(image)
        tally.cuts += 1
        prev = cut
        os.remove(log)
        if len(failures) > 30:  # enough to see what is wrong
            break
    if prev is not None:
        last_restart(prev, workdir, journal, flushed, failures, tally)
    if workdir and not failures and not errors:
        shutil.rmtree(workdir, ignore_errors=True)
    failures = errors + failures
    print(f"power-cut test: {tally.cuts} power cuts (SIGKILL, then unflushed journal bytes dropped or torn: "
          + ", ".join(f"{n} {m}" for m, n in sorted(tally.modes.items()))
          + f"); {tally.acked} acknowledged calls checked after restart, {tally.checked_replies} replies seen to follow "
          f"their flush, {tally.flushed_lines} flushed lines kept; lost {tally.lost}; {time.time() - t0:.1f} s", flush=True)
    return report(failures)


if __name__ == "__main__":
    sys.exit(main())
