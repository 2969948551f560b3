#!/usr/bin/env bash
# The home-robot demo: the plan plain JSHOP2 semantics give, then the plan by priority
# with its schedule next to the request order and the JSHOP2 order.
#   bash examples/home/demo.sh path/to/chop
set -euo pipefail
chop=${1:-chop}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

echo "== Without priorities: chop plan domain.jshop problem.jshop"
"$chop" plan "$here/domain.jshop" "$here/problem.jshop"

echo "== With priorities: chop plan domain.jshop problem.jshop --priorities home.priorities --schedule"
"$chop" plan "$here/domain.jshop" "$here/problem.jshop" --priorities "$here/home.priorities" --schedule
