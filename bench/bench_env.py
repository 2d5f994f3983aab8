"""Environment for benchmark processes: loopback DDS, a private domain, the workspace profile."""

from __future__ import annotations

import itertools
import os
import tempfile
from pathlib import Path

_PROFILE = Path(__file__).resolve().parents[1] / 'src/ts_bringup/config/fastdds.xml'
_ids = itertools.count(60 + os.getpid() % 20)


def ros_bench_env() -> dict[str, str]:
    env = dict(os.environ)
    env.update(ROS_DOMAIN_ID=str(1 + next(_ids) % 100), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               FASTRTPS_DEFAULT_PROFILES_FILE=str(_PROFILE), RMW_IMPLEMENTATION='rmw_fastrtps_cpp',
               ROS_LOG_DIR=tempfile.gettempdir() + '/ts_bench_ros_log', PYTHONUNBUFFERED='1')
    return env
