"""Selector timing: ts_select wall time on bags, and growth with demonstrations and objects.

    .venv/bin/python bench/bench_selector.py [--bag BAG ...] [--repeat 3]

1. ``ts_select BAG`` wall time (a fresh process: start-up, bag reading, tracking the images if
   the bag has no tracks, pool, selection), best of ``--repeat``, for every ``--bag`` (default:
   every bundled bag under bags/ and a tracks-only leapfrog bag written to a temporary folder).
2. Growth: pool + selection time (in process, best of 3) against the number of demonstrations
   J = 3..20 (leapfrog family, 2 objects) and the number of objects K = 2..6 (4 demonstrations;
   extra static objects placed at random), with the exponent b of a least-squares fit
   t = a * x^b on log-log axes.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import build_pool
from ts_selector.selection import select
from ts_selector.track_bags import write_track_bag
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations

ROOT = Path(__file__).resolve().parents[1]
EXTRA = ('blue', 'yellow', 'orange', 'magenta')


def raws(n_demos: int, n_objects: int, seed: int) -> list[RawDemonstration]:
    rng = np.random.default_rng(seed)
    sims = generate_demonstrations(load_scenario('leapfrog'), rng, n_demos, noise_m=0.003)
    out = []
    for s in sims:
        pos, ori = dict(s.positions), dict(s.orientations)
        n = len(s.times)
        for name in EXTRA[: n_objects - 2]:
            p = np.array([rng.uniform(-0.2, 0.3), rng.uniform(-0.3, 0.3), 0.78])
            pos[name] = p + rng.normal(0.0, 0.003, (n, 3))
            ori[name] = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
        out.append(RawDemonstration(s.index, s.times, pos, ori, s.salient))
    return out


def timed(demos: list[RawDemonstration]) -> float:
    best = float('inf')
    for _ in range(3):
        t0 = time.perf_counter()
        select(build_pool(demos))
        best = min(best, time.perf_counter() - t0)
    return best


def exponent(x: list[int], t: list[float]) -> float:
    return float(np.polyfit(np.log(x), np.log(t), 1)[0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--bag', nargs='*', default=None)
    ap.add_argument('--repeat', type=int, default=3)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    tracks = write_track_bag(tmp / 'leapfrog_tracks', generate_demonstrations(
        load_scenario('leapfrog'), np.random.default_rng(11), noise_m=0.002))
    bags = [Path(b) for b in args.bag] if args.bag else [
        *sorted(p.parent for p in (ROOT / 'bags').glob('*/scenario.yaml')), tracks]
    exe = str(Path(sys.executable).parent / 'ts_select')
    print(f'| bag | ts_select wall s (best of {args.repeat}) | selected |')
    print('|---|---|---|')
    for bag in bags:
        best, selected = float('inf'), ''
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            res = subprocess.run([exe, str(bag)], capture_output=True, text=True, check=False)
            best = min(best, time.perf_counter() - t0)
            selected = (res.stdout.strip().splitlines() or [''])[-1] if res.returncode == 0 \
                else f'exit {res.returncode}: {res.stderr.strip()}'
        name = bag.name if bag != tracks else 'leapfrog (tracks only, temporary)'
        print(f'| {name} | {best:.2f} | {selected} |')
    print()
    js = [3, 5, 8, 12, 16, 20]
    tj = [timed(raws(j, 2, seed=j)) for j in js]
    print('| demonstrations J | ' + ' | '.join(map(str, js)) + ' | exponent |')
    print('|---' * (len(js) + 2) + '|')
    print('| pool + selection s | ' + ' | '.join(f'{t:.3f}' for t in tj)
          + f' | {exponent(js, tj):.2f} |')
    print()
    ks = [2, 3, 4, 5, 6]
    tk = [timed(raws(4, k, seed=k)) for k in ks]
    print('| objects K | ' + ' | '.join(map(str, ks)) + ' | exponent |')
    print('|---' * (len(ks) + 2) + '|')
    print('| pool + selection s | ' + ' | '.join(f'{t:.3f}' for t in tk)
          + f' | {exponent(ks, tk):.2f} |')


if __name__ == '__main__':
    main()
