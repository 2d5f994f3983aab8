#!/usr/bin/env bash
# The README's test command: set up the workspace (idempotent), lint, then run every test.
#   ./test.sh            all tests
#   ./test.sh -k bag     extra arguments go to pytest
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/bootstrap.sh"
cd "$root"
# shellcheck disable=SC1091
source "$root/src/ts_bringup/launch/env.sh"
"$root/.venv/bin/ruff" check --quiet src test bench
set +e
"$root/.venv/bin/python" -m pytest -q -rfER --rerun-show-tracebacks "$@"  # R: name any rerun test (with why it failed first) in the summary
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "test.sh: pytest collected no tests" >&2
fi
exit "$rc"
