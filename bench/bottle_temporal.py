"""What temporal filtering of the tracked bottle would give (issue 3; measures and prints).

    .venv/bin/python bench/bottle_temporal.py BAG [BAG ...] [--params PARAMS]

PARAMS defaults to src/ts_tracker/config/objects/pour.yaml.

The tracker reports every stereo pair on its own. The bottle's remaining error is its elevation
when it lies along the baseline (docs/tracker.md); this asks how much of it is frame-to-frame
noise that a filter over time removes, and how much is bias that persists over many frames.
Each bag is tracked once (as ``ts_track --evaluate``); then the elongated objects' axes and
only the axes are replaced by filtered ones (the centres move by centimetres per pair while
the teacher shakes the bottle) and scored again with the same frames and criteria:

- ``causal a/b``: an alpha-beta (constant-velocity) filter, what a live node could run, restarted
  after a gap of more than 0.2 s;
- ``centred k``: the mean over the k frames either side (not causal: the lower bound of what
  smoothing can do, for an offline path).
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import sys
from pathlib import Path

import numpy as np

from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.errors import TrackerError
from ts_tracker.evaluation import evaluate
from ts_tracker.offline import TrackedBag, track_bag

GAP_S = 0.2


def _elongated(bag: TrackedBag, ratio: float = 1.8) -> set[str]:
    return {n for n, s in bag.ground_truth_scales.items() if s[2] >= ratio * max(s[0], s[1])}


def _runs(stamps: np.ndarray) -> list[slice]:
    cuts = np.flatnonzero(np.diff(stamps) > GAP_S) + 1
    edges = [0, *cuts.tolist(), len(stamps)]
    return [slice(a, b) for a, b in itertools.pairwise(edges)]


def alpha_beta(t: np.ndarray, x: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """Causal constant-velocity filter of the rows of ``x`` (n, d) at times ``t``."""
    out = np.empty_like(x)
    for run in _runs(t):
        tr, xr = t[run], x[run]
        est, vel = xr[0].copy(), np.zeros(x.shape[1])
        out[run.start] = est
        for i in range(1, len(tr)):
            dt = tr[i] - tr[i - 1]
            pred = est + dt * vel
            r = xr[i] - pred
            est = pred + alpha * r
            vel = vel + beta / dt * r
            out[run.start + i] = est
    return out


def centred(t: np.ndarray, x: np.ndarray, k: int) -> np.ndarray:
    out = np.empty_like(x)
    for run in _runs(t):
        xr = x[run]
        for i in range(len(xr)):
            out[run.start + i] = xr[max(0, i - k):i + k + 1].mean(axis=0)
    return out


def filtered(bag: TrackedBag, names: set[str], method) -> TrackedBag:
    """A copy of ``bag`` whose objects ``names`` have filtered axes (centres as tracked: the
    shaking phase moves them by centimetres between pairs, which any smoothing blurs)."""
    outputs = list(bag.outputs)
    for name in names:
        idx = [i for i, o in enumerate(outputs) if name in o.frame.objects]
        if len(idx) < 3:
            continue
        t = np.array([outputs[i].frame.stamp for i in idx])
        poses = [outputs[i].frame.objects[name] for i in idx]
        a = method(t, np.array([q.axis for q in poses]))
        a /= np.linalg.norm(a, axis=1, keepdims=True)
        for j, i in enumerate(idx):
            pose = dataclasses.replace(poses[j], axis=a[j])
            frame = dataclasses.replace(outputs[i].frame,
                                        objects={**outputs[i].frame.objects, name: pose})
            outputs[i] = dataclasses.replace(outputs[i], frame=frame)
    return dataclasses.replace(bag, outputs=outputs)


def _row(label: str, bag: TrackedBag, names: set[str], config) -> str:
    acc = evaluate(bag, bag.rig, config.tracker.geometry)
    cells = []
    for name in sorted(names):
        o = acc.objects[name]
        ax = np.array(o.axis_errors_deg)
        cells.append(f'{name}: RMSE {1000 * o.position_rmse_m:5.2f} mm, axis median / p95 '
                     f'{np.median(ax):4.2f} / {np.percentile(ax, 95):5.2f} deg')
    return f'  {label:<16} ' + '; '.join(cells)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bags', nargs='+', type=Path)
    parser.add_argument('--params', type=Path,
                        default=Path('src/ts_tracker/config/objects/pour.yaml'))
    args = parser.parse_args()
    config = pipeline_config_from_parameters(load_parameters(args.params))
    methods = {'tracker': None,
               'causal 0.5/0.1': lambda t, x: alpha_beta(t, x, 0.5, 0.1),
               'causal 0.3/0.05': lambda t, x: alpha_beta(t, x, 0.3, 0.05),
               'causal 0.2/0.02': lambda t, x: alpha_beta(t, x, 0.2, 0.02),
               'centred 1': lambda t, x: centred(t, x, 1),
               'centred 2': lambda t, x: centred(t, x, 2),
               'centred 4': lambda t, x: centred(t, x, 4)}
    for path in args.bags:
        try:
            bag = track_bag(path, config, keep_outputs=True)
        except TrackerError as err:
            sys.stderr.write(f'bottle_temporal: {err}\n')
            return 2
        if not bag.ground_truth or bag.rig is None:
            sys.stderr.write(f'bottle_temporal: {path}: no /sim/ground_truth or no tracked '
                             'pair\n')
            return 2
        names = _elongated(bag)
        print(f'{path}: {len(bag.outputs)} pairs, elongated objects {sorted(names)}')
        for label, method in methods.items():
            print(_row(label, bag if method is None else filtered(bag, names, method), names,
                       config), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
