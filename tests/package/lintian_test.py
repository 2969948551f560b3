"""lintian, Debian's own checker, on each package: no error and no warning. A finding the
project keeps is overridden in the package (packaging/lintian/, justified in README), so
lintian still reports it as overridden and this test still sees any new one."""
import glob
import os
import shutil
import subprocess
import sys
import time

PACKAGES = os.environ["CHOP_PACKAGES_DIR"]


def main():
    if not shutil.which("lintian"):
        print("skipped: lintian is not installed (scripts/deps.sh test installs it)")
        return 1 if os.environ.get("CI") == "true" else 77
    debs = sorted(glob.glob(os.path.join(PACKAGES, "*.deb")))
    if not debs:
        print(f"FAIL: no package in {PACKAGES}")
        return 1
    start = time.monotonic()
    # --fail-on none: the exit status says whether lintian ran; the tags are judged here.
    result = subprocess.run(["lintian", "--fail-on", "none", "--display-info", "--show-overrides", *debs],
                            capture_output=True, text=True)
    print(result.stdout, end="")
    print(result.stderr, end="", file=sys.stderr)
    print(f"lintian took {time.monotonic() - start:.1f} s on {len(debs)} packages")
    if result.returncode != 0:
        print(f"FAIL: lintian exited with {result.returncode}")
        return 1
    found = [line for line in result.stdout.splitlines() if line[:2] in ("E:", "W:")]
    for line in found:
        print("FAIL: " + line)
    print(f"{len(debs) - bool(found) * len(debs)} passed, {bool(found) * len(debs)} failed")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
