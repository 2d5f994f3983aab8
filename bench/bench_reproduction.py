"""Reproduction benchmarks: optimisation time of a 200-step two-arm trajectory, and the
generalisation study (endpoint error over random new placements, selected task spaces against
the absolute-position baseline) on the bundled scenarios.

    .venv/bin/python bench/bench_reproduction.py [--runs 10] [--placements 50] [--seed 0]
        [--scenarios leapfrog basket place pour gesture] [--skip-study]

The study generates the demonstrations with the simulated teacher (ts_sim, 3 mm noise), builds
the pool, runs the selector and calls the same ``reproduce_study`` as ``ts_reproduce``.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

from ts_reproduction.attractor import make_attractor_dynamics
from ts_reproduction.offline import reproduce_study
from ts_reproduction.optimisation import HandTask, Obstacle, OptimisationConfig, TrajectoryOptimiser
from ts_reproduction.robot import load_robot


def bench_optimisation(runs: int, seed: int) -> None:
    robot = load_robot()
    rng = np.random.default_rng(seed)
    q0 = robot.home_active()
    y0, _ = robot.kinematics(q0)
    T, dt = 200, 0.02
    dyn = make_attractor_dynamics(T, dt, 12)
    s = np.linspace(0.0, 1.0, T)[:, None]
    shape = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    secs, evals, resid, viol = [], [], [], 0
    for _ in range(runs):
        tasks = []
        for h in range(2):
            goal = rng.uniform([0.05, -0.1, -0.05], [0.2, 0.1, 0.15])
            via = rng.normal(0.0, 0.03, 3)
            path = y0[h] + shape * goal + np.sin(np.pi * s) * via
            w = np.clip(0.5 + 0.5 * np.sin(np.pi * s + rng.uniform(0, 1)), 0.05, 1.0)
            tasks.append(HandTask(h, path, np.repeat(w, 3, axis=1)))
        centre = 0.5 * (y0[0] + y0[1]) + np.array([0.12, 0.0, -0.05])
        half = np.array([0.0, 0.0, 0.04])
        obs = [Obstacle(centre - half, centre + half, 0.04, 'box')]
        opt = TrajectoryOptimiser(robot, dyn, q0, tasks, obs, OptimisationConfig())
        res = opt.optimise()
        secs.append(res.seconds)
        evals.append(res.evaluations)
        resid.append(float(np.max(res.endpoint_residual)))
        viol += int(np.sum((res.rollout.q < robot.lower) | (res.rollout.q > robot.upper)))
    print(f'== optimisation, 200 steps, two arms, 16 joints, 12 attractors x 6: median '
          f'{np.median(secs):.3f} s (min {np.min(secs):.3f}, max {np.max(secs):.3f}) over {runs} '
          f'runs; evaluations median {int(np.median(evals))}; endpoint residual median '
          f'{1000 * np.median(resid):.2f} mm; joint limit violations {viol}')


def study(name: str, placements: int, seed: int) -> dict:
    from ts_pool.demonstration import RawDemonstration
    from ts_pool.pool import build_pool
    from ts_selector.selection import select
    from ts_sim.scenario import load_scenario
    from ts_sim.teacher import generate_demonstrations

    demos = generate_demonstrations(load_scenario(name), np.random.default_rng(seed),
                                    noise_m=0.003)
    raw = [RawDemonstration(d.index, d.times, d.positions, d.orientations, d.salient)
           for d in demos]
    pool = build_pool(raw)
    result = select(pool)
    t0 = time.perf_counter()
    rep = reproduce_study(pool, result, placements, seed).to_json()
    rep['scenario'] = name
    rep['study_s'] = time.perf_counter() - t0
    return rep


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument('--runs', type=int, default=10)
    p.add_argument('--placements', type=int, default=50)
    p.add_argument('--seed', type=int, default=0)
    p.add_argument('--scenarios', nargs='*',
                   default=['leapfrog', 'basket', 'place', 'pour', 'gesture'])
    p.add_argument('--skip-study', action='store_true')
    args = p.parse_args()
    print(f'# load average at start: {os.getloadavg()[0]:.2f}')
    bench_optimisation(args.runs, args.seed)
    if not args.skip_study:
        for name in args.scenarios:
            try:
                rep = study(name, args.placements, args.seed)
            except Exception as err:  # report and continue with the next scenario
                print(f'{name}: {type(err).__name__}: {err}')
                continue
            e, b = rep['endpoint_error_m'], rep['baseline_endpoint_error_m']
            print(f'{name:9s} selected {rep["selected"]} K={rep["n_components"]}  endpoint '
                  f'median {1000 * e["median"]:.2f} p95 {1000 * e["p95"]:.2f} max '
                  f'{1000 * e["max"]:.2f} mm | baseline {rep["baseline_task_spaces"]} median '
                  f'{1000 * b["median"]:.1f} p95 {1000 * b["p95"]:.1f} max {1000 * b["max"]:.1f} '
                  f'mm | violations {rep["joint_limit_violations"]} | optimisation median '
                  f'{rep["optimisation_s"]["median"]:.2f} s')
            print('  json ' + json.dumps(rep))
    print(f'# load average at end: {os.getloadavg()[0]:.2f}')


if __name__ == '__main__':
    main()
