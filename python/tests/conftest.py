# Shared by the Python tests: where the sources, the shared JSHOP2 files and the chop
# binary are (CTest passes them in the environment), and the skip rule: a missing
# prerequisite skips, except under CI=true where it fails the run (tests/support/skip.py).
import os
import pathlib
import subprocess
import sys

SOURCE = pathlib.Path(os.environ.get("CHOP_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(SOURCE / "tests" / "support"))
from skip import skip  # noqa: E402
SHARED = pathlib.Path(os.environ.get("CHOP_SHARED_DIR", SOURCE.parent / "shared"))
TOOL = os.environ.get("CHOP_TOOL", "")
EXAMPLES = SOURCE / "examples"


def need(condition, why):
    if not condition:
        skip(why)


def run_tool(*args):
    need(TOOL and os.path.exists(TOOL), "the chop binary (CHOP_TOOL) is not there")
    return subprocess.run([TOOL, *map(str, args)], capture_output=True, text=True, timeout=300)
