"""Closed loop with ts_sim: scene_sim -> tracker -> gaze_controller -> scene_sim's neck.

The head starts looking away; once the tracker calls the shaken object salient, the gaze must
centre it within 2 degrees within 1 s (simulated time), measured with the ground truth.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from visualization_msgs.msg import MarkerArray

from ts_bringup.node_harness import in_process_ros
from ts_tracker import conversions as conv
from ts_tracker.head_kinematics import gaze_error

RELIABLE_50 = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
SENSOR = QoSProfile(depth=50, reliability=ReliabilityPolicy.BEST_EFFORT)


def gaze_latency(truth, heads, saliency, horizon_s: float = 3.0):
    """(salient object, time from it becoming salient until the gaze error is < 2 deg, errors)."""
    first = next(((t, s) for t, s in saliency if s), None)
    assert first is not None, 'no object became salient'
    t_salient, name = first
    head_t = np.array([t for t, _, _ in heads])
    errors = []
    for t, obs in truth:
        if not (t_salient <= t <= t_salient + horizon_s) or name not in obs:
            continue
        k = int(np.argmin(np.abs(head_t - t)))
        _, pan, tilt = heads[k]
        errors.append((t - t_salient, math.degrees(gaze_error(obs[name][0], pan, tilt))))
    reached = next((dt for dt, e in errors if e < 2.0), math.inf)
    return name, reached, errors


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
def test_gaze_centres_the_salient_object_within_2_degrees_in_1_s(ros_graph) -> None:
    in_process_ros(ros_graph.env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('gaze_probe', context=ctx)
    truth, heads, saliency = [], [], []
    node.create_subscription(MarkerArray, '/sim/ground_truth',
                             lambda m: truth.append(conv.markers_to_observations(m)),
                             RELIABLE_50)
    node.create_subscription(JointState, '/head/joint_states',
                             lambda m: heads.append(conv.joint_state_to_head(m)), SENSOR)

    def on_saliency(msg: DiagnosticArray) -> None:
        saliency.append((conv.stamp_to_seconds(msg.header.stamp),
                         conv.diagnostics_to_saliency(msg)[1]))

    node.create_subscription(DiagnosticArray, '/attention/saliency', on_saliency, RELIABLE_50)
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    try:
        ros_graph.start('tracker', 'tracker', '--ros-args', '-p', 'image_transport:=raw')
        ros_graph.start('gaze', 'gaze_controller')
        ros_graph.wait_log('tracker', 'tracker ready', timeout=30)
        ros_graph.wait_log('gaze', 'gaze_controller ready', timeout=30)
        ros_graph.start('sim', 'scene_sim', '--ros-args', '-p', 'scenario:=leapfrog',
                        '-p', 'real_time_factor:=0.5', '-p', 'publish_compressed:=false',
                        '-p', 'initial_pan:=-0.35', '-p', 'loop:=false')
        ros_graph.wait_log('sim', 'scene_sim ready', timeout=30)
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
            if saliency and any(s for _, s in saliency) and truth and \
                    truth[-1][0] - next(t for t, s in saliency if s) > 3.0:
                break
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
    name, reached, errors = gaze_latency(truth, heads, saliency)
    print(f'salient {name}: gaze within 2 deg after {reached:.2f} s; errors '
          f'{[round(e, 1) for _, e in errors[::3]]}')
    assert reached <= 1.0, errors
    after = [e for dt, e in errors if dt >= reached]  # while it is shaken and carried
    assert np.median(after) < 1.5
    assert np.percentile(after, 90) < 2.5
