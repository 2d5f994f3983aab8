"""Conversion between the pool's core types and ROS messages (the only module of ts_pool that
knows message layouts; docs/topics.md).

``/tracker/objects`` is read with ts_tracker's ``markers_to_observations``. The pool is published
as one ``JointTrajectory`` per demonstration on ``/task_space_pool/demonstrations`` and a YAML
``String`` on ``/task_space_pool/description``; :func:`messages_to_pool` rebuilds the identical
:class:`TaskSpacePool` (float64 values are carried exactly).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import yaml
from builtin_interfaces.msg import Duration
from std_msgs.msg import Header, String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from visualization_msgs.msg import MarkerArray

from ts_tracker.conversions import markers_to_observations, stamp_to_seconds

from .demonstration import Observation
from .errors import PoolMessageError
from .pool import PoolDemonstration, TaskSpacePool, task_spaces_from_description

FRAME_PREFIX = 'demonstration/'
BOUNDARY_TOPIC = '/demonstration/boundary'
BOUNDARY_TYPE = 'std_msgs/msg/Header'
BOUNDARY_DEPTH = 10  # latched: a late joiner gets the recent boundaries, not only the last


def tracker_objects(msg: MarkerArray) -> tuple[float, dict[str, Observation]]:
    """``/tracker/objects`` -> (stamp_s, {name: (position, quaternion)}) (ts_tracker layout)."""
    return markers_to_observations(msg)


def boundary_message(stamp_ns: int, index: int) -> Header:
    """``/demonstration/boundary``: demonstration ``index`` (-1: none) runs from ``stamp_ns``
    (the clock of the image and marker stamps) on."""
    stamp_ns = int(stamp_ns)
    header = Header(frame_id=f'{FRAME_PREFIX}{int(index) if index >= 0 else -1}')
    header.stamp.sec, header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    return header


def boundary_from_message(msg: Header) -> tuple[float, int]:
    """``/demonstration/boundary`` -> (stamp_s, index); PoolMessageError if malformed."""
    frame = str(msg.frame_id)
    if not frame.startswith(FRAME_PREFIX):
        raise PoolMessageError(f'demonstration boundary frame_id {frame!r} is not '
                               f"'{FRAME_PREFIX}<index>'")
    try:
        index = int(frame[len(FRAME_PREFIX):])
    except ValueError:
        raise PoolMessageError(f'demonstration boundary frame_id {frame!r}: the index is not '
                               'an integer') from None
    stamp = stamp_to_seconds(msg.stamp)
    if stamp <= 0:
        raise PoolMessageError('demonstration boundary without a time stamp')
    return float(stamp), index


def log_time_seconds(t_ns: int) -> float:
    """A bag log time (ns) in seconds, computed as message stamps are (``stamp_to_seconds``),
    so that a frame stamped at a boundary's log time compares equal to it."""
    sec, nanosec = divmod(int(t_ns), 1_000_000_000)
    return float(sec) + 1e-9 * float(nanosec)


def seconds_to_duration(t: float) -> Duration:
    """Seconds (>= 0) -> builtin_interfaces/Duration."""
    ns = round(float(t) * 1e9)
    return Duration(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def pool_to_messages(pool: TaskSpacePool) -> tuple[list[JointTrajectory], String]:
    """The pool -> (one JointTrajectory per demonstration, description String)."""
    names = pool.dimension_names
    trajectories = []
    for d in pool.demonstrations:
        msg = JointTrajectory()
        msg.header = Header(frame_id=f'{FRAME_PREFIX}{d.index}')
        msg.joint_names = list(names)
        for t, row in zip(d.times, d.values, strict=True):
            msg.points.append(JointTrajectoryPoint(
                positions=[float(v) for v in row], time_from_start=seconds_to_duration(t)))
        trajectories.append(msg)
    return trajectories, String(data=description_yaml(pool.description()))


def description_yaml(desc: Mapping[str, Any]) -> str:
    """The description mapping as YAML text."""
    return yaml.safe_dump(dict(desc), sort_keys=False, default_flow_style=None)


def parse_description(msg: String) -> dict[str, Any]:
    """``/task_space_pool/description`` -> mapping; raises PoolMessageError if malformed."""
    try:
        desc = yaml.safe_load(msg.data)
    except yaml.YAMLError as err:
        raise PoolMessageError(f'pool description is not YAML: {err}') from None
    if not isinstance(desc, dict) or not isinstance(desc.get('task_spaces'), list):
        raise PoolMessageError('pool description has no task_spaces list')
    for key in ('objects', 'demonstrations', 'dt'):
        if key not in desc:
            raise PoolMessageError(f'pool description lacks {key!r}')
    return desc


def trajectory_index(msg: JointTrajectory) -> int:
    """Demonstration index of a pool trajectory (from ``header.frame_id``)."""
    frame = msg.header.frame_id
    if not frame.startswith(FRAME_PREFIX):
        raise PoolMessageError(f'pool trajectory frame_id {frame!r} is not demonstration/<index>')
    try:
        return int(frame[len(FRAME_PREFIX):])
    except ValueError:
        raise PoolMessageError(f'pool trajectory frame_id {frame!r} has no integer index') from None


def messages_to_pool(trajectories: Mapping[int, JointTrajectory] | Sequence[JointTrajectory],
                     description: String | Mapping[str, Any]) -> TaskSpacePool:
    """Rebuild the pool from its messages (the demonstrations the description lists)."""
    desc = description if isinstance(description, Mapping) else parse_description(description)
    try:
        spaces = task_spaces_from_description(dict(desc))
    except Exception as err:
        raise PoolMessageError(f'pool description: {err}') from None
    if isinstance(trajectories, Mapping):
        by_index = dict(trajectories)
    else:
        by_index = {trajectory_index(m): m for m in trajectories}
    names = [d for s in spaces for d in s.dimension_names]
    dt = float(desc['dt'])
    salients = {int(k): v for k, v in (desc.get('salient_objects') or {}).items()}
    others = {int(k): v for k, v in (desc.get('other_objects') or {}).items()}
    demos = []
    for index in desc['demonstrations']:
        index = int(index)
        msg = by_index.get(index)
        if msg is None:
            raise PoolMessageError(f'pool trajectory of demonstration {index} is missing')
        if list(msg.joint_names) != names:
            raise PoolMessageError(
                f'pool trajectory of demonstration {index} has {len(msg.joint_names)} joint names '
                f'that do not match the description ({len(names)} dimensions)')
        if not msg.points:
            raise PoolMessageError(f'pool trajectory of demonstration {index} has no points')
        values = np.array([p.positions for p in msg.points], dtype=float)
        if values.ndim != 2 or values.shape[1] != len(names):
            raise PoolMessageError(
                f'pool trajectory of demonstration {index}: points do not all have '
                f'{len(names)} positions')
        if not np.all(np.isfinite(values)):
            bad = int(np.argwhere(~np.isfinite(values))[0][0])
            raise PoolMessageError(
                f'pool trajectory of demonstration {index} holds NaN or inf (point {bad})')
        demos.append(PoolDemonstration(index=index, times=np.arange(len(values)) * dt,
                                       values=values, salient=salients.get(index),
                                       other=others.get(index)))
    rejected = [(int(k), str(v)) for k, v in (desc.get('rejected') or {}).items()]
    return TaskSpacePool(spaces, demos, dt, [str(o) for o in desc['objects']], rejected)
