"""Which object is salient at each demonstration's start when the tracker skips image pairs.

    .venv/bin/python bench/saliency_skipped_frames.py bags/leapfrog [--skip 0.3] [--seeds 12]
        [--params src/ts_tracker/config/objects/leapfrog.yaml]

A live ``tracker`` that falls behind the images skips pairs (from about 5x replay on this
machine, docs/robustness.md). This tracks the bag with ``track_bag`` (the node's pipeline)
with each stereo pair skipped at random with probability ``--skip`` (one run per seed), and
prints per run the salient object when each demonstration starts
(``TrackedBag.salient_per_segment``), the one the pool gives that demonstration, against the
run without skipping (first line).
Measures and prints; asserts nothing.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.offline import track_bag
from ts_tracker.pipeline import PipelineConfig, TrackingPipeline


def salient_at_starts(bag: Path, config: PipelineConfig | None, skipped: set[int],
                      seen: set[int] | None = None) -> dict[int, str | None]:
    """The salient object at each demonstration's start with the views of the stamps
    ``skipped`` (ns) left out; the stamps of the views offered are added to ``seen``."""
    add_image = TrackingPipeline.add_image

    def skipping(self, side, stamp_ns, image):
        if seen is not None:
            seen.add(stamp_ns)
        return [] if stamp_ns in skipped else add_image(self, side, stamp_ns, image)

    TrackingPipeline.add_image = skipping
    try:
        return track_bag(bag, config).salient_per_segment()
    finally:
        TrackingPipeline.add_image = add_image


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bag', type=Path)
    parser.add_argument('--skip', type=float, default=0.3, help='probability a pair is skipped')
    parser.add_argument('--seeds', type=int, default=12)
    parser.add_argument('--params', type=Path, default=None, help='tracker parameter file')
    args = parser.parse_args()
    config = (pipeline_config_from_parameters(load_parameters(args.params)) if args.params
              else None)
    seen: set[int] = set()
    reference = salient_at_starts(args.bag, config, set(), seen)
    stamps = sorted(seen)
    print(f'{args.bag}: {len(stamps)} stereo pairs; none skipped: {reference}')
    wrong = 0
    for seed in range(args.seeds):
        rng = np.random.default_rng(seed)
        skipped = {s for s in stamps if rng.random() < args.skip}
        starts = salient_at_starts(args.bag, config, skipped)
        differ = [i for i in reference if starts.get(i) != reference[i]]
        wrong += len(differ)
        print(f'seed {seed}: {len(skipped)} pairs skipped, {starts}'
              + (f'  <- differs in {differ}' if differ else ''))
    print(f'{wrong} of {args.seeds * len(reference)} demonstrations started with another '
          f'salient object than without skipping ({args.skip:.0%} of the pairs skipped)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
