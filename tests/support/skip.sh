#!/bin/sh
# The one way a shell or CMake-registered test skips (C++: skip.h, Python: skip.py,
# JavaScript: skip.js): a missing prerequisite exits with CTest's skip code 77 (the test
# sets SKIP_RETURN_CODE 77), but under CI=true, where every prerequisite is installed,
# with 1, failing the run.
#
#   sh tests/support/skip.sh "node and npm are needed"
if [ "$CI" = true ]; then
  echo "skipped: $* (CI=true: a skip fails the run)"
  exit 1
fi
echo "skipped: $*"
exit 77
