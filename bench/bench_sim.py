"""Benchmark of ts_sim: teacher speed, render time per stereo pair, bag generation and sizes.

    .venv/bin/python bench/bench_sim.py            # teacher and renderer only (~30 s)
    .venv/bin/python bench/bench_sim.py --bags     # also regenerate all bags into a temp folder
    .venv/bin/python bench/bench_sim.py --node     # also the image rate scene_sim keeps live

Measures and prints; asserts nothing about time. Results go into docs/sim.md and
docs/benchmarks.md by hand.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from ts_sim.make_bags import write_scenario_bag
from ts_sim.scenario import load_scenario, scenario_names
from ts_sim.sim_gaze import SimGaze
from ts_sim.teacher import generate_demonstrations
from ts_sim.world import SimWorld, Timeline


def bench_teacher(trials: int = 200) -> None:
    rng = np.random.default_rng(0)
    names = scenario_names()
    started = time.perf_counter()
    samples = 0
    for _ in range(trials):
        scenario = load_scenario(names[int(rng.integers(len(names)))])
        demos = generate_demonstrations(scenario, rng, n_demonstrations=int(rng.integers(3, 11)),
                                        noise_m=float(rng.uniform(0.0, 0.01)))
        samples += sum(d.times.size for d in demos)
    elapsed = time.perf_counter() - started
    print(f'teacher: {trials} trials (3-10 demos, random family) in {elapsed:.2f} s '
          f'({1e3 * elapsed / trials:.1f} ms per trial, {samples} samples)')


def bench_render(frames: int = 40) -> None:
    print('| scenario | render ms per stereo pair (median) | p90 |')
    print('|---|---|---|')
    for name in scenario_names():
        scenario = load_scenario(name)
        demos = generate_demonstrations(scenario, np.random.default_rng(1))
        timeline = Timeline(scenario, demos)
        world = SimWorld(scenario, seed=7)
        gaze = SimGaze(world.geometry)
        times = []
        for t in np.linspace(0.0, timeline.duration_s, frames, endpoint=False):
            state = timeline.state_at(float(t))
            world.neck.command(*gaze.command(state, 1 / 15))
            world.neck.step(1 / 15)
            started = time.perf_counter()
            world.render(state, world.neck.pan, world.neck.tilt)
            times.append(1e3 * (time.perf_counter() - started))
        times.sort()
        print(f'| {name} | {statistics.median(times):.1f} | {times[int(0.9 * len(times))]:.1f} |')


def bench_bags() -> None:
    print('| bag | frames | duration s | size MB | generation s |')
    print('|---|---|---|---|---|')
    total = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name in scenario_names():
            summary = write_scenario_bag(load_scenario(name), Path(tmp) / name, seed=7)
            total += summary.size_bytes
            print(f'| {name} | {summary.frames} | {summary.duration_s:.1f} | '
                  f'{summary.size_bytes / 1e6:.2f} | {summary.seconds:.1f} |')
    print(f'total {total / 1e6:.2f} MB')


def bench_node(seconds: float = 10.0, rate_hz: float = 15.0) -> None:
    """Run scene_sim in its own process and count the stereo pairs that arrive in real time."""
    import os
    import subprocess
    import sys

    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import CompressedImage, Image

    from ts_bringup.node_harness import in_process_ros, ros_environment

    log_dir = Path(tempfile.mkdtemp())
    env = ros_environment(97, log_dir)
    exe = Path(sys.executable).parent / 'scene_sim'
    for publish_raw in ('false', 'true'):
        proc = subprocess.Popen(
            [str(exe), '--ros-args', '-p', f'rate_hz:={rate_hz}', '-p',
             f'publish_raw:={publish_raw}'], env=env, stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL)
        in_process_ros(env)
        context = rclpy.Context()
        rclpy.init(context=context)
        node = rclpy.create_node('bench_sim_listener', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        stamps: list[float] = []
        qos = QoSProfile(depth=50, reliability=ReliabilityPolicy.BEST_EFFORT)
        node.create_subscription(CompressedImage, '/stereo/left/image_raw/compressed',
                                 lambda m, s=stamps: s.append(time.monotonic()), qos)
        raw: list[float] = []
        node.create_subscription(Image, '/stereo/left/image_raw',
                                 lambda m, r=raw: r.append(time.monotonic()), qos)
        deadline = time.monotonic() + 8.0
        while not stamps and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        start = time.monotonic()
        first = len(stamps)
        while time.monotonic() - start < seconds:
            executor.spin_once(timeout_sec=0.05)
        received = len(stamps) - first
        print(f'scene_sim (publish_raw={publish_raw}): {received / seconds:.1f} compressed '
              f'left images/s, {len(raw) / seconds:.1f} raw/s, asked for {rate_hz:g} Hz '
              f'(load average {os.getloadavg()[0]:.1f})')
        node.destroy_node()
        rclpy.try_shutdown(context=context)
        proc.terminate()
        proc.wait(timeout=10)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--bags', action='store_true', help='also time the bag generation')
    parser.add_argument('--node', action='store_true', help='also measure the live node rate')
    args = parser.parse_args()
    bench_teacher()
    bench_render()
    if args.node:
        bench_node()
    if args.bags:
        bench_bags()


if __name__ == '__main__':
    main()
