"""Conversion between ts_reproduction's core types and ROS messages (the package's only module
that knows message layouts; docs/topics.md)."""

from __future__ import annotations

import numpy as np
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from numpy.typing import NDArray
from std_msgs.msg import Header
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint
from visualization_msgs.msg import MarkerArray

from ts_reproduction.errors import InputError


def duration(t: float) -> Duration:
    sec = int(np.floor(t))
    return Duration(sec=sec, nanosec=round((t - sec) * 1e9) % 1_000_000_000)


def joint_trajectory(names: list[str], q: NDArray[np.float64], dt: float,
                     header: Header | None = None) -> JointTrajectory:
    """``/reproduction/joint_trajectory``: robot joint positions (rad) every ``dt`` seconds."""
    msg = JointTrajectory()
    if header is not None:
        msg.header = header
    msg.joint_names = list(names)
    for k, row in enumerate(np.asarray(q, dtype=float)):
        msg.points.append(JointTrajectoryPoint(positions=[float(v) for v in row],
                                               time_from_start=duration(k * dt)))
    return msg


def task_path(points: NDArray[np.float64], header: Header) -> Path:
    """``/reproduction/task_path``: the reproduced hand (held object) path in ``world``."""
    msg = Path(header=header)
    for p in np.asarray(points, dtype=float):
        pose = PoseStamped(header=header)
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = map(float, p)
        pose.pose.orientation.w = 1.0
        msg.poses.append(pose)
    return msg


def blending_from_message(msg: JointTrajectory) -> tuple[list[str], NDArray[np.float64]]:
    """``/task_space_selector/blending`` -> (dimension names, B (T, D))."""
    names = list(msg.joint_names)
    if not names or not msg.points:
        raise InputError('blending message has no dimensions or no points')
    rows = [list(p.positions) for p in msg.points]
    if any(len(r) != len(names) for r in rows):
        raise InputError(f'blending points do not all have {len(names)} values')
    B = np.array(rows, dtype=float)
    if not np.all(np.isfinite(B)):
        raise InputError('blending holds NaN or inf')
    return names, B


def scene_from_markers(msg: MarkerArray) -> tuple[float, dict[str, NDArray[np.float64]]]:
    """``/tracker/objects`` -> (stamp_s, {object: position (3,)})."""
    from ts_pool.conversions import tracker_objects

    stamp, obs = tracker_objects(msg)
    return stamp, {name: np.asarray(pq[0], dtype=float) for name, pq in obs.items()}
