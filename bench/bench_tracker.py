"""Benchmark of the ts_tracker core and node (measures and prints; never asserts a time).

    .venv/bin/python bench/bench_tracker.py [--pairs 300] [--configs ...] [--node BAG --rate 2.0]
    .venv/bin/python bench/bench_tracker.py --ab /tmp/trk_old/src/ts_tracker [--rounds 3]
    .venv/bin/python bench/bench_tracker.py --bags bags/pour:src/ts_tracker/config/objects/pour.yaml
    .venv/bin/python bench/bench_tracker.py --switch segmentation.matting_background_samples
    .venv/bin/python bench/bench_tracker.py --calls [--pairs 100] [--configs ...]

1. Core: median and 95th percentile time of ``StereoTracker.process`` on one 640x480 stereo
   pair with 4 objects (red box, green cylinder, blue bottle, yellow box) rendered by ts_sim's
   renderer (room clutter, shading, noise) and passed through JPEG quality 80 as in the bundled
   bags; one core (OpenCV single-threaded). Also the JPEG decode time of the pair. Then the
   same with shape priors for the two boxes and the cylinder (``<object>.shape``) and the soft
   segmentation edge (``segmentation.edge_ramp: 15``), as in ``config/objects/*.yaml``; then
   also with the bottle prior for the bottle (``shape: bottle`` and the profile of
   ``config/objects/pour.yaml``); then also with the matted edge coverage
   (``segmentation.linear_edges: true``), as the scene object files have it since 2026-12-15.
   ``--configs`` picks some of the four (``defaults priors bottle linear``).
2. ``--ab OLD_SRC``: the same core benchmark with the ts_tracker package of another checkout
   (``OLD_SRC``, e.g. ``/tmp/trk_old/src/ts_tracker`` of ``git worktree add /tmp/trk_old
   <commit>``, put first on ``PYTHONPATH`` of a worker process) against this one: per
   configuration and round both workers track ``--pairs`` pairs in alternating blocks of 20
   (the machine's load changes within seconds, so only interleaved runs compare); prints the
   CPU medians of ``--rounds`` rounds.
3. ``--node BAG``: replays BAG with ``bag_play --rate RATE`` into a running ``tracker`` node
   (private ROS domain, loopback) and counts the ``/tracker/objects`` messages against the
   stereo pairs played (a 15 Hz bag at rate 2.0 is a 30 Hz stream); ``--node-params FILE``
   gives the node a parameter file (``src/ts_tracker/config/objects/<scene>.yaml``).
4. ``--bags BAG[:PARAMS] ...``: the core's CPU time per pair on a bag's own images as
   ``track_bag`` tracks it (with the parameter file PARAMS if given).
5. ``--switch SECTION.FIELD``: in one process, two trackers of each configuration that differ
   only in that boolean parameter (e.g. ``segmentation.matting_background_samples``) track the
   benchmark pair in alternating blocks of 20 (``--rounds`` x ``--pairs`` pairs each); prints
   both CPU medians and their ratio.
6. ``--calls``: no timing; the Python-level function calls per pair of each configuration
   (cProfile's count): the measure of how much of a pair is interpreter and per-call overhead.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

os.environ.setdefault('OMP_NUM_THREADS', '1')  # before numpy and OpenCV load

import cv2
import numpy as np

from ts_tracker.camera_model import StereoRig
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses, look_at
from ts_tracker.segmentation import SegmentationConfig
from ts_tracker.tracker import DEFAULT_OBJECTS, StereoTracker, TrackerConfig

# the bundled bottle's profile (config/objects/pour.yaml)
BOTTLE_PROFILE = (1.0, 0.0, 1.0, 0.62, 0.75, 0.72, 0.36, 0.8, 0.36, 1.0)


def render_four_objects(seed: int = 3) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    from ts_sim.render import COLOURS_BGR, Renderer, SceneObject, default_room, object_faces

    rig = StereoRig.default()
    rng = np.random.default_rng(seed)
    room = default_room(rng, 0.75)
    placements = {
        'red': ('box', (0.06, 0.06, 0.07), (0.05, -0.2, 0.785)),
        'green': ('cylinder', (0.065, 0.065, 0.07), (0.15, 0.05, 0.785)),
        'blue': ('bottle', (0.065, 0.065, 0.2), (-0.05, 0.2, 0.85)),
        'yellow': ('box', (0.06, 0.06, 0.06), (0.25, -0.05, 0.78)),
    }
    objects = [
        SceneObject(name, tuple(object_faces(shape, size)), COLOURS_BGR[name], np.eye(3),
                    np.array(position))
        for name, (shape, size, position) in placements.items()
    ]
    pan, tilt = look_at(np.array([0.1, 0.0, 0.78]), DEFAULT_GEOMETRY)
    poses = camera_poses(pan, tilt, DEFAULT_GEOMETRY)
    views = []
    for camera, frame, s in ((rig.left, 'camera_left', 1), (rig.right, 'camera_right', 2)):
        renderer = Renderer(camera, room, seed=seed + s)
        image = renderer.render(objects, poses[frame], rng).image
        _, jpeg = cv2.imencode('.jpg', image, [cv2.IMWRITE_JPEG_QUALITY, 80])
        views.append(jpeg)
    truth = {name: np.array(p[2]) for name, p in placements.items()}
    return views[0], views[1], {'pan': pan, 'tilt': tilt, **truth}


CONFIGS = {
    'defaults': 'built-in defaults (no prior)',
    'priors': '3 shape priors (2 boxes, 1 cylinder) + soft edges',
    'bottle': '3 shape priors + bottle prior + soft edges',
    'linear': '3 shape priors + bottle prior + soft edges + linear edges',
}


def _with_shape_priors(bottle: bool = False, linear_edges: bool = False) -> TrackerConfig:
    """The default objects with the shape priors of the benchmark scene (the bottle's only with
    ``bottle``), soft segmentation edges as in config/objects/*.yaml, and with
    ``linear_edges`` their matted coverage."""
    priors = {'red': ('box', (0.06, 0.06, 0.07)), 'green': ('cylinder', (0.065, 0.065, 0.07)),
              'yellow': ('box', (0.06, 0.06, 0.06))}
    if bottle:
        priors['blue'] = ('bottle', (0.065, 0.065, 0.2))
    objects = tuple(replace(o, shape=priors[o.name][0], size_m=priors[o.name][1],
                            profile=BOTTLE_PROFILE if o.name == 'blue' else o.profile)
                    if o.name in priors else o for o in DEFAULT_OBJECTS)
    segmentation = SegmentationConfig(edge_ramp=15.0, hue_ramp=20.0)
    if linear_edges:  # only then: older checkouts (--ab) have no such field
        segmentation = replace(segmentation, linear_edges=True)
    return TrackerConfig(objects=objects, segmentation=segmentation)


def tracker_config(name: str) -> TrackerConfig | None:
    """The tracker configuration ``name`` of :data:`CONFIGS` (None: the built-in defaults)."""
    if name == 'defaults':
        return None
    return _with_shape_priors(bottle=name in ('bottle', 'linear'), linear_edges=name == 'linear')


def bench_core(pairs: int, name: str, quiet: bool = False) -> dict[str, float]:
    """Times ``StereoTracker.process`` on the benchmark pair in configuration ``name``; returns
    the medians (ms) of wall and CPU time, the wall p95, the JPEG decode of the pair and the
    load average."""
    cv2.setNumThreads(1)
    jpeg_left, jpeg_right, info = render_four_objects()
    decode = []
    for _ in range(50):
        t = time.perf_counter()
        left = cv2.imdecode(jpeg_left, cv2.IMREAD_COLOR)
        right = cv2.imdecode(jpeg_right, cv2.IMREAD_COLOR)
        decode.append(time.perf_counter() - t)
    tracker = StereoTracker(StereoRig.default(), tracker_config(name))
    times, cpu = [], []
    for _ in range(pairs):
        t, c = time.perf_counter(), time.thread_time()
        result = tracker.process(0.0, left, right, info['pan'], info['tilt'])
        cpu.append(time.thread_time() - c)
        times.append(time.perf_counter() - t)
    times_ms, cpu_ms = 1e3 * np.array(times), 1e3 * np.array(cpu)
    figures = {'wall_median': float(np.median(times_ms)),
               'wall_p95': float(np.percentile(times_ms, 95)),
               'cpu_median': float(np.median(cpu_ms)), 'decode': 1e3 * float(np.median(decode)),
               'load': os.getloadavg()[0]}
    if quiet:
        return figures
    print(f'core, {CONFIGS[name]}: {pairs} stereo pairs 640x480, 4 objects, 1 thread (load '
          f'average {figures["load"]:.1f} on {os.cpu_count()} cores): wall median '
          f'{figures["wall_median"]:.2f} ms, p95 {figures["wall_p95"]:.2f} ms '
          f'({1e3 / figures["wall_median"]:.0f} pairs/s); CPU time median '
          f'{figures["cpu_median"]:.2f} ms ({1e3 / figures["cpu_median"]:.0f} pairs/s); JPEG '
          f'decode of the pair median {figures["decode"]:.2f} ms')
    for obj in ('red', 'green', 'blue', 'yellow'):
        pose = result.objects.get(obj)
        error = (f'{1e3 * np.linalg.norm(pose.position - info[obj]):.1f} mm'
                 if pose else result.missing.get(obj))
        print(f'  {obj}: {error}')
    return figures


def _worker(name: str) -> None:
    """``--worker``: the benchmark pair tracked in configuration ``name``, ``N`` pairs for each
    line ``N`` read from stdin; prints each block's CPU times (ms) as a JSON list."""
    cv2.setNumThreads(1)
    jpeg_left, jpeg_right, info = render_four_objects()
    left = cv2.imdecode(jpeg_left, cv2.IMREAD_COLOR)
    right = cv2.imdecode(jpeg_right, cv2.IMREAD_COLOR)
    tracker = StereoTracker(StereoRig.default(), tracker_config(name))
    for _ in range(20):  # warm-up
        tracker.process(0.0, left, right, info['pan'], info['tilt'])
    print('ready', flush=True)
    for line in sys.stdin:
        cpu = []
        for _ in range(int(line)):
            c = time.thread_time()
            tracker.process(0.0, left, right, info['pan'], info['tilt'])
            cpu.append(1e3 * (time.thread_time() - c))
        print(json.dumps(cpu), flush=True)


def bench_ab(old_src: Path, pairs: int, rounds: int, configs: list[str], block: int = 20
             ) -> None:
    """Per configuration and round, a worker process with the ts_tracker package in
    ``old_src`` first on the path ("old") and one with the installed package ("new") track
    ``pairs`` pairs each in alternating blocks of ``block`` pairs (a change of the machine's
    load hits both alike); prints the CPU medians."""
    if not (old_src / 'ts_tracker' / 'tracker.py').is_file():
        sys.stderr.write(f'bench_tracker: {old_src} holds no ts_tracker package\n')
        raise SystemExit(2)
    medians: dict[str, dict[str, list[float]]] = {c: {'old': [], 'new': []} for c in configs}
    for r in range(rounds):
        for c in configs:
            workers = {}
            for label in ('old', 'new'):
                env = dict(os.environ)
                if label == 'old':
                    env['PYTHONPATH'] = os.pathsep.join(
                        p for p in (str(old_src), env.get('PYTHONPATH', '')) if p)
                workers[label] = subprocess.Popen(
                    [sys.executable, __file__, '--worker', c], env=env, text=True,
                    stdin=subprocess.PIPE, stdout=subprocess.PIPE)
            times: dict[str, list[float]] = {'old': [], 'new': []}
            try:
                for worker in workers.values():
                    if worker.stdout.readline().strip() != 'ready':
                        raise SystemExit(f'bench_tracker: a {c} worker did not start')
                for _ in range(max(pairs // block, 1)):
                    for label, worker in workers.items():
                        worker.stdin.write(f'{block}\n')
                        worker.stdin.flush()
                        times[label] += json.loads(worker.stdout.readline())
            finally:
                for worker in workers.values():
                    worker.stdin.close()
                    worker.wait()
            for label in ('old', 'new'):
                medians[c][label].append(float(np.median(times[label])))
            print(f'round {r + 1}, {CONFIGS[c]}: CPU median old {medians[c]["old"][-1]:.2f} ms, '
                  f'new {medians[c]["new"][-1]:.2f} ms (load average {os.getloadavg()[0]:.1f})',
                  flush=True)
    print(f'\n| configuration | CPU median, {old_src} | CPU median, this checkout |')
    print('|---|---|---|')
    for c in configs:
        old = ' / '.join(f'{m:.2f}' for m in medians[c]['old'])
        new = ' / '.join(f'{m:.2f}' for m in medians[c]['new'])
        print(f'| {CONFIGS[c]} | {old} ms | {new} ms |')


def bench_switch(switch: str, pairs: int, rounds: int, configs: list[str], block: int = 20
                 ) -> None:
    """One process, two trackers that differ only in the boolean ``switch``
    (``section.field`` of the tracker configuration, e.g.
    ``segmentation.matting_background_samples``): per configuration, ``rounds`` x ``pairs``
    pairs each in alternating blocks of ``block``; prints the CPU medians and their ratio."""
    cv2.setNumThreads(1)
    section, _, field = switch.partition('.')
    jpeg_left, jpeg_right, info = render_four_objects()
    left = cv2.imdecode(jpeg_left, cv2.IMREAD_COLOR)
    right = cv2.imdecode(jpeg_right, cv2.IMREAD_COLOR)
    for c in configs:
        base = tracker_config(c) or TrackerConfig()
        part = getattr(base, section, None)
        if part is None or not isinstance(getattr(part, field, None), bool):
            sys.stderr.write(f'bench_tracker: --switch {switch} is not a boolean parameter\n')
            raise SystemExit(2)
        trackers = {value: StereoTracker(StereoRig.default(), replace(
            base, **{section: replace(part, **{field: value})})) for value in (False, True)}
        times: dict[bool, list[float]] = {False: [], True: []}
        for _ in range(rounds * max(pairs // block, 1)):
            for value, tracker in trackers.items():
                for _ in range(block):
                    t = time.thread_time()
                    tracker.process(0.0, left, right, info['pan'], info['tilt'])
                    times[value].append(time.thread_time() - t)
        off, on = (1e3 * float(np.median(times[v])) for v in (False, True))
        print(f'{CONFIGS[c]}: {switch} false {off:.2f} ms, true {on:.2f} ms CPU median per pair '
              f'({len(times[True])} pairs each, blocks of {block} interleaved; load average '
              f'{os.getloadavg()[0]:.1f}), ratio {on / off:.3f}', flush=True)


def bench_node(bag: Path, rate: float, params: Path | None = None) -> None:
    import rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from visualization_msgs.msg import MarkerArray

    from ts_bringup.node_harness import RosGraph, in_process_ros
    from ts_rosbag import open_bag

    with open_bag(bag) as b:
        pairs = b.topics['/stereo/left/image_raw/compressed'].count
        duration = b.duration_s
    graph = RosGraph(log_dir=Path(tempfile.mkdtemp(prefix='bench_tracker_')))
    in_process_ros(graph.env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('bench_probe', context=ctx)
    received: list[float] = []
    node.create_subscription(MarkerArray, '/tracker/objects',
                             lambda m: received.append(time.monotonic()),
                             QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE))
    executor = rclpy.executors.SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    try:
        graph.start('tracker', 'tracker',
                    *(('--ros-args', '--params-file', str(params)) if params else ()))
        graph.wait_log('tracker', 'tracker ready', timeout=30)
        play = graph.start('play', 'bag_play', str(bag), '--rate', str(rate),
                           '--wait-for-subscribers', '/stereo/left/image_raw/compressed',
                           '/stereo/right/image_raw/compressed', '/head/joint_states')
        while play.alive():
            executor.spin_once(timeout_sec=0.05)
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline and len(received) < pairs:
            executor.spin_once(timeout_sec=0.05)
    finally:
        graph.stop_all()
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
    print(f'node ({params or "built-in defaults"}): {bag} played at {rate:g}x '
          f'({pairs / duration * rate:.1f} stereo pairs/s): '
          f'{len(received)} of {pairs} pairs published on /tracker/objects '
          f'({pairs - len(received)} dropped)')
    print(play.log().strip().splitlines()[-1] if play.log().strip() else '')


def bench_bags(specs: list[str]) -> None:
    """CPU time of ``StereoTracker.process`` per pair of each ``BAG[:PARAMS]`` as ``track_bag``
    tracks it (the bag's own objects and views; JPEG decoding not counted)."""
    from ts_tracker import tracker as tracker_module
    from ts_tracker.config import load_parameters, pipeline_config_from_parameters
    from ts_tracker.offline import track_bag

    cv2.setNumThreads(1)
    times: list[float] = []
    process = tracker_module.StereoTracker.process

    def timed(self, *args):
        c = time.thread_time()
        out = process(self, *args)
        times.append(time.thread_time() - c)
        return out

    tracker_module.StereoTracker.process = timed
    try:
        for spec in specs:
            bag, _, params = spec.partition(':')
            times.clear()
            flat = load_parameters(Path(params)) if params else {}
            track_bag(Path(bag), pipeline_config_from_parameters(flat))
            ms = 1e3 * np.array(times)
            print(f'bag {bag} ({params or "built-in defaults"}): {len(ms)} pairs, CPU median '
                  f'{np.median(ms):.2f} ms, p95 {np.percentile(ms, 95):.2f} ms (load average '
                  f'{os.getloadavg()[0]:.1f})')
    finally:
        tracker_module.StereoTracker.process = process


def bench_calls(pairs: int, configs: list[str]) -> None:
    """``--calls``: Python-level function calls (cProfile's count, builtins and numpy's C
    functions included) per ``StereoTracker.process`` on the benchmark pair, per configuration:
    with every call costing a few microseconds of interpreter and numpy overhead, the count
    says how much of a pair's time is overhead rather than arithmetic."""
    import cProfile
    import pstats

    cv2.setNumThreads(1)
    jpeg_left, jpeg_right, info = render_four_objects()
    left = cv2.imdecode(jpeg_left, cv2.IMREAD_COLOR)
    right = cv2.imdecode(jpeg_right, cv2.IMREAD_COLOR)
    for name in configs:
        tracker = StereoTracker(StereoRig.default(), tracker_config(name))
        for _ in range(10):  # warm caches and the first-frame searches
            tracker.process(0.0, left, right, info['pan'], info['tilt'])
        profile = cProfile.Profile()
        profile.enable()
        for _ in range(pairs):
            tracker.process(0.0, left, right, info['pan'], info['tilt'])
        profile.disable()
        stats = pstats.Stats(profile)
        print(f'calls, {CONFIGS[name]}: {stats.total_calls / pairs:.0f} function calls per '
              f'pair ({pairs} pairs)')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--pairs', type=int, default=300)
    parser.add_argument('--node', type=Path, default=None, help='bag to replay into the node')
    parser.add_argument('--rate', type=float, default=2.0)
    parser.add_argument('--node-params', type=Path, default=None,
                        help='parameter file for the node (e.g. config/objects/<scene>.yaml)')
    parser.add_argument('--configs', nargs='+', choices=list(CONFIGS), default=list(CONFIGS))
    parser.add_argument('--ab', type=Path, default=None,
                        help='ts_tracker source folder of another checkout to compare with')
    parser.add_argument('--rounds', type=int, default=3)
    parser.add_argument('--switch', default=None, metavar='SECTION.FIELD',
                        help='compare a boolean parameter off and on in one process')
    parser.add_argument('--bags', nargs='+', default=None, metavar='BAG[:PARAMS]',
                        help='time the core on these bags instead (with PARAMS if given)')
    parser.add_argument('--json', action='store_true', help='print only the figures as JSON')
    parser.add_argument('--calls', action='store_true',
                        help='count the function calls per pair (cProfile) instead of timing')
    parser.add_argument('--worker', choices=list(CONFIGS), default=None,
                        help='(used by --ab) track blocks of pairs read from stdin')
    args = parser.parse_args()
    if args.worker is not None:
        _worker(args.worker)
        return 0
    if args.calls:
        bench_calls(args.pairs, args.configs)
        return 0
    if args.bags:
        bench_bags(args.bags)
        return 0
    if args.switch is not None:
        bench_switch(args.switch, args.pairs, args.rounds, args.configs)
        return 0
    if args.ab is not None:
        bench_ab(args.ab, args.pairs, args.rounds, args.configs)
        return 0
    if args.json:
        print(json.dumps({c: bench_core(args.pairs, c, quiet=True) for c in args.configs}))
        return 0
    for name in args.configs:
        bench_core(args.pairs, name)
    if args.node:
        bench_node(args.node, args.rate, args.node_params)
    return 0


if __name__ == '__main__':
    sys.exit(main())
