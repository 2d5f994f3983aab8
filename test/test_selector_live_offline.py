"""Live equals offline: bag_play -> pool -> selector gives the selection and the scores of
ts_select on the same bag (relative difference <= 1e-6)."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ts_bringup.node_harness import in_process_ros, latched_messages
from ts_selector.conversions import difference_from_offline
from ts_selector.track_bags import write_track_bag
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def _latest(env: dict[str, str], timeout: float = 20.0) -> tuple[DiagnosticArray, String]:
    got = latched_messages(env, {'scores': ('/task_space_selector/scores', DiagnosticArray),
                                 'selection': ('/task_space_selector/selection', String)},
                           timeout)
    return got['scores'], got['selection']  # type: ignore[return-value]


def test_live_equals_offline(ros_graph, tmp_path: Path) -> None:
    scenario = load_scenario('leapfrog')
    demos = generate_demonstrations(scenario, np.random.default_rng(21), noise_m=0.002)
    bag = write_track_bag(tmp_path / 'leapfrog_tracks', demos)
    offline = ros_graph.run('ts_select', str(bag), '--json', check=True)
    result = json.loads(offline.stdout)

    # no idle timeout: a stalled machine must not close a demonstration early
    ros_graph.start('pool', 'pool', '--ros-args', '-p', 'finalize_after_s:=0.0')
    ros_graph.start('selector', 'selector')
    ros_graph.wait_log('pool', 'pool ready')
    ros_graph.wait_log('selector', 'selector ready')
    # recorded timing (x2): the index changes lie half a frame away from the nearest frame, so
    # arrival order across the topics is the recorded order
    play = ros_graph.run('bag_play', str(bag), '--rate', '2',
                         '--wait-for-subscribers', '/tracker/objects', '/demonstration/index',
                         timeout=90.0)
    assert play.returncode == 0, play.stderr
    ros_graph.wait_log('selector', f'from {len(demos)} demonstrations', timeout=30.0)
    scores_msg, selection_msg = _latest(ros_graph.env)

    worst = difference_from_offline(scores_msg, selection_msg, result)
    print(f"live vs offline: worst relative score difference {worst:.3g}")
    assert worst <= 1e-6, worst

    # bad input: a pool trajectory holding NaN is reported and dropped, the selector keeps running
    _publish_nan_pool(ros_graph.env)
    ros_graph.wait_log('selector', 'holds NaN or inf', timeout=15.0)
    assert ros_graph.processes['selector'].alive() and ros_graph.processes['pool'].alive()


def _publish_nan_pool(env: dict[str, str]) -> None:
    from trajectory_msgs.msg import JointTrajectory

    from ts_pool.conversions import pool_to_messages
    from ts_pool.demonstration import RawDemonstration
    from ts_pool.pool import build_pool
    from ts_sim.teacher import generate_demonstrations as gen

    sims = gen(load_scenario('basket'), np.random.default_rng(2), 2)
    pool = build_pool([RawDemonstration(s.index + 50, s.times, s.positions, s.orientations,
                                        s.salient) for s in sims])
    trajectories, description = pool_to_messages(pool)
    trajectories[0].points[2].positions[0] = float('nan')
    in_process_ros(env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('bad_pool', context=ctx)
    latched100 = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                            durability=DurabilityPolicy.TRANSIENT_LOCAL)
    pub_t = node.create_publisher(JointTrajectory, '/task_space_pool/demonstrations', latched100)
    pub_d = node.create_publisher(String, '/task_space_pool/description', LATCHED)
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    try:
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline and pub_d.get_subscription_count() == 0:
            executor.spin_once(timeout_sec=0.05)
        for msg in trajectories:
            pub_t.publish(msg)
        pub_d.publish(description)
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
