"""bag_play -> pool -> selector -> reproduction: a joint trajectory of the robot within its
limits and a task path arrive; a malformed blending message is dropped and the node keeps
running."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import rclpy
from nav_msgs.msg import Path as PathMsg
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ts_bringup.node_harness import in_process_ros
from ts_reproduction.robot import load_robot
from ts_selector.track_bags import write_track_bag
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations

RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def test_reproduction_graph(ros_graph, tmp_path: Path) -> None:
    demos = generate_demonstrations(load_scenario('leapfrog'), np.random.default_rng(21),
                                    noise_m=0.002)
    bag = write_track_bag(tmp_path / 'leapfrog_tracks', demos)
    in_process_ros(ros_graph.env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('reproduction_probe', context=ctx)
    got: dict[str, object] = {}
    node.create_subscription(JointTrajectory, '/reproduction/joint_trajectory',
                             lambda m: got.__setitem__('traj', m), RELIABLE)
    node.create_subscription(PathMsg, '/reproduction/task_path',
                             lambda m: got.__setitem__('path', m), RELIABLE)
    bad = node.create_publisher(JointTrajectory, '/task_space_selector/blending', LATCHED)
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    try:
        ros_graph.start('pool', 'pool')
        ros_graph.start('selector', 'selector')
        ros_graph.start('reproduction', 'reproduction', '--ros-args', '-p',
                        'replan_period_s:=0.5')
        ros_graph.wait_log('pool', 'pool ready')
        ros_graph.wait_log('selector', 'selector ready')
        ros_graph.wait_log('reproduction', 'reproduction node ready')
        play = ros_graph.run('bag_play', str(bag), '--rate', '3',
                             '--wait-for-subscribers', '/tracker/objects',
                             '/demonstration/index', timeout=90.0)
        assert play.returncode == 0, play.stderr
        ros_graph.wait_log('reproduction', 'reproduced: endpoint error', timeout=60.0)
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and len(got) < 2:
            executor.spin_once(timeout_sec=0.1)
        assert set(got) == {'traj', 'path'}
        traj = got['traj']
        robot = load_robot()
        assert list(traj.joint_names) == robot.joint_names
        q = np.array([p.positions for p in traj.points])
        assert q.shape[1] == robot.n_active and q.shape[0] > 10
        assert np.all(q >= robot.lower) and np.all(q <= robot.upper)
        assert len(got['path'].poses) == q.shape[0]
        msg = JointTrajectory(joint_names=['a', 'b'])
        msg.points.append(JointTrajectoryPoint(positions=[1.0]))
        # the node keeps one blending message (depth 1): a later one from the selector (a late
        # demonstration closing on a loaded machine) may replace ours before it is taken, so
        # publish it until the node has dropped one
        deadline = time.monotonic() + 30.0
        while True:
            bad.publish(msg)
            try:
                ros_graph.wait_log('reproduction', 'dropped blending message', timeout=3.0)
                break
            except AssertionError:
                if time.monotonic() > deadline:
                    raise
        time.sleep(0.5)
        assert ros_graph.processes['reproduction'].alive()
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
