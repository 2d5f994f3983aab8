"""``ts_select BAG... [--json] [--plot FILE.png]``: the task space selector offline.

Prints a ranked table (task space, every criterion's score, combined score, selected or not,
conflict group, reason); ``--json`` prints the machine-readable result of docs/selector.md
instead; ``--plot`` draws the Fig. 3-style comparison. Bad input: one line on stderr, exit 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

from ts_pool.errors import PoolError
from ts_pool.pool import PoolConfig
from ts_pool.resampling import ResampleConfig

from .criteria import VarianceConfig
from .errors import SelectorError
from .offline import select_from_bags
from .selection import SelectionConfig, SelectionResult


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog='ts_select', description=__doc__.splitlines()[0])
    p.add_argument('bags', nargs='+', metavar='BAG', help='rosbag2 folder(s)')
    p.add_argument('--json', action='store_true', help='print the JSON result')
    p.add_argument('--plot', metavar='FILE.png', help='write a Fig. 3-style comparison')
    p.add_argument('--dt', type=float, default=0.05, help='pool grid step (s)')
    p.add_argument('--max-gap', type=float, default=1.0, help='longest interpolated gap (s)')
    p.add_argument('--min-score', type=float, default=0.6, help='lowest selectable score')
    p.add_argument('--relative-threshold', type=float, default=0.6,
                   help='lowest selectable score as a fraction of the best')
    p.add_argument('--conflicts', choices=('jacobian', 'predefined'), default='jacobian',
                   help='conflict test')
    p.add_argument('--blending', choices=('eq7', 'eq8'), default='eq8',
                   help='Task Blending Matrix by eq. 7 (variance) or eq. 8 (all criteria)')
    p.add_argument('--objects', default='',
                   help='comma-separated object names to use (default: every object seen)')
    p.add_argument('--orientation-length', type=float, default=0.1,
                   help='metres per radian when comparing orientations with positions')
    return p


def format_table(result: SelectionResult) -> str:
    crit = result.criteria
    head = ['rank', 'task space', *crit, 'score', 'selected', 'conflict group', 'reason']
    rows = []
    for s in result.spaces:
        def f(v: float) -> str:
            return f'{v:.3f}' if math.isfinite(v) else '-'
        rows.append([str(s.rank), s.name, *(f(s.scores[c]) for c in crit), f(s.score),
                     'yes' if s.selected else 'no', s.conflict_group, s.reason])
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(len(head))]
    lines = ['  '.join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip()
             for r in [head, *rows]]
    lines.insert(1, '  '.join('-' * w for w in widths))
    lines.append(f'selected: {", ".join(result.selected) or "none"}')
    return '\n'.join(lines)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        objects = tuple(o.strip() for o in args.objects.split(',') if o.strip())
        pool_config = PoolConfig(resample=ResampleConfig(dt=args.dt, max_gap_s=args.max_gap),
                                 objects=objects)
        config = SelectionConfig(
            min_score=args.min_score, relative_threshold=args.relative_threshold,
            conflict_method=args.conflicts, blending=args.blending,
            variance=VarianceConfig(orientation_length_m=args.orientation_length))
        pool, result = select_from_bags(
            args.bags, pool_config, config,
            progress=lambda m: print(m, file=sys.stderr))
        if args.plot:
            from .plotting import plot_comparison

            plot_comparison(pool, result, args.plot)
    except (SelectorError, PoolError, OSError) as err:
        print(f'ts_select: {err}', file=sys.stderr)
        return 2
    if args.json:
        out = result.to_json()
        out['bags'] = [str(b) for b in args.bags]
        out['rejected'] = [{'index': i, 'reason': r} for i, r in pool.rejected]
        print(json.dumps(out, indent=1))
    else:
        for index, reason in pool.rejected:
            print(f'demonstration {index} rejected: {reason}')
        print(format_table(result))
    return 0


if __name__ == '__main__':
    sys.exit(main())
