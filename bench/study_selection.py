"""Randomised study of the task space selector against two baselines, on the same trials.

    .venv/bin/python bench/study_selection.py [--trials 250] [--seed 7] [--markdown]

Each trial draws a scenario family of ts_sim (leapfrog, basket, place, gesture, pour), 3 to 10
demonstrations, new placements, movers and time warps (ts_sim's teacher), and tracking-level noise
up to 1 cm: i.i.d. Gaussian with sigma ~ U(0, 0.01) m on every object position in every sample, and
on every principal axis a random tilt of sigma / 0.1 rad. Then three selectors run on the same pool:

- ``dtw``: this package (variance by multi-dimensional DTW + attention, ts_selector.select);
- ``no_dtw``: plain inter-trial variance without DTW (demonstrations linearly time-normalised to
  a common length, per-step inter-trial standard deviation averaged), same selection rules;
- ``tapas``: TAPAS-style: per candidate space a GMM (scikit-learn, K = 5, full covariances) on
  (phase, x) of all demonstrations, the precision of the GMR conditional x | phase averaged over
  the phase, relative precision = precision / best precision, kept when >= the same threshold;
  same conflict rules.

A trial is correct when the selected task spaces are exactly the scenario's
``expected_task_spaces`` (or their ``equivalent_task_spaces``), matched by kind and objects.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter, defaultdict

import numpy as np
from numpy.typing import NDArray
from sklearn.mixture import GaussianMixture

from ts_pool.demonstration import RawDemonstration
from ts_pool.pool import TaskSpacePool, build_pool
from ts_selector.criteria import AttentionCriterion, CriterionContext, unit_scale
from ts_selector.matching import matches_expected, signature
from ts_selector.selection import select
from ts_sim.scenario import load_scenario
from ts_sim.teacher import generate_demonstrations

FAMILIES = ('leapfrog', 'basket', 'place', 'gesture', 'pour')


def _rotate_axes(q: NDArray[np.float64], sigma: float, rng: np.random.Generator,
                 ) -> NDArray[np.float64]:
    """Compose each quaternion (x, y, z, w) with a random small rotation of std ``sigma`` rad."""
    if sigma <= 0:
        return q
    r = rng.normal(0.0, sigma, size=(len(q), 3))
    ang = np.linalg.norm(r, axis=1, keepdims=True)
    axis = r / np.where(ang > 0, ang, 1.0)
    dq = np.hstack([axis * np.sin(ang / 2), np.cos(ang / 2)])
    x1, y1, z1, w1 = dq.T
    x2, y2, z2, w2 = q.T
    return np.stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
                     w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2], axis=1)


def make_trial(rng: np.random.Generator) -> tuple[str, list[RawDemonstration], int, float]:
    family = FAMILIES[int(rng.integers(len(FAMILIES)))]
    scenario = load_scenario(family)
    n = int(rng.integers(3, 11))
    sigma = float(rng.uniform(0.0, 0.01))
    sims = generate_demonstrations(scenario, rng, n_demonstrations=n)
    raws = []
    for s in sims:
        pos = {k: v + rng.normal(0.0, sigma, v.shape) for k, v in s.positions.items()}
        ori = {k: _rotate_axes(v, sigma / 0.1, rng) for k, v in s.orientations.items()}
        raws.append(RawDemonstration(s.index, s.times, pos, ori, s.salient))
    return family, raws, n, sigma


class NoDtwVarianceCriterion:
    """Plain inter-trial variance without DTW (baseline)."""

    name = 'variance'

    def __init__(self, weight: float = 1.0, samples: int = 100) -> None:
        self.weight = weight
        self.samples = samples

    def score(self, pool: TaskSpacePool, context: CriterionContext) -> dict[str, float]:
        cfg = context.variance
        d, motion = {}, {}
        u = np.linspace(0.0, 1.0, self.samples)
        for space in pool.task_spaces:
            scale = unit_scale(space.unit, cfg)
            resampled = []
            for t in pool.trajectories(space.name):
                v = np.linspace(0.0, 1.0, len(t))
                resampled.append(np.stack([np.interp(u, v, t[:, k] * scale)
                                           for k in range(t.shape[1])], axis=1))
            X = np.stack(resampled)  # (J, S, D)
            d[space.name] = float(np.mean(np.sqrt(np.mean(np.var(X, axis=0, ddof=1), axis=1))))
            from ts_selector.criteria import motion_extent

            motion[space.name] = max(motion_extent(x, cfg.motion_window) for x in X)
        context.motion.update(motion)
        context.dissimilarity = d
        moving = [n for n in d if motion[n] >= cfg.static_threshold_m]
        if not moving:
            return {n: float('nan') for n in d}
        best = min(d[n] for n in moving)
        eps = cfg.noise_floor_m
        return {n: (best + eps) / (d[n] + eps) if n in moving else float('nan') for n in d}

    def fitness(self, pool: TaskSpacePool, context: CriterionContext) -> None:
        return None


class TapasCriterion:
    """TAPAS-style relative precision of a GMM per candidate space (baseline)."""

    name = 'variance'

    def __init__(self, weight: float = 1.0, components: int = 5, seed: int = 0) -> None:
        self.weight = weight
        self.components = components
        self.seed = seed

    def _precision(self, trajs: list[NDArray[np.float64]]) -> float:
        data = np.vstack([np.column_stack([np.linspace(0.0, 1.0, len(t)), t]) for t in trajs])
        gmm = GaussianMixture(self.components, covariance_type='full', reg_covar=1e-6,
                              random_state=self.seed).fit(data)
        phases = np.linspace(0.0, 1.0, 20)
        prec = []
        for ph in phases:
            # GMR conditional covariance of x given the phase (law of total covariance)
            h = np.array([w * np.exp(-0.5 * (ph - m[0]) ** 2 / c[0, 0]) / np.sqrt(c[0, 0])
                          for w, m, c in zip(gmm.weights_, gmm.means_, gmm.covariances_,
                                             strict=True)])
            h = h / max(h.sum(), 1e-300)
            mus, covs = [], []
            for m, c in zip(gmm.means_, gmm.covariances_, strict=True):
                mus.append(m[1:] + c[1:, 0] / c[0, 0] * (ph - m[0]))
                covs.append(c[1:, 1:] - np.outer(c[1:, 0], c[0, 1:]) / c[0, 0])
            mu = np.einsum('k,kd->d', h, np.array(mus))
            cov = sum(hk * (ck + np.outer(mk - mu, mk - mu))
                      for hk, ck, mk in zip(h, covs, mus, strict=True))
            prec.append(1.0 / np.trace(cov))
        return float(np.mean(prec))

    def score(self, pool: TaskSpacePool, context: CriterionContext) -> dict[str, float]:
        cfg = context.variance
        from ts_selector.criteria import motion_extent

        prec, motion = {}, {}
        for space in pool.task_spaces:
            scale = unit_scale(space.unit, cfg)
            trajs = [t * scale for t in pool.trajectories(space.name)]
            motion[space.name] = max(motion_extent(t, cfg.motion_window) for t in trajs)
            prec[space.name] = self._precision(trajs)
        context.motion.update(motion)
        moving = [n for n in prec if motion[n] >= cfg.static_threshold_m]
        if not moving:
            return {n: float('nan') for n in prec}
        best = max(prec[n] for n in moving)
        return {n: prec[n] / best if n in moving else float('nan') for n in prec}

    def fitness(self, pool: TaskSpacePool, context: CriterionContext) -> None:
        return None


METHODS = {
    'dtw': lambda: None,
    'no_dtw': lambda: [NoDtwVarianceCriterion(), AttentionCriterion()],
    'tapas': lambda: [TapasCriterion(), AttentionCriterion()],
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--trials', type=int, default=250)
    ap.add_argument('--seed', type=int, default=7)
    ap.add_argument('--methods', nargs='+', default=list(METHODS))
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    correct: dict[str, Counter[str]] = defaultdict(Counter)
    total: Counter[str] = Counter()
    confusion: dict[str, dict[str, Counter[str]]] = defaultdict(lambda: defaultdict(Counter))
    seconds: Counter[str] = Counter()
    failures: list[str] = []
    for trial in range(args.trials):
        family, raws, n, sigma = make_trial(rng)
        scenario = load_scenario(family)
        pool = build_pool(raws)
        total[family] += 1
        for method in args.methods:
            t0 = time.perf_counter()
            result = select(pool, METHODS[method]())
            seconds[method] += time.perf_counter() - t0
            ok = matches_expected(result.selected, pool, scenario.expected_task_spaces,
                                  getattr(scenario, 'equivalent_task_spaces', ()))
            correct[method][family] += int(ok)
            confusion[method][family][signature(result.selected, pool)] += 1
            if not ok and method == 'dtw':
                failures.append(f'trial {trial} {family} n={n} sigma={sigma:.4f}: '
                                f'{result.selected}')
    n_all = sum(total.values())
    print(f'# selection study: {n_all} trials, seed {args.seed}')
    print()
    print('| method | ' + ' | '.join(FAMILIES) + ' | all | s per trial |')
    print('|---' * (len(FAMILIES) + 3) + '|')
    for method in args.methods:
        cells = [f'{correct[method][f]}/{total[f]}' for f in FAMILIES]
        acc = sum(correct[method].values()) / n_all
        print(f'| {method} | ' + ' | '.join(cells) +
              f' | {100 * acc:.1f} % | {seconds[method] / n_all:.3f} |')
    for method in args.methods:
        print()
        print(f'confusion ({method}): rows = scenario (expected), columns = selected kinds')
        cols = sorted({c for f in FAMILIES for c in confusion[method][f]})
        print('| scenario (expected) | ' + ' | '.join(cols) + ' |')
        print('|---' * (len(cols) + 1) + '|')
        for f in FAMILIES:
            exp = '+'.join(sorted(e['kind'] for e in load_scenario(f).expected_task_spaces))
            print(f'| {f} ({exp}) | ' + ' | '.join(str(confusion[method][f][c]) for c in cols)
                  + ' |')
    if failures:
        print()
        print('dtw failures:')
        for line in failures:
            print(f'- {line}')


if __name__ == '__main__':
    main()
