"""Kill -9 the pool (with its restart state) between and inside demonstrations of a replay.

    .venv/bin/python bench/bench_restart.py [--repeats 1]

A leapfrog track bag (4 demonstrations, /tracker/objects, no tracker in the loop) is replayed at
the recorded rate into pool (``state_dir``) and selector. The pool is killed 0.1 s after
it published demonstration 1 (``between``: the bag has 3 s pauses) or 1.5 s after (``inside``
demonstration 2: 1 s pauses), and restarted at once. Prints the time from the kill to the
re-published pool, the frames per demonstration the pool ended with, and the selection and worst
relative score difference against ``ts_select --json`` on the same bag. Asserts nothing.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import signal
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from ts_bringup.node_harness import RosGraph, in_process_ros
from ts_selector.conversions import scores_from_message, selection_from_message
from ts_selector.track_bags import write_track_bag
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def latest(env: dict[str, str]) -> dict[str, object]:
    in_process_ros(env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('restart_bench_probe', context=ctx)
    got: dict[str, object] = {}
    node.create_subscription(DiagnosticArray, '/task_space_selector/scores',
                             lambda m: got.__setitem__('scores', m), LATCHED)
    node.create_subscription(String, '/task_space_selector/selection',
                             lambda m: got.__setitem__('selection', m), LATCHED)
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline and len(got) < 2:
        executor.spin_once(timeout_sec=0.1)
    node.destroy_node()
    rclpy.try_shutdown(context=ctx)
    return got


def worst(got: dict[str, object], offline: dict) -> float:
    if len(got) < 2:
        return math.inf
    live = scores_from_message(got['scores'])
    diff = 0.0
    for entry in offline['task_spaces']:
        for key, value in [*entry['scores'].items(), ('score', entry['score'])]:
            if value is not None and entry['name'] in live:
                diff = max(diff, abs(live[entry['name']][key] - value) / max(abs(value), 1e-12))
    return diff


def run(tmp: Path, case: str, delay_s: float, pause_s: float, seed: int) -> str:
    demos = generate_demonstrations(load_scenario('leapfrog'), np.random.default_rng(seed), 4,
                                    noise_m=0.002)
    bag = write_track_bag(tmp / f'{case}_{seed}', demos, pause_s=pause_s)
    graph = RosGraph(log_dir=tmp / f'logs_{case}_{seed}')
    graph.log_dir.mkdir()
    offline = json.loads(graph.run('ts_select', str(bag), '--json', check=True).stdout)
    args = ('--ros-args', '-p', f'state_dir:={tmp / f"state_{case}_{seed}"}')
    try:
        graph.start('pool', 'pool', *args)
        graph.start('selector', 'selector')
        graph.wait_log('pool', 'pool ready')
        graph.wait_log('selector', 'selector ready')
        graph.start('play', 'bag_play', str(bag), '--wait-for-subscribers', '/tracker/objects',
                    '/demonstration/index')
        graph.wait_log('pool', 'pool published: 2 demonstrations', timeout=60)
        time.sleep(delay_s)
        t_kill = time.monotonic()
        graph.signal('pool', signal.SIGKILL)
        graph.wait_exit('pool', timeout=5)
        graph.start('pool2', 'pool', *args)
        graph.wait_log('pool2', 'pool published: 2 demonstrations', timeout=20)
        restart_s = time.monotonic() - t_kill
        graph.wait_exit('play', timeout=60)
        graph.wait_log('pool2', 'demonstration 3 closed', timeout=20)
        time.sleep(2.0)
        got = latest(graph.env)
        log = graph.processes['pool2'].log()
    finally:
        graph.stop_all()
    frames = [int(n) for n in re.findall(r'closed: (\d+) frames', log)]
    expected = [d.times.size for d in demos]
    selected = selection_from_message(got['selection']) if 'selection' in got else None
    return (f'| {case} | {seed} | {restart_s:.2f} | {expected[2:]} -> {frames} | {selected} '
            f'({offline["selected"]} offline) | {worst(got, offline):.2g} |')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--repeats', type=int, default=1)
    args = parser.parse_args()
    print('| kill | seed | kill -> re-published pool, s | frames of demonstrations 2, 3 '
          '(bag -> restarted pool) | selection | worst rel. score diff |')
    print('|---|---|---|---|---|---|')
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(33, 33 + args.repeats):
            for case, delay, pause in (('between', 0.1, 3.0), ('inside', 1.5, 1.0)):
                print(run(Path(tmp), case, delay, pause, seed), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
