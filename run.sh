#!/usr/bin/env bash
# The README's main-job command: set up the workspace (idempotent), then run the experiment on a
# bag (default: the bundled bags/leapfrog).
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
"$root/scripts/bootstrap.sh"
exec "$root/src/ts_bringup/launch/experiment.sh" "$@"
