"""Offline selection from rosbag2 folders: the same core as the pool and selector nodes.

A bag with ``/tracker/objects`` is used as it is; a bag with stereo images only is tracked first
with ts_tracker's offline core (``ts_tracker.offline.track_bag``, the tracker node's code).
``/sim/ground_truth`` is never read here. The messages ``/tracker/objects``,
``/attention/salient_object`` and ``/demonstration/index`` are fed in log-time order into the
same :class:`~ts_pool.demonstration.Segmenter` the pool node uses; the open demonstration is
closed at the end of each bag. With several bags, demonstrations are renumbered 0, 1, ... in bag
order if their indices would clash.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from ts_pool.demonstration import RawDemonstration, Segmenter
from ts_pool.errors import PoolError
from ts_pool.pool import PoolConfig, TaskSpacePool, build_pool
from ts_rosbag import BagError, open_bag

from .criteria import Criterion
from .errors import InputError
from .selection import SelectionConfig, SelectionResult, select

OBJECTS = '/tracker/objects'
SALIENT = '/attention/salient_object'
INDEX = '/demonstration/index'
IMAGE_TOPICS = ('/stereo/left/image_raw', '/stereo/left/image_raw/compressed')


def _segment_messages(messages: Any) -> list[RawDemonstration]:
    from ts_pool.conversions import tracker_objects

    seg = Segmenter()
    demos: list[RawDemonstration] = []
    for topic, _t_ns, msg in messages:
        if topic == INDEX:
            closed = seg.index(int(msg.data))
            if closed is not None:
                demos.append(closed)
        elif topic == SALIENT:
            seg.salient(msg.data)
        elif topic == OBJECTS:
            stamp, observations = tracker_objects(msg)
            seg.observe(stamp, observations)
    last = seg.finish()
    if last is not None:
        demos.append(last)
    return demos


def read_bag_demonstrations(path: str | Path,
                            progress: Callable[[str], None] | None = None,
                            ) -> list[RawDemonstration]:
    """Raw demonstrations of one bag (tracking its images first if it has no tracks)."""
    path = Path(path)
    try:
        with open_bag(path) as bag:
            topics = set(bag.topics)
            if INDEX not in topics:
                raise InputError(f'bag {path} has no {INDEX} topic: cannot segment demonstrations')
            if OBJECTS in topics and bag.topics[OBJECTS].count > 0:
                wanted = [t for t in (OBJECTS, SALIENT, INDEX) if t in topics]
                demos = _segment_messages(bag.messages(wanted))
            elif any(t in topics for t in IMAGE_TOPICS):
                demos = None
            else:
                raise InputError(
                    f'bag {path} holds no {OBJECTS} messages and no stereo images '
                    f'(topics: {sorted(topics) or "none"})')
    except BagError as err:
        raise InputError(str(err)) from None
    if demos is None:
        demos = _track_and_segment(path, progress)
    if not demos:
        raise InputError(f'bag {path} holds no demonstration ({INDEX} never >= 0 with objects)')
    return demos


def _track_and_segment(path: Path, progress: Callable[[str], None] | None,
                       ) -> list[RawDemonstration]:
    try:
        from ts_tracker.offline import track_bag
    except ImportError as err:
        raise InputError(
            f'bag {path} has only images and the tracker core cannot be loaded: {err}') from None
    if progress:
        progress(f'tracking the stereo images of {path}')
    try:
        tracked = track_bag(path)
    except Exception as err:  # the tracker's own errors carry their message
        raise InputError(f'tracking {path} failed: {err}') from None
    return segment_tracked(tracked)


def segment_tracked(tracked: Any) -> list[RawDemonstration]:
    """Demonstrations from a ``ts_tracker.offline.TrackedBag``: its frames, salient decisions
    and segments merged in time order (at equal times: index, then salient, then frames) into
    the same Segmenter."""
    events: list[tuple[float, int, Any]] = []
    for seg in tracked.segments:
        events.append((seg.start_s, 0, seg.index))
        events.append((seg.end_s, 0, -1))
    for stamp, name in tracked.salient:
        events.append((stamp, 1, name or ''))
    for stamp, observations in tracked.frames:
        events.append((stamp, 2, observations))
    events.sort(key=lambda e: (e[0], e[1]))
    seg_ = Segmenter()
    demos: list[RawDemonstration] = []
    for stamp, kind, value in events:
        if kind == 0:
            closed = seg_.index(int(value))
            if closed is not None:
                demos.append(closed)
        elif kind == 1:
            seg_.salient(str(value))
        else:
            seg_.observe(stamp, value)
    last = seg_.finish()
    if last is not None:
        demos.append(last)
    return demos


def demonstrations_from_bags(paths: Sequence[str | Path],
                             progress: Callable[[str], None] | None = None,
                             ) -> list[RawDemonstration]:
    """Raw demonstrations of all bags (renumbered if indices clash)."""
    if not paths:
        raise InputError('no bag given')
    per_bag = [read_bag_demonstrations(p, progress) for p in paths]
    demos = [d for bag in per_bag for d in bag]
    if len({d.index for d in demos}) != len(demos):
        for k, d in enumerate(demos):
            d.index = k
    return demos


def select_from_bags(
    paths: Sequence[str | Path],
    pool_config: PoolConfig | None = None,
    selection_config: SelectionConfig | None = None,
    criteria: Sequence[Criterion] | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[TaskSpacePool, SelectionResult]:
    """Build the pool from ``paths`` and run the selector; InputError on unusable input."""
    demos = demonstrations_from_bags(paths, progress)
    try:
        pool = build_pool(demos, pool_config)
    except PoolError as err:
        raise InputError(str(err)) from None
    return pool, select(pool, criteria, selection_config)
