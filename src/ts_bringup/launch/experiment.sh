#!/usr/bin/env bash
# The main job: run the experiment on a bag (default: the bundled bags/leapfrog).
#   experiment.sh [BAG] [--rate R]
set -eo pipefail
# shellcheck disable=SC1091
source "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")/lib.sh"
workspace="$(cd "$TS_LAUNCH_DIR/../../.." && pwd)"
bag="${1:-$workspace/bags/leapfrog}"
[ $# -gt 0 ] && shift
if [ ! -d "$bag" ]; then
  echo "experiment: bag $bag does not exist (bundled bags are in $workspace/bags/)" >&2
  exit 2
fi
bag_info "$bag" || exit 2
echo "[experiment] replaying $bag" >&2
bag_play "$bag" "$@"
