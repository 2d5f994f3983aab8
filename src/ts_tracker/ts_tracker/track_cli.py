"""``ts_track``: track the objects of stereo image bags offline (same pipeline as ``tracker``).

    ts_track BAG [BAG ...] [--params config/tracker.yaml] [--evaluate] [--csv OUT.csv]

Prints per bag the tracked pairs, the salient object of each demonstration and what was
dropped; ``--evaluate`` compares with ``/sim/ground_truth`` (position RMSE for objects 0.8-1.5 m
away, also while the head moves, axis error of elongated objects, detection rate of unoccluded
objects, time from the start of shaking until the shaken object is salient). ``--csv`` writes
one row per tracked object and pair.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.errors import TrackerError
from ts_tracker.evaluation import evaluate, format_report
from ts_tracker.offline import track_bag


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit code 2
        sys.stderr.write(f'ts_track: {message}\n')
        raise SystemExit(2)


def main(argv: list[str] | None = None) -> int:
    parser = _Parser(prog='ts_track', description=__doc__.splitlines()[0])
    parser.add_argument('bags', nargs='+', type=Path, help='rosbag2 folders with stereo images')
    parser.add_argument('--params', type=Path, default=None,
                        help='ROS parameter YAML with a tracker: section (default: built-in)')
    parser.add_argument('--evaluate', action='store_true',
                        help='compare with /sim/ground_truth')
    parser.add_argument('--csv', type=Path, default=None, help='write the tracks as CSV')
    args = parser.parse_args(argv)
    try:
        flat = load_parameters(args.params) if args.params else {}
        config = pipeline_config_from_parameters(flat)
    except TrackerError as err:
        parser.error(str(err))
    rows = []
    for path in args.bags:
        started = time.perf_counter()
        try:
            result = track_bag(path, config, keep_outputs=args.evaluate)
        except TrackerError as err:
            parser.error(str(err))
        seconds = time.perf_counter() - started
        print(f'{path}: {len(result.frames)} stereo pairs tracked in {seconds:.1f} s; '
              f'demonstrations {[s.index for s in result.segments]}; salient per demonstration '
              f'{result.salient_per_segment()}')
        for reason, count in sorted(result.dropped.items()):
            print(f'  dropped {count}: {reason}')
        if args.evaluate:
            if not result.ground_truth:
                parser.error(f'{path} has no /sim/ground_truth to evaluate against')
            if result.rig is None:
                parser.error(f'{path}: no stereo pair was tracked')
            print(format_report(str(path), evaluate(result, result.rig,
                                                    config.tracker.geometry)))
        for stamp, observations in result.frames:
            for name, (p, q) in sorted(observations.items()):
                rows.append([path.name, f'{stamp:.6f}', name, *(f'{v:.6f}' for v in (*p, *q))])
    if args.csv:
        with args.csv.open('w', newline='') as f:
            writer = csv.writer(f)
            writer.writerow(['bag', 'stamp', 'object', 'x', 'y', 'z', 'qx', 'qy', 'qz', 'qw'])
            writer.writerows(rows)
        print(f'wrote {len(rows)} rows to {args.csv}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
