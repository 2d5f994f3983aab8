"""Message conversions of the reproduction node (no DDS)."""

import numpy as np
import pytest
from std_msgs.msg import Header
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ts_reproduction.conversions import blending_from_message, joint_trajectory, task_path
from ts_reproduction.errors import InputError


def test_joint_trajectory_and_path() -> None:
    q = np.arange(12.0).reshape(4, 3) / 10
    msg = joint_trajectory(['a', 'b', 'c'], q, 0.25, Header(frame_id='world'))
    assert list(msg.joint_names) == ['a', 'b', 'c']
    assert [list(p.positions) for p in msg.points] == q.tolist()
    assert msg.points[3].time_from_start.sec == 0
    assert msg.points[3].time_from_start.nanosec == 750_000_000
    path = task_path(np.ones((5, 3)), Header(frame_id='world'))
    assert len(path.poses) == 5 and path.header.frame_id == 'world'
    assert path.poses[0].pose.position.z == 1.0


def test_blending_round_trip_and_errors() -> None:
    msg = JointTrajectory(joint_names=['s/x', 's/y'])
    for row in ([1.0, 0.5], [0.2, 0.1]):
        msg.points.append(JointTrajectoryPoint(positions=row))
    names, B = blending_from_message(msg)
    assert names == ['s/x', 's/y'] and B.tolist() == [[1.0, 0.5], [0.2, 0.1]]
    msg.points.append(JointTrajectoryPoint(positions=[1.0]))
    with pytest.raises(InputError, match='do not all have 2'):
        blending_from_message(msg)
    with pytest.raises(InputError, match='no dimensions'):
        blending_from_message(JointTrajectory())
