"""Every skip goes through its language's helper, which fails under CI=true:
tests/support/skip.h (CHOP_SKIP), skip.py, skip.sh and skip.js. This test fails when a
file of the test tree skips another way: GTEST_SKIP, pytest.skip and its marks,
unittest's skip decorators, skipTest and SkipTest, or CTest's skip code 77 given by hand.

It scans tests/, python/, ros/, examples/ and bench/ (what CTest runs lives there), and
first proves on written samples that it finds each form, so that it cannot pass by
matching nothing."""
import os
import re
import sys

SOURCE = os.environ.get("CHOP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
TREES = ("tests", "python", "ros", "examples", "bench")
SUFFIXES = (".cpp", ".h", ".py", ".js", ".sh", ".cmake", ".test", ".txt")
HELPERS = {os.path.join("tests", "support", name) for name in ("skip.h", "skip.py", "skip.sh", "skip.js", "skip_lint_test.py")}
DIRECT = [
    ("GTEST_SKIP", re.compile(r"\bGTEST_SKIP\b")),
    ("pytest.skip", re.compile(r"\bpytest\s*\.\s*(skip|importorskip)\b")),
    ("pytest.mark.skip", re.compile(r"\bmark\s*\.\s*skip(if)?\b")),
    ("unittest skip", re.compile(r"\bunittest\s*\.\s*(skip\w*|SkipTest)\b|\bSkipTest\b|@\s*skip(If|Unless)?\b")),
    ("skipTest", re.compile(r"\bskipTest\s*\(")),
    ("exit code 77", re.compile(r"\bexit\s*\(?\s*(\w+\s*\?\s*\w+\s*:\s*)?77\b|\?\s*1\s*:\s*77\b|\b1\s+if\b.*\belse\s+77\b")),
]


def findings(path, text):
    out = []
    for number, line in enumerate(text.splitlines(), 1):
        for name, pattern in DIRECT:
            if pattern.search(line):
                out.append(f"{path}:{number}: skips with {name} instead of the helper: {line.strip()}")
    return out


def scan(root):
    out, files = [], 0
    for tree in TREES:
        for folder, dirs, names in os.walk(os.path.join(root, tree)):
            dirs[:] = [d for d in dirs if d not in ("node_modules", "__pycache__", ".git")]
            for name in names:
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, root)
                if not name.endswith(SUFFIXES) or rel in HELPERS:
                    continue
                with open(path, encoding="utf-8", errors="replace") as f:
                    text = f.read()
                files += 1
                out += findings(rel, text)
    return out, files


def main():
    failures = []
    samples = {
        "GTEST_SKIP": 'if (!have("dot")) GTEST_SKIP() << "no dot";',
        "pytest.skip": '    pytest.skip("no shared")',
        "pytest.mark.skip": "@pytest.mark.skipif(True, reason='x')",
        "unittest skip": "@unittest.skip('later')",
        "skipTest": "        self.skipTest('no roscore')",
        "exit code 77": "process.exit(process.env.CI === 'true' ? 1 : 77);",
        "exit code 77 ": 'return 1 if os.environ.get("CI") == "true" else 77',
    }
    for name, line in samples.items():
        if not any(name.strip() in f for f in findings("sample", line)):
            failures.append(f"the lint does not find {name} in: {line}")
    for line in ("CHOP_SKIP() << \"no dot\";", "need(shutil.which('dot'), 'no dot')", "SKIP_RETURN_CODE 77"):
        if findings("sample", line):
            failures.append(f"the lint flags a helper's use: {line}")
    for helper in sorted(HELPERS):
        if not os.path.exists(os.path.join(SOURCE, helper)):
            failures.append(f"the helper {helper} is missing")
    direct, files = scan(SOURCE)
    failures += direct
    if files < 100:
        failures.append(f"only {files} files scanned under {', '.join(TREES)}: is CHOP_SOURCE_DIR right?")
    print(f"skip lint: {files} files scanned, {len(direct)} direct skips")
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
