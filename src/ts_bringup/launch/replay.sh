#!/usr/bin/env bash
# Replay a bag into whatever graph is running (or into nothing) and record chosen topics.
#   replay.sh BAG [--record OUT TOPIC...] [-- BAG_PLAY_OPTIONS...]
# Starts bag_record first (when asked), waits for it, plays the bag, then stops the recorder.
# Every child is stopped when the script exits or is interrupted.
set -eo pipefail
# shellcheck disable=SC1091
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

usage() { echo "usage: replay.sh BAG [--record OUT TOPIC...] [-- BAG_PLAY_OPTIONS...]" >&2; exit 2; }
[ $# -ge 1 ] || usage
bag="$1"; shift
out=""; topics=(); play_opts=()
while [ $# -gt 0 ]; do
  case "$1" in
    --record) out="$2"; shift 2
              while [ $# -gt 0 ] && [ "$1" != "--" ]; do topics+=("$1"); shift; done ;;
    --) shift; play_opts=("$@"); break ;;
    *) usage ;;
  esac
done

if [ -n "$out" ]; then
  ts_start recorder bag_record -o "$out" --topics "${topics[@]}"
  ts_wait_log recorder "recording to" 20
fi
ts_start player bag_play "$bag" "${play_opts[@]}"
wait "$(ts_pid player)" || { rc=$?; cat "$TS_LOG_DIR/player.log" >&2; exit "$rc"; }
grep "bag_play:" "$TS_LOG_DIR/player.log"
if [ -n "$out" ]; then
  sleep 0.5
  kill -INT "$(ts_pid recorder)" 2>/dev/null || true
  wait "$(ts_pid recorder)" || true
  grep "bag_record: wrote" "$TS_LOG_DIR/recorder.log" || true
fi
