"""Speed of the human model per frame: marker IK (warm-started) + effort + discomfort.

    taskset -c 0 env OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_human_model.py

Two inputs: the simulated Fig. 5 teacher (27 Plug-in-Gait markers, 100 Hz, 2 mm noise) and the
real tennis serves (OptiTrack, 50 Hz, 27 of its 39 markers in the map). Times the full
``HumanModelPipeline.process`` call (label lookup, IK, hand speed, costs) per frame after the
first (cold) frame, and the parts separately; prints median and 90th percentile of the thread's
CPU time (``time.thread_time``: what one core spends, not inflated when other processes share
the machine) and of the wall-clock time.

    .venv/bin/python bench/bench_human_model.py --node [BAG]

The node's whole path per ``/mocap/markers`` message (default ``bags/figure8``): an in-process
``HumanModelNode`` (publishers matched by nobody) takes every frame through ``on_markers``
(message to arrays, the pipeline, joint states, costs and hands back to messages, three
publishes); the pipeline alone on the same frames in the same run gives the node's overhead as a
ratio. A node that needs more than a core's 1 / rate per frame falls behind a live stream.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from ts_human_model.mocap_io import read_c3d
from ts_human_model.pipeline import HumanModelPipeline
from ts_sim.mocap_teacher import Figure8Config, figure8_demonstration

DATA = Path(__file__).resolve().parents[1] / 'src/ts_human_model/test/data'


def _time_frames(pipeline: HumanModelPipeline, times, labels, positions) -> dict[str, list]:
    pipeline.reset()
    pipeline.process(float(times[0]), labels, positions[0])  # cold start, not timed
    out: dict[str, list] = {'frame cpu': [], 'frame wall': [], 'ik cpu': [], 'costs cpu': []}
    for k in range(1, len(times)):
        c0, t0 = time.thread_time(), time.perf_counter()
        result = pipeline.process(float(times[k]), labels, positions[k])
        out['frame wall'].append(time.perf_counter() - t0)
        out['frame cpu'].append(time.thread_time() - c0)
        # the parts, re-run from the same warm start (the pipeline state is restored after)
        targets = pipeline.targets(labels, positions[k])
        q = result.ik.q
        pipeline.ik.q = q.copy()
        c1 = time.thread_time()
        pipeline.ik.solve(targets)
        c2 = time.thread_time()
        pipeline.costs.arm_costs(q)
        c3 = time.thread_time()
        pipeline.ik.q = q.copy()
        out['ik cpu'].append(c2 - c1)
        out['costs cpu'].append(c3 - c2)
    return out


def _node_path(bag: Path) -> int:
    import rclpy

    from ts_human_model.conversions import markers_to_frame
    from ts_human_model.human_model_node import HumanModelNode
    from ts_rosbag import BagError, open_bag

    try:
        with open_bag(bag) as reader:
            frames = [msg for _, _, msg in reader.messages(topics=['/mocap/markers'])]
    except BagError as err:
        print(f'bench_human_model: {err}')
        return 2
    if len(frames) < 2:
        print(f'bench_human_model: {bag} has fewer than 2 /mocap/markers messages')
        return 2
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ.setdefault('ROS_DOMAIN_ID', str(150 + os.getpid() % 50))
    rclpy.init()
    try:
        node = HumanModelNode()
        node.on_markers(frames[0])  # cold start, not timed
        node_cpu = []
        for msg in frames[1:]:
            c0 = time.thread_time()
            node.on_markers(msg)
            node_cpu.append(time.thread_time() - c0)
        node.pipeline.reset()
        pipeline_cpu = []
        for msg in frames:
            t, labels, positions = markers_to_frame(msg)
            c0 = time.thread_time()
            node.pipeline.process(t, labels, positions)
            pipeline_cpu.append(time.thread_time() - c0)
        node.destroy_node()
    finally:
        rclpy.try_shutdown()
    node_ms, pipe_ms = np.median(node_cpu) * 1e3, np.median(pipeline_cpu[1:]) * 1e3
    print(f'{bag}: {len(frames)} /mocap/markers frames, load average {os.getloadavg()[0]:.1f}')
    print(f'  node on_markers CPU median {node_ms:6.3f} ms   p90 '
          f'{np.percentile(node_cpu, 90) * 1e3:6.3f} ms')
    print(f'  pipeline alone  CPU median {pipe_ms:6.3f} ms   p90 '
          f'{np.percentile(pipeline_cpu[1:], 90) * 1e3:6.3f} ms')
    print(f'  node / pipeline {node_ms / pipe_ms:.2f}; at 100 Hz the node needs '
          f'{node_ms / 10.0:.0%} of a core')
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--node', nargs='?', type=Path, const=Path(__file__).resolve().parents[1]
                        / 'bags' / 'figure8', default=None, metavar='BAG',
                        help='time the node path on a bag of /mocap/markers (default figure8)')
    args = parser.parse_args()
    if args.node is not None:
        return _node_path(args.node)
    affinity = sorted(os.sched_getaffinity(0)) if hasattr(os, 'sched_getaffinity') else '?'
    print(f'CPUs available to this process: {affinity}; '
          f'OPENBLAS_NUM_THREADS={os.environ.get("OPENBLAS_NUM_THREADS", "unset")}; '
          f'load average {os.getloadavg()[0]:.1f}')
    demo = figure8_demonstration(Figure8Config(noise_m=0.002), np.random.default_rng(1))
    rec = read_c3d(DATA / 'kinematics_tennis_serve.c3d')
    cases = [('simulated teacher (Fig. 5), 1900 frames', demo.times, demo.labels, demo.positions),
             ('tennis serves (real), 1092 frames', rec.times, rec.labels, rec.positions)]
    pipeline = HumanModelPipeline()
    for name, times, labels, positions in cases:
        r = _time_frames(pipeline, times, labels, positions)
        print(name)
        for k, v in r.items():
            print(f'  {k:11s} median {np.median(v) * 1e3:6.3f} ms   p90 '
                  f'{np.percentile(v, 90) * 1e3:6.3f} ms')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
