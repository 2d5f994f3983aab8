#!/usr/bin/env bash
# Environment every script and test of this workspace runs with: DDS on loopback, a private
# domain id unless the caller chose one, the workspace Fast DDS profile, logs out of ~/.ros.
# Source it; it only exports variables.
_ts_env_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
if [ -z "${ROS_DOMAIN_ID:-}" ]; then
  ROS_DOMAIN_ID=$(( ($$ % 100) + 1 ))
fi
export ROS_DOMAIN_ID
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$_ts_env_dir/../config/fastdds.xml}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-${TMPDIR:-/tmp}/ts_ros_log}"
export PYTHONUNBUFFERED=1
unset _ts_env_dir
