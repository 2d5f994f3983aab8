#!/usr/bin/env bash
# Fresh-machine set-up time and .venv size, then the second (no-op) run, on a clean clone.
#   bench/bench_setup.sh            (uses pip's cache as this machine has it)
#   PIP_NO_CACHE_DIR=1 bench/bench_setup.sh   (no pip cache: every wheel fetched again)
set -eo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$(mktemp -d /tmp/ts_setup_bench.XXXX)"
git clone -q "$root" "$work/ws"
cd "$work/ws"
s=$(date +%s.%N); ./scripts/bootstrap.sh >/dev/null 2>&1; e=$(date +%s.%N)
first=$(echo "$e - $s" | bc)
s=$(date +%s.%N); ./scripts/bootstrap.sh >/dev/null 2>&1; e=$(date +%s.%N)
second=$(echo "$e - $s" | bc)
size=$(du -sm .venv | cut -f1)
echo "| first run (fresh clone, no .venv) | ${first} s |"
echo "| second run (nothing to do) | ${second} s |"
echo "| .venv size | ${size} MB |"
rm -rf "$work"
