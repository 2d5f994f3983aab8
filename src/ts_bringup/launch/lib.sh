#!/usr/bin/env bash
# Shell launch library: source it from a launch script.
#
#   source "$(dirname "$0")/lib.sh"
#   ts_start tracker tracker --ros-args --params-file "$TS_CONFIG/tracker.yaml"
#   ts_wait_topic /tracker/objects 10
#   ...            # children are stopped on EXIT, INT and TERM
#
# Every script that sources it keeps DDS on loopback and gets a ROS_DOMAIN_ID of its own
# unless the caller set one, and uses the workspace's Fast DDS profile.

TS_LAUNCH_DIR="$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")"
TS_CONFIG="${TS_CONFIG:-$(cd "$TS_LAUNCH_DIR/../config" && pwd)}"
export TS_CONFIG

# shellcheck disable=SC1091
source "$TS_LAUNCH_DIR/env.sh"

TS_CHILDREN=()
TS_LOG_DIR="${TS_LOG_DIR:-${TMPDIR:-/tmp}/ts_launch_$$}"
mkdir -p "$TS_LOG_DIR"

# ts_start NAME EXE [ARGS...]: start EXE in the background, output to $TS_LOG_DIR/NAME.log.
ts_start() {
  local name="$1"; shift
  local exe="$1"; shift
  ( trap - INT; exec "$exe" "$@" ) >"$TS_LOG_DIR/$name.log" 2>&1 &
  TS_CHILDREN+=("$!")
  eval "TS_PID_${name//[^A-Za-z0-9_]/_}=$!"
  echo "[launch] started $name (pid $!, log $TS_LOG_DIR/$name.log)" >&2
}

# ts_pid NAME: the PID of a started child.
ts_pid() { local v="TS_PID_${1//[^A-Za-z0-9_]/_}"; echo "${!v:-}"; }

# ts_wait_log NAME PATTERN [TIMEOUT_S]: wait until the child's log contains PATTERN.
ts_wait_log() {
  local name="$1" pattern="$2" timeout="${3:-15}"
  local deadline=$(( $(date +%s) + timeout ))
  while [ "$(date +%s)" -le "$deadline" ]; do
    grep -q -- "$pattern" "$TS_LOG_DIR/$name.log" 2>/dev/null && return 0
    local pid; pid="$(ts_pid "$name")"
    if [ -n "$pid" ] && ! kill -0 "$pid" 2>/dev/null; then
      echo "[launch] $name exited before '$pattern' (log $TS_LOG_DIR/$name.log)" >&2
      return 1
    fi
    sleep 0.1
  done
  echo "[launch] timed out after ${timeout}s waiting for '$pattern' in $name" >&2
  return 1
}

# ts_wait_topic TOPIC [TIMEOUT_S]: wait until some node in the graph publishes TOPIC.
ts_wait_topic() {
  ts_graph_wait --topic "$1" --timeout "${2:-15}"
}

# ts_wait_node NODE_NAME [TIMEOUT_S]: wait until a node of that name is in the graph.
ts_wait_node() {
  ts_graph_wait --node "$1" --timeout "${2:-15}"
}

# ts_stop_all: SIGTERM every child, wait up to 5 s, then SIGKILL what is left.
ts_stop_all() {
  local pid
  [ "${#TS_CHILDREN[@]}" -gt 0 ] || return 0
  for pid in "${TS_CHILDREN[@]}"; do
    kill -TERM "$pid" 2>/dev/null || true
    pkill -TERM -P "$pid" 2>/dev/null || true
  done
  local deadline=$(( $(date +%s) + 5 ))
  for pid in "${TS_CHILDREN[@]}"; do
    while kill -0 "$pid" 2>/dev/null && [ "$(date +%s)" -le "$deadline" ]; do sleep 0.05; done
    if kill -0 "$pid" 2>/dev/null; then
      pkill -KILL -P "$pid" 2>/dev/null || true
      kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null || true
  done
  TS_CHILDREN=()
}

trap 'ts_stop_all' EXIT
trap 'ts_stop_all; exit 130' INT
trap 'ts_stop_all; exit 143' TERM
