"""Replay a bundled image bag at several rates through tracker -> pool -> selector.

    .venv/bin/python bench/bench_replay_rates.py [--bag bags/leapfrog] [--rates 1 2 3 5 8]

Per rate: stereo pairs the tracker turned into ``/tracker/objects`` (of the pairs in the bag),
the tracker's "falls behind" warnings, the pool's demonstrations, the selection and the worst
relative score difference against ``ts_select BAG --json`` (the offline tracker sees every
pair). Measures and prints; asserts nothing. Results: docs/robustness.md, docs/benchmarks.md.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import tempfile
import time
from pathlib import Path

import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray

from ts_bringup.node_harness import WORKSPACE, RosGraph, in_process_ros
from ts_rosbag import open_bag
from ts_selector.conversions import scores_from_message, selection_from_message

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE_50 = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
INPUTS = ('/stereo/left/image_raw/compressed', '/stereo/right/image_raw/compressed',
          '/stereo/left/camera_info', '/stereo/right/camera_info', '/head/joint_states',
          '/demonstration/boundary', '/demonstration/index')


def replay(graph: RosGraph, bag: Path, rate: float, n_demos: int) -> dict:
    """Run the graph on ``bag`` at ``rate``; the tracker output, the pool and the selection."""
    config = WORKSPACE / 'src' / 'ts_tracker' / 'config' / 'tracker.yaml'
    graph.start('tracker', 'tracker', '--ros-args', '--params-file', str(config))
    graph.start('pool', 'pool')
    graph.start('selector', 'selector')
    for name in ('tracker', 'pool', 'selector'):
        graph.wait_log(name, f'{name} ready', timeout=30)
    in_process_ros(graph.env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('rate_probe', context=ctx)
    stamps: list[float] = []
    got: dict[str, object] = {}
    node.create_subscription(
        MarkerArray, '/tracker/objects',
        lambda m: stamps.append(m.markers[0].header.stamp.sec
                                + 1e-9 * m.markers[0].header.stamp.nanosec) if m.markers
        else None, RELIABLE_50)
    node.create_subscription(DiagnosticArray, '/task_space_selector/scores',
                             lambda m: got.__setitem__('scores', m), LATCHED)
    node.create_subscription(String, '/task_space_selector/selection',
                             lambda m: got.__setitem__('selection', m), LATCHED)
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline and node.count_publishers('/tracker/objects') == 0:
        executor.spin_once(timeout_sec=0.05)
    end = time.monotonic() + 1.0
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.05)
    t0 = time.monotonic()
    play = graph.start('play', 'bag_play', str(bag), '--rate', f'{rate:g}', '--topics', *INPUTS,
                       '--wait-for-subscribers', *INPUTS)
    try:
        while play.alive() and time.monotonic() - t0 < 300:
            executor.spin_once(timeout_sec=0.05)
        wall = time.monotonic() - t0
        pattern = f'from {n_demos} demonstrations'
        deadline = time.monotonic() + 20.0
        while time.monotonic() < deadline and pattern not in graph.processes['selector'].log():
            executor.spin_once(timeout_sec=0.05)
        end = time.monotonic() + 3.0  # the last selection and the tracker's last frames
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
        for name in ('play', 'tracker', 'pool', 'selector'):
            graph.stop(name)
    logs = {name: graph.processes[name].log() for name in ('tracker', 'pool', 'selector')}
    return {'wall_s': wall, 'stamps': stamps, 'got': got, 'logs': logs}


def compare(got: dict, offline: dict) -> tuple[list[str] | None, float]:
    """(live selection, worst relative score difference vs offline; inf if the spaces differ)."""
    if 'selection' not in got or 'scores' not in got:
        return None, math.inf
    selected = selection_from_message(got['selection'])
    live = scores_from_message(got['scores'])
    worst = 0.0
    for entry in offline['task_spaces']:
        if entry['name'] not in live:
            return selected, math.inf
        for key, value in [*entry['scores'].items(), ('score', entry['score'])]:
            if value is None:
                continue
            worst = max(worst, abs(live[entry['name']][key] - value) / max(abs(value), 1e-12))
    return selected, worst


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--bag', type=Path, default=WORKSPACE / 'bags' / 'leapfrog')
    parser.add_argument('--rates', type=float, nargs='+', default=[1.0, 2.0, 3.0, 5.0, 8.0])
    args = parser.parse_args()
    with open_bag(args.bag) as bag:
        pairs = bag.topics['/stereo/left/image_raw/compressed'].count
        n_demos = len({m.data for _, _, m in bag.messages(['/demonstration/index'])} - {-1})
        duration = bag.duration_s
    with tempfile.TemporaryDirectory() as tmp:
        graph = RosGraph(log_dir=Path(tmp))
        offline = json.loads(graph.run('ts_select', str(args.bag), '--json', check=True).stdout)
        print(f'{args.bag.name}: {pairs} stereo pairs, {n_demos} demonstrations, '
              f'{duration:.1f} s; offline selection {offline["selected"]}')
        print('| rate | wall s | pairs tracked | skipped / lag warnings | '
              'demonstrations (frames) | selection | worst rel. score diff |')
        print('|---|---|---|---|---|---|---|')
        for rate in args.rates:
            run = replay(graph, args.bag, rate, n_demos)
            selected, worst = compare(run['got'], offline)
            skipped = run['logs']['tracker'].count('images skipped')
            lags = run['logs']['tracker'].count('output lags')
            demos = run['logs']['pool'].count('closed:')
            frames = sum(int(m) for m in re.findall(r'closed: (\d+) frames', run['logs']['pool']))
            rejected = run['logs']['pool'].count('rejected')
            print(f'| {rate:g} | {run["wall_s"]:.1f} | {len(set(run["stamps"]))}/{pairs} | '
                  f'{skipped} / {lags} | {demos} closed ({frames}), {rejected} rejected | '
                  f'{selected} | {worst:.2g} |', flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
