"""Check that two versions of ts_tracker publish the same poses on the bundled bags.

    .venv/bin/python bench/tracker_equivalence.py --save OUT.npz [--bags leapfrog basket pour]
    .venv/bin/python bench/tracker_equivalence.py --compare BEFORE.npz AFTER.npz

``--save`` runs ``track_bag`` (``ts_tracker.offline``, the pipeline of ``ts_track`` and the
``tracker`` node) on ``bags/<scene>`` with ``--params src/ts_tracker/config/objects/<scene>.yaml``
and with the built-in defaults, with whichever ts_tracker is first on the path (put an older
checkout first with ``PYTHONPATH=/tmp/trk_old/src/ts_tracker``), and saves every published
position, axis and quaternion. ``--compare`` prints, per bag and object, the number of frames
and the largest absolute differences of position (m) and axis (rad, angle between the axes);
the exit code is 1 when the tracked frames differ or a difference exceeds ``--tolerance``
(1e-6 m and rad), i.e. anything beyond floating-point reordering.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def save(path: Path, scenes: list[str]) -> None:
    import ts_tracker
    from ts_tracker.config import load_parameters, pipeline_config_from_parameters
    from ts_tracker.offline import track_bag

    arrays: dict[str, np.ndarray] = {}
    for scene in scenes:
        params = ROOT / 'src/ts_tracker/config/objects' / f'{scene}.yaml'
        for label, flat in (('object file', load_parameters(params)), ('defaults', {})):
            config = pipeline_config_from_parameters(flat)
            started = time.perf_counter()
            result = track_bag(ROOT / 'bags' / scene, config, keep_outputs=True)
            names = sorted({n for out in result.outputs for n in out.frame.objects})
            for name in names:
                rows = [(out.frame.stamp, *pose.position, *pose.axis, *pose.quaternion,
                         float(pose.axis_measured))
                        for out in result.outputs if (pose := out.frame.objects.get(name))]
                key = f'{scene}/{name}' if flat else f'{scene} (defaults)/{name}'
                arrays[key] = np.array(rows, float)
            print(f'{scene}, {label}: {len(result.outputs)} pairs, objects {names}, '
                  f'{time.perf_counter() - started:.1f} s')
    np.savez(path, **arrays)
    print(f'wrote {path} (ts_tracker from {Path(ts_tracker.__file__).parent})')


def compare(before_path: Path, after_path: Path, tolerance: float) -> int:
    before, after = np.load(before_path), np.load(after_path)
    ok = set(before.files) == set(after.files)
    if not ok:
        print(f'different objects: {sorted(before.files)} vs {sorted(after.files)}')
    worst_position, worst_axis = 0.0, 0.0
    for key in sorted(set(before.files) & set(after.files)):
        a, b = before[key], after[key]
        if a.shape != b.shape or not np.array_equal(a[:, 0], b[:, 0]) \
                or not np.array_equal(a[:, 11], b[:, 11]):
            print(f'{key}: tracked frames differ ({len(a)} vs {len(b)} frames)')
            ok = False
            continue
        position = float(np.abs(a[:, 1:4] - b[:, 1:4]).max())
        # angle between the axes, exact also for nearly equal ones (arccos is not)
        sine = np.linalg.norm(np.cross(a[:, 4:7], b[:, 4:7]), axis=1)
        axis = float(np.arctan2(sine, np.einsum('ij,ij->i', a[:, 4:7], b[:, 4:7])).max())
        quaternion = float(np.abs(a[:, 7:11] - b[:, 7:11]).max())
        worst_position, worst_axis = max(worst_position, position), max(worst_axis, axis)
        print(f'{key}: {len(a)} frames, max |position difference| {position:.2e} m, '
              f'max axis angle {axis:.2e} rad, max |quaternion difference| {quaternion:.2e}')
        ok &= position <= tolerance and axis <= tolerance and math.isfinite(position)
    print(f'{"same" if ok else "DIFFERENT"}: worst position {worst_position:.2e} m, worst axis '
          f'{worst_axis:.2e} rad (tolerance {tolerance:g})')
    return 0 if ok else 1


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--save', type=Path, help='track the bags and save the poses here')
    parser.add_argument('--bags', nargs='+', default=['leapfrog', 'basket', 'pour'])
    parser.add_argument('--compare', nargs=2, type=Path, metavar=('BEFORE', 'AFTER'))
    parser.add_argument('--tolerance', type=float, default=1e-6)
    args = parser.parse_args()
    if args.save is None and args.compare is None:
        sys.stderr.write('tracker_equivalence: give --save OUT.npz or --compare BEFORE AFTER\n')
        return 2
    if args.save is not None:
        save(args.save, args.bags)
    if args.compare is not None:
        return compare(*args.compare, args.tolerance)
    return 0


if __name__ == '__main__':
    sys.exit(main())
