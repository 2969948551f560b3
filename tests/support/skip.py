"""The one way a Python test skips (the C++ tests have skip.h, the shell and CMake tests
skip.sh, the JavaScript tests skip.js).

A test skips only when a prerequisite is missing (../shared, a tool, a Python package).
CI installs every prerequisite and sets CI=true: there a skip is a failure, so a check
that stopped finding its prerequisite fails the run instead of passing on nothing.

    from skip import skip          # tests/support on sys.path
    if not os.path.exists(SHARED):
        skip("the shared JSHOP2 examples are absent")

Under pytest it is pytest.skip() (pytest.fail() under CI=true); in a unittest case
(rostest), pass the case: skip(why, case=self); in a script CTest runs, it exits with
CTest's skip code 77 (1 under CI=true)."""
import os
import sys


def skips_are_failures():
    """CI sets CI=true (GitHub Actions, GitLab and this project's .ci/run all do)."""
    return os.environ.get("CI") == "true"


def skip(why, case=None):
    failing = skips_are_failures()
    message = f"{why} (CI=true: a skip fails the run)" if failing else why
    if os.environ.get("PYTEST_CURRENT_TEST"):
        import pytest
        if failing:
            pytest.fail(message)
        pytest.skip(why)
    if case is not None:
        if failing:
            case.fail(message)
        case.skipTest(why)
    print("skipped: " + message, flush=True)
    sys.exit(1 if failing else 77)
