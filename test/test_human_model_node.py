"""The human_model node across processes: simulated teacher markers in, costs and joint states
out, the same numbers as the offline pipeline; bad messages are dropped and the node lives on."""

import time

import numpy as np
import pytest

from ts_bringup.node_harness import in_process_ros
from ts_human_model.conversions import (
    diagnostics_to_costs,
    frame_to_markers,
    seconds_from_stamp,
)
from ts_human_model.pipeline import HumanModelPipeline
from ts_sim.mocap_teacher import Figure8Config, figure8_demonstration


@pytest.fixture(scope='module')
def demo():
    return figure8_demonstration(Figure8Config(phases=('II',), phase_s=0.6))


def test_node_costs_match_offline_and_survive_bad_input(ros_graph, demo):
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from visualization_msgs.msg import Marker, MarkerArray

    ros_graph.start('human_model', 'human_model')
    ros_graph.wait_log('human_model', 'human_model ready', timeout=30)
    in_process_ros(ros_graph.env)
    rclpy.init()
    node = rclpy.create_node('human_model_tester')
    costs, joints = [], []
    reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(MarkerArray, '/mocap/markers',
                                QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))
    node.create_subscription(DiagnosticArray, '/human_model/costs', costs.append, reliable)
    node.create_subscription(JointState, '/human_model/joint_states', joints.append, reliable)
    try:
        deadline = time.monotonic() + 15
        while (pub.get_subscription_count() == 0 or node.count_publishers(
                '/human_model/costs') == 0) and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
        # bad input first: labels not in the map, and a message without any marker
        bad = MarkerArray()
        m = Marker()
        m.ns, m.action = 'pillow_left', Marker.ADD
        bad.markers.append(m)
        pub.publish(bad)
        pub.publish(MarkerArray())
        ros_graph.wait_log('human_model', 'dropped a /mocap/markers message', timeout=10)
        n = len(demo.times)
        for k in range(n):
            pub.publish(frame_to_markers(float(demo.times[k]) + 1.0, demo.labels,
                                         demo.positions[k]))
            rclpy.spin_once(node, timeout_sec=0.005)
        occluded = np.full_like(demo.positions[-1], np.nan)
        occluded[:3] = demo.positions[-1][:3]  # three markers only: hold and flag the frame
        pub.publish(frame_to_markers(float(demo.times[-1]) + 1.01, demo.labels, occluded))
        deadline = time.monotonic() + 20
        while (len(costs) < n + 1 or len(joints) < n + 1) and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    assert len(costs) == n + 1 and len(joints) == n + 1
    held = costs.pop()
    assert all(st.level == DiagnosticStatus.WARN and 'held' in st.message for st in held.status)
    assert np.array_equal(joints.pop().position, joints[-1].position)
    assert len(joints[-1].name) == 49 and len(joints[-1].position) == 49
    assert [s.name for s in costs[-1].status] == ['costs/left_arm', 'costs/right_arm']
    # live = offline: the same frames through the same pipeline
    offline = HumanModelPipeline()
    for k in range(n):
        expected = offline.process(float(demo.times[k]) + 1.0, demo.labels, demo.positions[k])
    t, live = diagnostics_to_costs(costs[-1])
    assert t == pytest.approx(float(demo.times[-1]) + 1.0)
    for side in ('left', 'right'):
        assert live[side].combined == pytest.approx(expected.costs[side].combined, rel=1e-4)
        assert live[side].static == expected.costs[side].static
    assert live['left'].static and live['left'].important  # arm straight out sideways, still
    assert not live['right'].static  # drawing the 8
    assert np.allclose(joints[-1].position, expected.ik.q[7:], atol=1e-6)
    assert seconds_from_stamp(joints[-1].header.stamp) == pytest.approx(t)
    assert ros_graph.stop('human_model') == 0


def test_bad_parameters_are_one_line_and_exit_2(ros_graph):
    result = ros_graph.run('human_model', '--ros-args', '-p', 'height_m:=180.0', timeout=60)
    assert result.returncode == 2
    assert 'height' in result.stderr and 'Traceback' not in result.stderr
    result = ros_graph.run('human_model', '--ros-args', '-p', 'marker_map:=/no/such.yaml',
                           timeout=60)
    assert result.returncode == 2 and 'marker map' in result.stderr
