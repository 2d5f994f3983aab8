"""``ts_reproduce BAG [BAG ...] [--placements N] [--json]``: learn from the bag's demonstrations
in the selected task spaces, reproduce on the robot in N random new placements of the objects and
print the endpoint errors against the learned relation, for the selected task spaces and for the
absolute-position baseline."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

from ts_reproduction.errors import ReproductionError
from ts_reproduction.robot import robot_config


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog='ts_reproduce', description=__doc__)
    p.add_argument('bags', nargs='+', metavar='BAG', help='rosbag2 folder(s) with demonstrations')
    p.add_argument('--placements', type=int, default=50,
                   help='number of random new object placements (default 50)')
    p.add_argument('--radius', type=float, default=0.1,
                   help='objects move by up to this distance on the table, m (default 0.1)')
    p.add_argument('--seed', type=int, default=0, help='random seed of the placements')
    p.add_argument('--urdf', default='', help='robot URDF (default: TALOS from '
                   'example-robot-data); its joints and hand frames must match the defaults '
                   'of RobotConfig')
    p.add_argument('--active-joints', nargs='*', default=[], metavar='JOINT',
                   help='joints the whole-body controller moves (for another URDF)')
    p.add_argument('--hands', nargs='*', default=[], metavar='NAME=FRAME',
                   help='hand frames, e.g. left=l_hand right=r_hand (for another URDF)')
    p.add_argument('--json', action='store_true', help='print one JSON object')
    p.add_argument('--verbose', action='store_true', help='progress on stderr')
    return p


def _fail(message: str) -> int:
    print(f'ts_reproduce: {message}', file=sys.stderr)
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    if args.placements < 1:
        return _fail(f'--placements must be >= 1, got {args.placements}')
    if not (math.isfinite(args.radius) and args.radius >= 0.0):
        return _fail(f'--radius must be a finite distance >= 0, got {args.radius}')
    from ts_reproduction.offline import reproduce_from_bags
    from ts_rosbag import BagError
    from ts_selector.errors import SelectorError

    def progress(msg: str) -> None:
        if args.verbose:
            print(msg, file=sys.stderr)

    try:
        config = robot_config(args.urdf, args.active_joints, args.hands)
        study = reproduce_from_bags(args.bags, args.placements, args.seed, config,
                                    progress=progress)
    except (ReproductionError, BagError, SelectorError) as err:
        return _fail(str(err))
    report = study.to_json()
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    e, b = report['endpoint_error_m'], report['baseline_endpoint_error_m']
    print(f'selected: {", ".join(report["selected"])} (K={report["n_components"]})')
    print(f'robot: {report["robot"]} ({report["urdf"]})')
    print(f'placements: {report["placements"]}')
    print(f'endpoint error (selected task spaces): median {1000 * e["median"]:.2f} mm, '
          f'p95 {1000 * e["p95"]:.2f} mm, max {1000 * e["max"]:.2f} mm')
    print(f'endpoint error (baseline {", ".join(report["baseline_task_spaces"])}): median '
          f'{1000 * b["median"]:.1f} mm, p95 {1000 * b["p95"]:.1f} mm, '
          f'max {1000 * b["max"]:.1f} mm')
    print(f'joint limit violations: {report["joint_limit_violations"]}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
