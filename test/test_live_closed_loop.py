"""The live closed loop without a bag: scene_sim (scripted leapfrog teacher) -> tracker ->
gaze_controller -> scene_sim's neck, and tracker -> pool -> selector -> reproduction.

The head starts looking away; it must turn to the object the teacher shakes (the salient one)
in every demonstration, and the final selection must be the bag run's (the scenario's
``expected_task_spaces``, which ``ts_select bags/leapfrog`` selects). The sim runs at half real
time so that rendering and tracking keep up on 2 shared cores; stamps are simulated time.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
import rclpy
import yaml
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Int32, String
from visualization_msgs.msg import MarkerArray

from ts_bringup.node_harness import WORKSPACE, in_process_ros
from ts_selector.conversions import selection_from_message
from ts_tracker import conversions as conv
from ts_tracker.head_kinematics import gaze_error

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE_50 = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
SENSOR = QoSProfile(depth=50, reliability=ReliabilityPolicy.BEST_EFFORT)
N_DEMOS = 3


def _expected() -> list[str]:
    spec = yaml.safe_load((WORKSPACE / 'bags' / 'leapfrog' / 'scenario.yaml').read_text())
    return [f'{e["kind"]}[{",".join(e["objects"])}]' for e in spec['expected_task_spaces']]


def _config(package: str, node: str) -> str:
    return str(WORKSPACE / 'src' / package / 'config' / f'{node}.yaml')


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(150)
def test_live_closed_loop_follows_the_shaken_object_and_selects_as_the_bag_run(ros_graph):
    in_process_ros(ros_graph.env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('closed_loop_probe', context=ctx)
    truth: list[tuple[float, dict]] = []
    heads: list[tuple[float, float, float]] = []
    saliency: list[tuple[float, str | None]] = []  # (stamp, salient object)
    index: list[tuple[float, int]] = []
    got: dict[str, String] = {}
    node.create_subscription(MarkerArray, '/sim/ground_truth',
                             lambda m: truth.append(conv.markers_to_observations(m)),
                             RELIABLE_50)
    node.create_subscription(JointState, '/head/joint_states',
                             lambda m: heads.append(conv.joint_state_to_head(m)), SENSOR)

    def on_saliency(msg: DiagnosticArray) -> None:
        saliency.append((conv.stamp_to_seconds(msg.header.stamp),
                         conv.diagnostics_to_saliency(msg)[1]))

    node.create_subscription(DiagnosticArray, '/attention/saliency', on_saliency, RELIABLE_50)
    node.create_subscription(Int32, '/demonstration/index',
                             lambda m: index.append((time.monotonic(), m.data)), LATCHED)
    node.create_subscription(String, '/task_space_selector/selection',
                             lambda m: got.__setitem__('selection', m), LATCHED)
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)

    def spin(seconds: float, until=lambda: False) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and not until():
            executor.spin_once(timeout_sec=0.02)

    try:
        for name, package in (('tracker', 'ts_tracker'), ('gaze_controller', 'ts_tracker'),
                              ('pool', 'ts_pool'), ('selector', 'ts_selector'),
                              ('reproduction', 'ts_reproduction')):
            ros_graph.start(name, name, '--ros-args', '--params-file', _config(package, name))
        for name in ('tracker', 'gaze_controller', 'pool', 'selector', 'reproduction'):
            ros_graph.wait_log(name, 'ready', timeout=40)
        ros_graph.start('sim', 'scene_sim', '--ros-args', '--params-file',
                        _config('ts_sim', 'scene_sim'), '-p', 'scenario:=leapfrog',
                        '-p', f'n_demonstrations:={N_DEMOS}', '-p', 'real_time_factor:=0.5',
                        '-p', 'publish_compressed:=false', '-p', 'loop:=false',
                        '-p', 'initial_pan:=-0.35')
        # the probe spins while the sim starts: its first head states are not left waiting in
        # the subscription's queue, which could overflow
        sim = ros_graph.processes['sim']
        spin(30.0, until=lambda: 'scene_sim ready' in sim.log() or not sim.alive())
        ros_graph.wait_log('sim', 'scene_sim ready', timeout=1)
        # the scenario ends with index -1 after the last demonstration
        spin(90.0, until=lambda: len([v for _, v in index if v >= 0]) >= N_DEMOS
             and index[-1][1] < 0)
        selector = ros_graph.processes['selector']
        spin(20.0, until=lambda: f'from {N_DEMOS} demonstrations' in selector.log())
        spin(2.0)
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)

    # the messages say what the graph had done, since a failed first attempt is rerun
    seen = (f'demonstration indices {[v for _, v in index]}, {len(heads)} head states, '
            f'{len(truth)} ground truths, {len(saliency)} saliency messages; sim alive '
            f'{sim.alive()}; selector log ends {ros_graph.processes["selector"].log()[-300:]!r}')
    assert f'from {N_DEMOS} demonstrations' in ros_graph.processes['selector'].log(), seen
    assert 'selection' in got, seen
    assert selection_from_message(got['selection']) == _expected(), seen
    ros_graph.wait_log('reproduction', 'reproduced:', timeout=60)

    # the head followed the shaken object: per demonstration, the gaze error towards the object
    # the tracker calls salient, from its announcement until the demonstration ends
    head_t = np.array([t for t, _, _ in heads])
    sal_t = np.array([t for t, _ in saliency])
    names = sorted({n for _, n in saliency if n})
    assert names, f'the tracker never called an object salient ({len(saliency)} messages)'
    errors_deg = []
    for t, obs in truth:
        k = int(np.searchsorted(sal_t, t, side='right')) - 1
        current = saliency[k][1] if k >= 0 else None
        if current is None or current not in obs:
            continue
        k = int(np.argmin(np.abs(head_t - t)))
        _, pan, tilt = heads[k]
        errors_deg.append(math.degrees(gaze_error(obs[current][0], pan, tilt)))
    start_pan = heads[0][1]
    pans = np.array([p for _, p, _ in heads])
    # it started looking away (initial_pan -0.35, left of every object) and turned to the
    # objects; the probe's first head state can come some time after the sim's first
    # (discovery of a best-effort publisher started after the probe), when the head is already
    # turning at up to 1.2 rad/s (CI of 2026-12-22: first samples at -0.27), so the first
    # sample is only required to be left of the scene's middle and short of the turn
    gaze = (f'salient {names}, start pan {start_pan:.3f}, pan {pans.min():.3f}..'
            f'{pans.max():.3f}, {len(errors_deg)} gaze errors, median '
            f'{np.median(errors_deg) if errors_deg else float("nan"):.2f} deg, 90 % '
            f'{np.percentile(errors_deg, 90) if errors_deg else float("nan"):.2f} deg')
    print(gaze)
    assert -0.36 < start_pan < 0.0, gaze
    assert pans.max() > start_pan + 0.3, gaze
    assert len(errors_deg) > 50, gaze
    assert np.median(errors_deg) < 2.0, gaze
    assert np.percentile(errors_deg, 90) < 5.0, gaze
