"""Cost of the bottle's end cues per refined frame, with and without the tips (measures and
prints; never asserts a time).

    .venv/bin/python bench/bench_bottle_ends.py [BAG] [--params FILE] [--rounds 3]

Tracks BAG (default ``bags/pour``) with the object file (default
``src/ts_tracker/config/objects/pour.yaml``) once, keeping the inputs of every
``BottleEnds.refine`` call (the tipped bottle's frames), then times those calls on one core with
two ``BottleEnds`` that differ only in ``tip_px`` (the file's value, and 0: no tips), in
alternating rounds over all calls (the machine's speed changes within seconds). Prints the CPU
medians and their ratio. Then the same for every ``BottleEnds.refine_with_tips`` call (the
bottle away from the epipolar plane: standing, held, tilting), whose alternative is no call.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import cv2
import numpy as np

from ts_tracker import bottle_ends
from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.offline import track_bag


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bag', type=Path, nargs='?', default=Path('bags/pour'))
    parser.add_argument('--params', type=Path,
                        default=Path('src/ts_tracker/config/objects/pour.yaml'))
    parser.add_argument('--rounds', type=int, default=3)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    config = pipeline_config_from_parameters(load_parameters(args.params))
    calls, owners, tilted = [], [], []
    refine = bottle_ends.BottleEnds.refine
    refine_with_tips = bottle_ends.BottleEnds.refine_with_tips

    def recording(self, left, right, upwards, centre):
        calls.append((left, right, upwards.copy(), centre.copy()))
        owners.append(self)
        return refine(self, left, right, upwards, centre)

    def recording_tilted(self, left, right, upwards, centre, elevation_std):
        tilted.append((self, (left, right, upwards.copy(), centre.copy(), elevation_std)))
        return refine_with_tips(self, left, right, upwards, centre, elevation_std)

    bottle_ends.BottleEnds.refine = recording
    bottle_ends.BottleEnds.refine_with_tips = recording_tilted
    try:
        frames = len(track_bag(args.bag, config).frames)
    finally:
        bottle_ends.BottleEnds.refine = refine
        bottle_ends.BottleEnds.refine_with_tips = refine_with_tips
    if tilted:
        times_tilted: list[float] = []
        for _ in range(args.rounds):
            for ends, call in tilted:
                start = time.thread_time()
                ends.refine_with_tips(*call)
                times_tilted.append(time.thread_time() - start)
        print(f'refine_with_tips: {len(tilted)} calls in {frames} stereo pairs x {args.rounds} '
              f'rounds, CPU median {1e3 * float(np.median(times_tilted)):.2f} ms')
    if not calls:
        print(f'{args.bag}: no refined frame (no bottle near the epipolar plane)')
        return 1
    ends = owners[0]
    variants = {
        'with tips': ends,
        'without': bottle_ends.BottleEnds(ends.model, ends.rig, cap_face=ends.cap_face,
                                          cap_min_contrast=ends.cap_min_contrast, tip_px=0.0),
    }
    times: dict[str, list[float]] = {name: [] for name in variants}
    for r in range(args.rounds):
        order = list(variants) if r % 2 == 0 else list(reversed(variants))
        for name in order:
            for call in calls:
                start = time.thread_time()
                variants[name].refine(*call)
                times[name].append(time.thread_time() - start)
    medians = {name: 1e3 * float(np.median(t)) for name, t in times.items()}
    for name, median in medians.items():
        print(f'{name}: {len(calls)} refine calls x {args.rounds} rounds, CPU median '
              f'{median:.2f} ms')
    print(f'ratio {medians["with tips"] / medians["without"]:.2f}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
