"""scene_sim closed loop: a fake gaze publishes head commands, the head follows within limits."""

from __future__ import annotations

import itertools
import time

import pytest

from ts_bringup.node_harness import in_process_ros
from ts_tracker.head_kinematics import HeadLimits


def test_head_follows_commands_within_limits(ros_graph) -> None:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import CompressedImage, JointState
    from std_msgs.msg import Float64MultiArray, Int32
    from visualization_msgs.msg import MarkerArray

    ros_graph.start('sim', 'scene_sim', '--ros-args', '-p', 'rate_hz:=5.0',
                    '-p', 'joint_state_rate_hz:=50.0', '-p', 'publish_raw:=false',
                    '-p', 'scenario:=gesture')
    ros_graph.wait_log('sim', 'scene_sim ready', timeout=30)
    in_process_ros(ros_graph.env)
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('fake_gaze', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    states: list[tuple[float, float, float]] = []
    seen = {'image': 0, 'truth': 0, 'index': 0, 'clock': 0}
    best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)

    def on_state(msg: JointState) -> None:
        stamp_ns = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        states.append((stamp_ns, msg.position[0], msg.position[1]))

    node.create_subscription(JointState, '/head/joint_states', on_state, best_effort)
    node.create_subscription(CompressedImage, '/stereo/left/image_raw/compressed',
                             lambda m: seen.__setitem__('image', seen['image'] + 1), best_effort)
    node.create_subscription(MarkerArray, '/sim/ground_truth',
                             lambda m: seen.__setitem__('truth', seen['truth'] + 1), 10)
    node.create_subscription(Int32, '/demonstration/index',
                             lambda m: seen.__setitem__('index', seen['index'] + 1),
                             QoSProfile(depth=1, durability=1))
    node.create_subscription(Clock, '/clock',
                             lambda m: seen.__setitem__('clock', seen['clock'] + 1), 10)
    pub = node.create_publisher(Float64MultiArray, '/head_controller/commands', 10)
    limits = HeadLimits()

    def spin_for(seconds: float, command: list[float] | None = None) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            if command is not None:
                pub.publish(Float64MultiArray(data=command))
            executor.spin_once(timeout_sec=0.05)

    try:
        deadline = time.monotonic() + 15.0
        while not states and time.monotonic() < deadline:
            spin_for(0.2)
        assert states, 'no joint states from scene_sim'
        spin_for(2.5, [0.6, 0.2])
        pan, tilt = states[-1][1:]
        assert pan == pytest.approx(0.6, abs=1e-6) and tilt == pytest.approx(0.2, abs=1e-6)
        # Beyond the limits: clamped; a malformed command is dropped with a warning.
        pub.publish(Float64MultiArray(data=[1.0]))
        start = len(states)
        spin_for(3.0, [5.0, -2.0])
        moves = states[start:]
        assert moves[-1][1] == pytest.approx(limits.pan_max) and moves[-1][2] == limits.tilt_min
        # Velocity limit between received states (best effort may drop some: use the stamps).
        speeds = [abs(b[1] - a[1]) / ((b[0] - a[0]) * 1e-9) for a, b in itertools.pairwise(moves)]
        assert max(speeds) <= limits.pan_velocity * (1.0 + 1e-5)  # stamps are whole ns
        assert max(speeds) > 0.9 * limits.pan_velocity  # and it does move at the limit
        assert seen['image'] > 3 and seen['truth'] > 3 and seen['index'] >= 1
        assert seen['clock'] > 20
        ros_graph.wait_log('sim', 'dropped head command', timeout=5)
        assert ros_graph.processes['sim'].alive()
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    assert ros_graph.stop('sim') == 0


def test_unknown_scenario_exits_2_with_one_line(ros_graph) -> None:
    result = ros_graph.run('scene_sim', '--ros-args', '-p', 'scenario:=no_such_scenario',
                           timeout=30)
    assert result.returncode == 2
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and 'no_such_scenario' in lines[0] and 'not found' in lines[0]
    assert 'Traceback' not in result.stdout + result.stderr


def test_unknown_jpeg_chroma_exits_2_with_one_line(ros_graph) -> None:
    result = ros_graph.run('scene_sim', '--ros-args', '-p', 'jpeg_chroma:=422', timeout=30)
    assert result.returncode == 2
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and 'jpeg_chroma must be one of 420, 444' in lines[0]
    assert 'Traceback' not in result.stdout + result.stderr
