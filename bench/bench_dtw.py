"""DTW speed: this package's batched DTW against dtaidistance's C dtw_ndim on the same pairs.

    .venv/bin/python bench/bench_dtw.py [--demos 4 8 12] [--repeat 5]

Pairs: every pair of demonstrations in every task space of a pool generated from ts_sim's
scenarios (leapfrog: 2 objects; basket; pour), 15 Hz demonstrations resampled to the pool grid
(dt 0.05 s). Three timings per configuration, best of ``--repeat``:
- ``own``: ts_selector.dtw.batch_dtw over all pairs, grouped by dimensionality (distances AND
  warping paths AND per-step costs, what the variance criterion uses);
- ``dtai_dist``: dtaidistance ``dtw_ndim.distance(use_c=True)`` per pair (distances only);
- ``dtai_path``: dtaidistance ``dtw_ndim.warping_path(use_c=True)`` per pair (paths, as the
  criterion needs them);
- ``selector``: ``ts_selector.dtw.run(pairs, 'dtaidistance')``, the default backend of the
  variance criterion (dtaidistance's C path plus the per-step costs along it).
Checks that the distances agree (max relative difference printed).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from dtaidistance import dtw_ndim

from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import build_pool
from ts_selector import dtw
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations


def pairs_of(scenario: str, n_demos: int, seed: int) -> list[tuple[np.ndarray, np.ndarray]]:
    sims = generate_demonstrations(load_scenario(scenario), np.random.default_rng(seed), n_demos,
                                   noise_m=0.003)
    pool = build_pool([RawDemonstration(s.index, s.times, s.positions, s.orientations,
                                        s.salient) for s in sims])
    out = []
    for space in pool.task_spaces:
        tr = [np.ascontiguousarray(t) for t in pool.trajectories(space.name)]
        out += [(tr[j], tr[k]) for j in range(len(tr)) for k in range(j + 1, len(tr))]
    return out


def best_of(fn, repeat: int) -> float:
    best = float('inf')
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--demos', type=int, nargs='+', default=[4, 8, 12])
    ap.add_argument('--repeat', type=int, default=5)
    args = ap.parse_args()
    print('| scenario | demos | pairs | own numpy (dist+paths) ms | dtai dist ms | dtai paths ms '
          '| selector default ms | own / dtai dist | own / dtai paths | selector / dtai paths '
          '| max rel diff |')
    print('|---|---|---|---|---|---|---|---|---|---|---|')
    for scenario in ('leapfrog', 'basket', 'pour'):
        for n in args.demos:
            pairs = pairs_of(scenario, n, seed=n)
            groups: dict[int, list] = {}
            for a, b in pairs:
                groups.setdefault(a.shape[1], []).append((a, b))
            own = best_of(lambda g=groups: [dtw.batch_dtw(x) for x in g.values()], args.repeat)
            dist = best_of(lambda p=pairs: [dtw_ndim.distance(a, b, use_c=True) for a, b in p],
                           args.repeat)
            path = best_of(lambda p=pairs: [dtw_ndim.warping_path(a, b, use_c=True) for a, b in p],
                           max(1, args.repeat // 2))
            default = best_of(lambda p=pairs: dtw.run(p, 'dtaidistance'),
                              max(1, args.repeat // 2))
            mine = [r.distance for g in groups.values() for r in dtw.batch_dtw(g)]
            ref = [dtw_ndim.distance(a, b, use_c=True) for g in groups.values() for a, b in g]
            rel = max(abs(x - y) / max(y, 1e-12) for x, y in zip(mine, ref, strict=True))
            print(f'| {scenario} | {n} | {len(pairs)} | {1e3 * own:.1f} | {1e3 * dist:.1f} '
                  f'| {1e3 * path:.1f} | {1e3 * default:.1f} | {own / dist:.2f} '
                  f'| {own / path:.2f} | {default / path:.2f} | {rel:.1e} |')


if __name__ == '__main__':
    main()
