#!/usr/bin/env bash
# Environment every script and test of this workspace runs with: DDS on loopback, a private
# domain id unless the caller chose one, the workspace Fast DDS profile, logs out of ~/.ros.
# Source it; it only exports variables.
_ts_env_dir="$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")"
# The workspace's venv and its executables come first on PATH (no activation needed).
_ts_workspace="$(cd "$_ts_env_dir/../../.." && pwd)"
if [ -x "$_ts_workspace/.venv/bin/python" ]; then
  case ":$PATH:" in *":$_ts_workspace/.venv/bin:"*) ;; *) PATH="$_ts_workspace/.venv/bin:$PATH" ;; esac
  export PATH
fi
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
if [ -z "${ROS_DOMAIN_ID:-}" ]; then
  ROS_DOMAIN_ID=$(( ($$ % 100) + 1 ))
fi
export ROS_DOMAIN_ID
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$_ts_env_dir/../config/fastdds.xml}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-${TMPDIR:-/tmp}/ts_ros_log}"
export PYTHONUNBUFFERED=1
unset _ts_env_dir _ts_workspace
