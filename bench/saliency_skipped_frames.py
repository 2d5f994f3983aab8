"""Which object is salient at each demonstration's start when the tracker skips image pairs.

    .venv/bin/python bench/saliency_skipped_frames.py bags/leapfrog [--skip 0.3] [--seeds 12]
        [--params src/ts_tracker/config/objects/leapfrog.yaml]

A live ``tracker`` that falls behind the images skips pairs (from about 5x replay on this
machine, docs/robustness.md). This replays the bag's images, camera info, head states and
``/demonstration/index`` through the offline pipeline (``TrackingPipeline``, the node's core)
with each stereo pair skipped at random with probability ``--skip`` (one run per seed), and
prints per run the salient object when each demonstration starts, which is the one the pool
gives that demonstration. The scenario's teacher shakes the object it moves next, so the right
answer is the bag's own salient object per demonstration without skipping (run 'none' first).
Measures and prints; asserts nothing.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from ts_rosbag import open_bag
from ts_tracker import conversions as conv
from ts_tracker.config import load_parameters, pipeline_config_from_parameters
from ts_tracker.errors import TrackerError
from ts_tracker.offline import HEAD_TOPIC, IMAGE_TOPICS, INDEX_TOPIC, INFO_TOPICS, _stamp_ns
from ts_tracker.pipeline import PipelineConfig, TrackingPipeline


def salient_at_starts(messages: list, image_side: dict[str, str], skipped: set[int],
                      config: PipelineConfig | None) -> dict[int, str | None]:
    """The salient object when each demonstration index was first announced, with the stereo
    pairs of the stamps ``skipped`` (ns) left out (``image_side``: image topic -> view)."""
    info_side = {t: s for s, t in INFO_TOPICS.items()}
    pipeline = TrackingPipeline(config)
    salient: str | None = None
    starts: dict[int, str | None] = {}
    for topic, t_ns, msg in messages:
        try:
            if topic in image_side:
                stamp = _stamp_ns(msg, t_ns)
                if stamp in skipped:
                    continue
                image = (conv.compressed_to_bgr(msg) if topic.endswith('compressed')
                         else conv.image_to_bgr(msg))
                outputs = pipeline.add_image(image_side[topic], stamp, image)
            elif topic in info_side:
                pipeline.set_camera(info_side[topic], conv.camera_info_to_camera(msg))
                outputs = []
            elif topic == HEAD_TOPIC:
                stamp_s, pan, tilt = conv.joint_state_to_head(msg)
                outputs = pipeline.add_head_state(stamp_s if stamp_s > 0 else t_ns * 1e-9,
                                                  pan, tilt)
            else:
                if int(msg.data) >= 0:
                    starts.setdefault(int(msg.data), salient)
                outputs = []
        except TrackerError:
            continue
        for out in outputs:
            salient = out.saliency.salient
    return starts


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bag', type=Path)
    parser.add_argument('--skip', type=float, default=0.3, help='probability a pair is skipped')
    parser.add_argument('--seeds', type=int, default=12)
    parser.add_argument('--params', type=Path, default=None, help='tracker parameter file')
    args = parser.parse_args()
    config = (pipeline_config_from_parameters(load_parameters(args.params)) if args.params
              else None)
    with open_bag(args.bag) as bag:
        present = {name for name, info in bag.topics.items() if info.count > 0}
        # raw images where the bag has them, else compressed (as track_bag)
        image_side = {raw if raw in present else compressed: side
                      for side, (raw, compressed) in IMAGE_TOPICS.items()}
        wanted = [*image_side, *INFO_TOPICS.values(), HEAD_TOPIC, INDEX_TOPIC]
        messages = list(bag.messages([t for t in wanted if t in present]))
    stamps = sorted({_stamp_ns(m, t) for topic, t, m in messages if topic in image_side})
    reference = salient_at_starts(messages, image_side, set(), config)
    print(f'{args.bag}: {len(stamps)} stereo pairs; none skipped: {reference}')
    wrong = 0
    for seed in range(args.seeds):
        rng = np.random.default_rng(seed)
        skipped = {s for s in stamps if rng.random() < args.skip}
        starts = salient_at_starts(messages, image_side, skipped, config)
        differ = [i for i in reference if starts.get(i) != reference[i]]
        wrong += len(differ)
        print(f'seed {seed}: {len(skipped)} pairs skipped, {starts}'
              + (f'  <- differs in {differ}' if differ else ''))
    print(f'{wrong} of {args.seeds * len(reference)} demonstrations started with another '
          f'salient object than without skipping ({args.skip:.0%} of the pairs skipped)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
