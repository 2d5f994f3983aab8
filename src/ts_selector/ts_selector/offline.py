"""Offline selection from rosbag2 folders: the same core as the pool and selector nodes.

A bag with ``/tracker/objects`` is used as it is; a bag with stereo images only is tracked first
with ts_tracker's offline core (``ts_tracker.offline.track_bag``, the tracker node's code). A
mocap bag (``/mocap/markers`` and ``/demonstration/index``, no tracks, no images) goes through the
human model (``ts_human_model.offline.kinetic_inputs_from_bag``, the human_model node's
pipeline): its hands become the pool objects ``left_hand``/``right_hand`` (no salient object) and
its per-demonstration arm cost traces feed the kinetic criterion, which :func:`select_from_bags`
adds to the default criteria when any bag had markers.
``/sim/ground_truth`` is never read here. The messages ``/tracker/objects``,
``/attention/salient_object`` and ``/demonstration/boundary`` (or, in a bag without it,
``/demonstration/index`` at its log time) are fed in log-time order into the same
:class:`~ts_pool.demonstration.Segmenter` the pool node uses, which cuts by the frames' stamps;
the open demonstration is closed at the end of each bag. With several bags, demonstrations are
renumbered 0, 1, ... in bag order if their indices would clash.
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
from .selection import default_criteria as selection_default_criteria

OBJECTS = '/tracker/objects'
SALIENT = '/attention/salient_object'
INDEX = '/demonstration/index'
BOUNDARY = '/demonstration/boundary'
MARKERS = '/mocap/markers'
IMAGE_TOPICS = ('/stereo/left/image_raw', '/stereo/left/image_raw/compressed')


def _segment_messages(messages: Any, stamped: bool) -> list[RawDemonstration]:
    """``stamped``: the bag has ``/demonstration/boundary`` (used, the index ignored);
    otherwise each ``/demonstration/index`` message is a boundary at its log time."""
    from ts_pool.conversions import boundary_from_message, log_time_seconds, tracker_objects

    seg = Segmenter()
    demos: list[RawDemonstration] = []
    for topic, t_ns, msg in messages:
        if topic == BOUNDARY:
            demos += seg.boundary(*boundary_from_message(msg))
        elif topic == INDEX and not stamped:
            demos += seg.boundary(log_time_seconds(t_ns), int(msg.data))
        elif topic == SALIENT:
            seg.salient(msg.data)
        elif topic == OBJECTS:
            stamp, observations = tracker_objects(msg)
            demos += seg.observe(stamp, observations, topic)
    return demos + seg.finish()


def read_bag_demonstrations(path: str | Path,
                            progress: Callable[[str], None] | None = None,
                            ) -> list[RawDemonstration]:
    """Raw demonstrations of one bag (tracking its images or running the human model on its
    markers first if it has no tracks)."""
    return read_bag_inputs(path, progress)[0]


def read_bag_inputs(path: str | Path, progress: Callable[[str], None] | None = None,
                    ) -> tuple[list[RawDemonstration], dict[int, Any] | None]:
    """Raw demonstrations of one bag and, for a mocap bag, the arm cost traces per
    demonstration index (``ts_human_model.kinetic_criterion.ArmCostTrace``; None otherwise)."""
    path = Path(path)
    source = 'tracks'
    try:
        with open_bag(path) as bag:
            topics = set(bag.topics)
            if INDEX not in topics and BOUNDARY not in topics:
                raise InputError(f'bag {path} has no {INDEX} (or {BOUNDARY}) topic: cannot '
                                 'segment demonstrations')
            if OBJECTS in topics and bag.topics[OBJECTS].count > 0:
                wanted = [t for t in (OBJECTS, SALIENT, INDEX, BOUNDARY) if t in topics]
                demos = _segment_messages(bag.messages(wanted), BOUNDARY in topics)
            elif any(t in topics for t in IMAGE_TOPICS):
                source = 'images'
            elif MARKERS in topics and bag.topics[MARKERS].count > 0:
                source = 'markers'
            else:
                raise InputError(
                    f'bag {path} holds no {OBJECTS} messages, no stereo images and no {MARKERS} '
                    f'(topics: {sorted(topics) or "none"})')
    except BagError as err:
        raise InputError(str(err)) from None
    traces = None
    if source == 'images':
        demos = _track_and_segment(path, progress)
    elif source == 'markers':
        demos, traces = _mocap_demonstrations(path, progress)
    if not demos:
        raise InputError(f'bag {path} holds no demonstration ({INDEX} never >= 0 with objects)')
    return demos, traces


def _mocap_demonstrations(path: Path, progress: Callable[[str], None] | None,
                          ) -> tuple[list[RawDemonstration], dict[int, Any]]:
    try:
        from ts_human_model.errors import HumanModelError
        from ts_human_model.offline import kinetic_inputs_from_bag
    except ImportError as err:
        raise InputError(
            f'bag {path} has only mocap markers and the human model cannot be loaded: {err}'
        ) from None
    if progress:
        progress(f'running the human model on the markers of {path}')
    try:
        inputs = kinetic_inputs_from_bag(path)
    except HumanModelError as err:
        raise InputError(f'human model on {path} failed: {err}') from None
    demos = [RawDemonstration(index=k, times=inputs.times[k], positions=inputs.positions[k],
                              orientations=inputs.orientations[k], salient=None)
             for k in sorted(inputs.times)]
    return demos, dict(inputs.traces)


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
    return segment_tracked(tracked, _bag_boundaries(path))


def _bag_boundaries(path: Path) -> list[tuple[float, int]] | None:
    """The bag's ``/demonstration/boundary`` messages as (stamp_s, index), None if it has none."""
    from ts_pool.conversions import boundary_from_message
    from ts_pool.errors import PoolMessageError

    try:
        with open_bag(path) as bag:
            if BOUNDARY not in bag.topics:
                return None
            return [boundary_from_message(msg) for _, _, msg in bag.messages([BOUNDARY])]
    except (BagError, PoolMessageError) as err:
        raise InputError(f'bag {path}: {err}') from None


def segment_tracked(tracked: Any, boundaries: list[tuple[float, int]] | None = None,
                    ) -> list[RawDemonstration]:
    """Demonstrations from a ``ts_tracker.offline.TrackedBag``: its frames and salient decisions
    merged in time order (at equal times: boundaries, then salient, then frames) into the same
    Segmenter, cut by ``boundaries`` ((stamp_s, index), from ``/demonstration/boundary``) or, if
    None, by the tracked bag's index segments."""
    events: list[tuple[float, int, Any]] = []
    if boundaries is None:
        for seg in tracked.segments:
            events.append((seg.start_s, 0, seg.index))
            events.append((seg.end_s, 0, -1))
    else:
        events += [(stamp, 0, index) for stamp, index in boundaries]
    for stamp, name in tracked.salient:
        events.append((stamp, 1, name or ''))
    for stamp, observations in tracked.frames:
        events.append((stamp, 2, observations))
    events.sort(key=lambda e: (e[0], e[1]))
    seg_ = Segmenter()
    demos: list[RawDemonstration] = []
    for stamp, kind, value in events:
        if kind == 0:
            demos += seg_.boundary(stamp, int(value))
        elif kind == 1:
            seg_.salient(str(value))
        else:
            demos += seg_.observe(stamp, value, OBJECTS)
    return demos + seg_.finish()


def demonstrations_from_bags(paths: Sequence[str | Path],
                             progress: Callable[[str], None] | None = None,
                             ) -> list[RawDemonstration]:
    """Raw demonstrations of all bags (renumbered if indices clash)."""
    return inputs_from_bags(paths, progress)[0]


def inputs_from_bags(paths: Sequence[str | Path],
                     progress: Callable[[str], None] | None = None,
                     ) -> tuple[list[RawDemonstration], dict[int, Any]]:
    """Raw demonstrations of all bags (renumbered 0, 1, ... if indices clash) and the arm cost
    traces of the mocap bags' demonstrations under the same (renumbered) indices."""
    if not paths:
        raise InputError('no bag given')
    per_bag = [read_bag_inputs(p, progress) for p in paths]
    demos: list[RawDemonstration] = []
    traces: list[Any] = []
    for bag_demos, bag_traces in per_bag:
        for d in bag_demos:
            demos.append(d)
            traces.append(None if bag_traces is None else bag_traces.get(d.index))
    if len({d.index for d in demos}) != len(demos):
        for k, d in enumerate(demos):
            d.index = k
    return demos, {d.index: t for d, t in zip(demos, traces, strict=True) if t is not None}


def select_from_bags(
    paths: Sequence[str | Path],
    pool_config: PoolConfig | None = None,
    selection_config: SelectionConfig | None = None,
    criteria: Sequence[Criterion] | None = None,
    progress: Callable[[str], None] | None = None,
) -> tuple[TaskSpacePool, SelectionResult]:
    """Build the pool from ``paths`` and run the selector; InputError on unusable input.

    Without explicit ``criteria``: the default criteria, plus the kinetic criterion
    (``ts_human_model.kinetic_criterion.KineticCriterion``) when any bag had mocap markers."""
    demos, traces = inputs_from_bags(paths, progress)
    try:
        pool = build_pool(demos, pool_config)
    except PoolError as err:
        raise InputError(str(err)) from None
    if criteria is None:
        criteria = default_criteria(traces)
    return pool, select(pool, criteria, selection_config)


def default_criteria(traces: dict[int, Any] | None = None) -> list[Criterion]:
    """The selector's default criteria, plus the kinetic criterion over ``traces`` (arm cost
    traces per demonstration index) if there are any: what ``ts_select`` uses."""
    return [*selection_default_criteria(), *kinetic_criteria(traces)]


def kinetic_criteria(traces: dict[int, Any] | None) -> list[Criterion]:
    """``[KineticCriterion(traces)]`` (ts_human_model) if there are traces, else ``[]``; the
    selector node adds the same to its criteria."""
    if not traces:
        return []
    from ts_human_model.kinetic_criterion import KineticCriterion

    return [KineticCriterion(traces)]
