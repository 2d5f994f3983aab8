"""Replay bags/leapfrog at 2x and 5x through tracker -> pool -> selector.

Each rate must give the selection of the recorded rate (= ``ts_select bags/leapfrog``) from all 4
demonstrations or, beyond the documented limit (docs/robustness.md: about 2x on 2 shared cores),
a "falls behind" warning of the tracker (images skipped, or its output lagging the images by more
than half an image period); images are never dropped silently, and a demonstration the pool
rejects for the gap the skipped images left is named with its reason. Scores are not exact
above 1x (the tracker's latency grows with the rate, and it skips images when behind).
``bench/bench_replay_rates.py`` measures the whole rate range.
"""

from __future__ import annotations

import json
import re
import time

import pytest
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from ts_bringup.node_harness import WORKSPACE, RosGraph, in_process_ros
from ts_selector.conversions import selection_from_message

BAG = WORKSPACE / 'bags' / 'leapfrog'
PAIRS = 267  # stereo pairs in bags/leapfrog
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# transient local: the tracker keeps 600 frames (more than the bag's 267 pairs), so a frame sent
# before this probe matched the tracker is still counted, not taken for a silent drop
HISTORY_600 = QoSProfile(depth=600, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
INPUTS = ('/stereo/left/image_raw/compressed', '/stereo/right/image_raw/compressed',
          '/stereo/left/camera_info', '/stereo/right/camera_info', '/head/joint_states',
          '/demonstration/boundary', '/demonstration/index')


@pytest.fixture(scope='module')
def offline_selection(tmp_path_factory: pytest.TempPathFactory) -> list[str]:
    graph = RosGraph(log_dir=tmp_path_factory.mktemp('offline'))
    result = json.loads(graph.run('ts_select', str(BAG), '--json', check=True).stdout)
    return result['selected']


def _replay(ros_graph, rate: str) -> tuple[int, list[str] | None]:
    """(stereo pairs tracked, final selection) of one replay at ``rate``."""
    config = WORKSPACE / 'src' / 'ts_tracker' / 'config' / 'tracker.yaml'
    ros_graph.start('tracker', 'tracker', '--ros-args', '--params-file', str(config),
                    '-p', 'warn_throttle_s:=0.5')
    ros_graph.start('pool', 'pool')
    ros_graph.start('selector', 'selector')
    for name in ('tracker', 'pool', 'selector'):
        ros_graph.wait_log(name, f'{name} ready', timeout=30)
    in_process_ros(ros_graph.env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('rate_probe', context=ctx)
    stamps: set[tuple[int, int]] = set()
    got: dict[str, String] = {}

    def on_objects(msg: MarkerArray) -> None:
        if msg.markers:
            stamps.add((msg.markers[0].header.stamp.sec, msg.markers[0].header.stamp.nanosec))

    node.create_subscription(MarkerArray, '/tracker/objects', on_objects, HISTORY_600)
    node.create_subscription(String, '/task_space_selector/selection',
                             lambda m: got.__setitem__('selection', m), LATCHED)
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)

    def spin(seconds: float, until=lambda: False) -> None:
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and not until():
            executor.spin_once(timeout_sec=0.05)

    try:
        spin(10.0, until=lambda: node.count_publishers('/tracker/objects') > 0)
        spin(1.0)  # matched with the tracker before the first image
        # a subscriber on every input first (as experiment.sh): a volatile topic's messages
        # published before its subscriber matched are lost, e.g. the first head states
        play = ros_graph.start('play', 'bag_play', str(BAG), '--rate', rate, '--topics', *INPUTS,
                               '--wait-for-subscribers', *INPUTS)
        spin(60.0, until=lambda: not play.alive())
        assert ros_graph.wait_exit('play', timeout=5) == 0, play.log()
        pool = ros_graph.processes['pool']
        spin(20.0, until=lambda: 'demonstration 3 closed' in pool.log())
        spin(3.0)  # the pool publishes; the selector runs once more
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
    selection = selection_from_message(got['selection']) if 'selection' in got else None
    return len(stamps), selection


@pytest.mark.flaky(reruns=1)  # one rerun after a machine stall: docs/robustness.md
@pytest.mark.timeout(100)
@pytest.mark.parametrize('rate', ['2', '5'])
def test_replay_faster_gives_the_same_selection_or_warns(ros_graph, offline_selection,
                                                         rate: str) -> None:
    tracked, selection = _replay(ros_graph, rate)
    log = ros_graph.processes['tracker'].log()
    skipped = [int(n) for n in re.findall(r'images skipped: (\d+) so far', log)]
    lags = re.findall(r'output lags its images by ([\d.]+) s', log)
    print(f'{rate}x: {tracked}/{PAIRS} pairs tracked, skipped warnings {skipped}, lag warnings '
          f'{lags}, selection {selection}')
    pool_log = ros_graph.processes['pool'].log()
    assert set(re.findall(r'demonstration (\d+) closed', pool_log)) == {'0', '1', '2', '3'}
    used = re.findall(r'from (\d+) demonstrations', ros_graph.processes['selector'].log())
    if not used or int(used[-1]) < 4:
        # beyond the limit only: the tracker skipped images (and said so), and the pool names
        # the gap that made it reject a demonstration: inside it, or at its start (the CI of
        # 2026-12-22 10:30: 'first frame 1.43 s after its start boundary' at 5x)
        reasons = re.findall(r'demonstration \d+ rejected: (.*)', pool_log)
        assert skipped and reasons, pool_log
        assert all('unseen for' in reason or 'after its start boundary' in reason
                   for reason in reasons), reasons
    if tracked < PAIRS:
        # no silent drops: the tracker names the images it skipped, or the pairs it dropped
        # (the CI of 2026-12-22 16:05 at 2x: one pair whose head states were lost while the
        # replay started, 'dropped: no head joint state within 0.1 s')
        dropped = re.findall(r'pair at t=[\d.]+ dropped', log)
        assert (skipped and 'falls behind the image rate' in log) or dropped, log
    if selection != offline_selection:  # beyond the limit: only with a warning
        assert skipped or lags, f'{rate}x changed the selection to {selection} without a warning'
