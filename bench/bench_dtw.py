"""DTW speed: the selector's DTW step against dtaidistance's C dtw_ndim on the same pairs.

    .venv/bin/python bench/bench_dtw.py [--demos 3 5 8 12 16 20] [--repeat 5]
        [--scenarios leapfrog basket place gesture pour] [--clock wall|cpu] [--parallel]
    .venv/bin/python bench/bench_dtw.py --select [--demos ...]   # whole select() per J

Per configuration (a ts_sim scenario, J demonstrations at 15 Hz resampled to the pool grid,
dt 0.05 s, tracking-level noise 3 mm), the pool's S task spaces (radians scaled to metres as
the variance criterion does) and the selection of ``ts_selector.select`` on that pool:

- ``selector``: what ``ts_selector.select`` runs for DTW, in one timing:
  ``criteria.pairwise_dtw`` (every pair j < k in every task space: distance, warping path,
  per-step costs; S J (J-1) / 2 pairs) plus ``dtw.medoid_paths`` on the alignment series (the
  selected spaces stacked: J (J-1) / 2 distances for the medoid, J - 1 paths to it);
- ``numpy``: the same step with the own numpy backend (``backend='numpy'``);
- reference on the same S J (J-1) / 2 + J (J-1) / 2 pairs, distances only, with contiguous
  float64 arrays prepared outside the timing: ``dist_fast``, dtaidistance's
  ``dtw_ndim.distance_fast`` per pair; ``matrix``, ``dtw_ndim.distance_matrix_fast`` per task
  space and for the alignment series (C loop over all pairs, ``parallel=False``, or
  ``parallel=True`` with ``--parallel``); ``path``, ``dtw_ndim.warping_path`` per pair (paths,
  the function the selector called before);
- the ratios of ``selector`` to each reference (target <= 1.5);
- ``matrix distinct``: ``distance_matrix_fast`` on the task spaces with distinct trajectories
  only (``distinct S``: role-based spaces identical to a named space in every demonstration
  counted once, as ``pairwise_dtw`` computes them) plus the alignment series, and the
  selector's ratio to it: the cost per pair actually computed.

Best of ``--repeat`` for every timing, the timings of one configuration interleaved. Checks that
the selector's distances equal ``dtw_ndim.distance`` (max relative difference printed) and its
paths ``dtw_ndim.warping_path``. Pin to one core for single-core figures
(``taskset -c 0``, ``OPENBLAS_NUM_THREADS=1``).
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

import numpy as np
from dtaidistance import dtw_ndim

from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import TaskSpacePool, build_pool
from ts_selector.criteria import VarianceConfig
from ts_selector.selection import select
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations


def make_pool(scenario: str, n_demos: int, seed: int) -> TaskSpacePool:
    sims = generate_demonstrations(load_scenario(scenario), np.random.default_rng(seed), n_demos,
                                   noise_m=0.003)
    return build_pool([RawDemonstration(s.index, s.times, s.positions, s.orientations,
                                        s.salient) for s in sims])


CLOCKS = {'wall': time.perf_counter, 'cpu': time.process_time}


def best_of(fns: dict[str, Callable[[], object]], repeat: int, clock: str = 'wall',
            ) -> dict[str, float]:
    """Best time of every function (``clock``: 'wall' or 'cpu', the process's CPU time, which
    leaves out the waits for a core on a shared machine), the repetitions interleaved."""
    now = CLOCKS[clock]
    best = dict.fromkeys(fns, float('inf'))
    for _ in range(repeat):
        for name, fn in fns.items():
            t0 = now()
            fn()
            best[name] = min(best[name], now() - t0)
    return best


def measure(scenario: str, n: int, repeat: int, parallel: bool, clock: str,
            ) -> tuple[str, tuple[float, ...]]:
    """One table row and its ratios (module doc)."""
    # imported here so that ``--select`` also runs against older ts_selector versions
    from ts_selector import dtw
    from ts_selector.criteria import pairwise_dtw, unit_scale
    from ts_selector.selection import alignment_series

    pool = make_pool(scenario, n, seed=n)
    cfg = VarianceConfig()
    series = {s.name: [t * unit_scale(s.unit, cfg) for t in pool.trajectories(s.name)]
              for s in pool.task_spaces}
    drive = alignment_series(pool, select(pool).selected, cfg)
    groups = [[np.ascontiguousarray(t, dtype=np.double) for t in g]
              for g in [*series.values(), drive]]
    pairs = [(g[j], g[k]) for g in groups for j in range(n) for k in range(j + 1, n)]
    # the task spaces with distinct trajectories (pairwise_dtw computes each of them once)
    seen: dict[bytes, int] = {}
    for q, g in enumerate(groups[:-1]):
        seen.setdefault(b''.join(t.tobytes() for t in g) + str([t.shape for t in g]).encode(), q)
    distinct = [groups[q] for q in seen.values()] + [groups[-1]]

    def selector(backend: str = 'dtaidistance') -> None:
        pairwise_dtw(series, backend)
        dtw.medoid_paths(drive, backend)

    t = best_of({
        'selector': selector,
        'numpy': lambda: selector('numpy'),
        'dist_fast': lambda: [dtw_ndim.distance_fast(a, b) for a, b in pairs],
        'matrix': lambda: [dtw_ndim.distance_matrix_fast(g, parallel=parallel) for g in groups],
        'matrix_distinct': lambda: [dtw_ndim.distance_matrix_fast(g, parallel=parallel)
                                    for g in distinct],
        'path': lambda: [dtw_ndim.warping_path(a, b, use_c=True) for a, b in pairs],
    }, repeat, clock)
    results = pairwise_dtw(series)
    mine = [d for name in series for d in results[name].distance.tolist()]
    mine += list(dtw.distances([(drive[j], drive[k]) for j in range(n) for k in range(j + 1, n)]))
    ref = [dtw_ndim.distance(a, b, use_c=True) for a, b in pairs]
    rel = max(abs(x - y) / max(y, 1e-12) for x, y in zip(mine, ref, strict=True))
    paths = [results[name][p].path for name in series for p in range(len(results[name]))]
    if not all(np.array_equal(p, np.asarray(dtw_ndim.warping_path(a, b, use_c=True)))
               for p, (a, b) in zip(paths, pairs, strict=False)):
        raise SystemExit(f'{scenario} J={n}: a warping path differs from dtaidistance')
    r = (t['selector'] / t['dist_fast'], t['selector'] / t['matrix'],
         t['selector'] / t['path'], t['numpy'] / t['matrix'],
         t['selector'] / t['matrix_distinct'])
    ms = {k: f'{1e3 * v:.1f}' for k, v in t.items()}
    return (f'| {scenario} | {n} | {len(series)} | {len(distinct) - 1} | {len(pairs)} '
            f'| {ms["selector"]} | {ms["numpy"]} | {ms["dist_fast"]} | {ms["matrix"]} '
            f'| {ms["path"]} | {r[0]:.2f} | {r[1]:.2f} | {r[2]:.2f} | {r[3]:.2f} '
            f'| {ms["matrix_distinct"]} | {r[4]:.2f} | {rel:.1e} |'), r


def select_times(scenarios: list[str], demos: list[int], repeat: int) -> None:
    """CPU ms of ``ts_selector.select`` (the whole selector) per scenario and J, best of
    ``repeat``; imports nothing else of ts_selector, so it runs against older versions too."""
    import ts_selector

    print(f'# select() CPU ms, best of {repeat}; ts_selector from {ts_selector.__file__}; '
          f'load average {os.getloadavg()[0]:.1f}')
    print('| scenario | ' + ' | '.join(f'J={n}' for n in demos) + ' |')
    print('|---|' + '---|' * len(demos))
    for scenario in scenarios:
        row = []
        for n in demos:
            pool = make_pool(scenario, n, seed=n)
            row.append(1e3 * best_of({'select': lambda p=pool: select(p)}, repeat, 'cpu')['select'])
        print(f'| {scenario} | ' + ' | '.join(f'{t:.1f}' for t in row) + ' |')


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--demos', type=int, nargs='+', default=[3, 5, 8, 12, 16, 20])
    ap.add_argument('--repeat', type=int, default=5)
    ap.add_argument('--scenarios', nargs='+',
                    default=['leapfrog', 'basket', 'place', 'gesture', 'pour'])
    ap.add_argument('--clock', choices=sorted(CLOCKS), default='wall',
                    help="'cpu': the process's CPU time (robust to other load on the machine)")
    ap.add_argument('--parallel', action='store_true',
                    help='distance_matrix_fast with parallel=True (OpenMP)')
    ap.add_argument('--select', action='store_true',
                    help='instead: CPU time of the whole ts_selector.select per scenario and J')
    args = ap.parse_args()
    if args.select:
        select_times(args.scenarios, args.demos, args.repeat)
        return
    from ts_selector import dtw

    print(f'# dtaidistance C API direct: {dtw.c_api_available()}; cores: '
          f'{sorted(os.sched_getaffinity(0))}; load average {os.getloadavg()[0]:.1f}; '
          f'matrix parallel={args.parallel}; clock {args.clock}')
    print('| scenario | J | S | distinct S | pairs | selector ms | numpy ms | dist_fast ms '
          '| matrix ms | path ms | sel/dist_fast | sel/matrix | sel/path | numpy/matrix '
          '| matrix distinct ms | sel/matrix distinct | max rel diff |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    ratios = []
    for scenario in args.scenarios:
        for n in args.demos:
            row, r = measure(scenario, n, args.repeat, args.parallel, args.clock)
            print(row)
            ratios.append(r)
    worst = np.max(np.array(ratios), axis=0)
    print(f'\nworst ratios: selector/dist_fast {worst[0]:.2f}, selector/matrix {worst[1]:.2f}, '
          f'selector/path {worst[2]:.2f}, numpy/matrix {worst[3]:.2f}, selector/matrix on the '
          f'distinct spaces {worst[4]:.2f}; load average now {os.getloadavg()[0]:.1f}')


if __name__ == '__main__':
    main()
