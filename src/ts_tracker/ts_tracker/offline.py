"""Offline tracking of a bag of raw stereo images (the same pipeline as the ``tracker`` node).

``track_bag(path)`` reads a rosbag2 folder with ``ts_rosbag`` and returns the object tracks in
world, the salient object over time and the demonstration segments from
``/demonstration/index``. The selector's ``ts_select`` tracks image bags with it; ``ts_track``
is its command line.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ts_rosbag import BagError, open_bag
from ts_tracker import conversions as conv
from ts_tracker.camera_model import StereoRig
from ts_tracker.errors import BagInputError, TrackerError
from ts_tracker.pipeline import PipelineConfig, PipelineOutput, TrackingPipeline

_NUMBER = re.compile(r'-?\d+(\.\d+)?')

Observation = tuple[NDArray[np.float64], NDArray[np.float64]]

IMAGE_TOPICS = {
    'left': ('/stereo/left/image_raw', '/stereo/left/image_raw/compressed'),
    'right': ('/stereo/right/image_raw', '/stereo/right/image_raw/compressed'),
}
INFO_TOPICS = {'left': '/stereo/left/camera_info', 'right': '/stereo/right/camera_info'}
HEAD_TOPIC = '/head/joint_states'
INDEX_TOPIC = '/demonstration/index'
GROUND_TRUTH_TOPIC = '/sim/ground_truth'


@dataclass(frozen=True)
class DemonstrationSegment:
    """Demonstration ``index`` ran from ``start_s`` to ``end_s`` (bag time stamps, seconds)."""

    index: int
    start_s: float
    end_s: float


@dataclass
class TrackedBag:
    """Result of :func:`track_bag`.

    ``frames``: one (stamp_s, {name: (position (3,), quaternion xyzw (4,))}) per tracked pair;
    ``salient``: (stamp_s, salient object or None) per tracked pair; ``saliency``: per pair the
    saliency of every object; ``segments``: demonstrations from ``/demonstration/index``;
    ``ground_truth``: ``/sim/ground_truth`` frames if the bag has them (``ground_truth_scales``:
    their marker extents); ``dropped``: count per
    reason of inputs that could not be used (keyed by the first message of each kind: messages
    that differ only in their numbers, such as stamps, are one kind); ``outputs``: the full
    pipeline outputs.
    """

    frames: list[tuple[float, dict[str, Observation]]] = field(default_factory=list)
    salient: list[tuple[float, str | None]] = field(default_factory=list)
    saliency: list[tuple[float, dict[str, float]]] = field(default_factory=list)
    segments: list[DemonstrationSegment] = field(default_factory=list)
    ground_truth: list[tuple[float, dict[str, Observation]]] = field(default_factory=list)
    ground_truth_scales: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    dropped: Counter[str] = field(default_factory=Counter)
    _dropped_kinds: dict[str, str] = field(default_factory=dict, init=False, repr=False)
    outputs: list[PipelineOutput] = field(default_factory=list)
    rig: StereoRig | None = None

    def count_dropped(self, err: Exception) -> None:
        """Count an input dropped for ``err`` under the first message of its kind."""
        text = str(err)
        kind = _NUMBER.sub('#', text)
        self.dropped[self._dropped_kinds.setdefault(kind, text)] += 1

    def salient_at(self, t: float) -> str | None:
        """The salient object at time ``t`` (the last decision at or before it)."""
        name = None
        for stamp, s in self.salient:
            if stamp > t:
                break
            name = s
        return name

    def salient_per_segment(self, delay_s: float = 0.0) -> dict[int, str | None]:
        """Salient object at the start (+``delay_s``) of each demonstration segment."""
        return {seg.index: self.salient_at(seg.start_s + delay_s) for seg in self.segments}


def segments_from_indices(changes: list[tuple[float, int]], end_s: float) -> list[
        DemonstrationSegment]:
    """Demonstration segments from ``(stamp, index)`` changes (index -1 = between)."""
    segments = []
    current: tuple[int, float] | None = None
    for t, index in changes:
        if current is not None and index != current[0]:
            segments.append(DemonstrationSegment(current[0], current[1], t))
            current = None
        if index >= 0 and current is None:
            current = (index, t)
    if current is not None:
        segments.append(DemonstrationSegment(current[0], current[1], end_s))
    return segments


def _stamp_ns(msg: object, t_ns: int) -> int:
    stamp = msg.header.stamp  # type: ignore[attr-defined]
    ns = int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)
    return ns if ns > 0 else t_ns


def track_bag(path: str | Path, config: PipelineConfig | None = None,
              keep_outputs: bool = False) -> TrackedBag:
    """Track every stereo pair of the bag at ``path``; raises BagInputError on unusable bags."""
    result = TrackedBag()
    pipeline = TrackingPipeline(config)
    try:
        with open_bag(path) as bag:
            topics = {name for name, info in bag.topics.items() if info.count > 0}
            image_topics = {}
            for side, (raw, compressed) in IMAGE_TOPICS.items():
                if raw in topics:
                    image_topics[raw] = side
                elif compressed in topics:
                    image_topics[compressed] = side
            if len(image_topics) < 2:
                raise BagInputError(
                    f'{path}: no stereo images (need /stereo/{{left,right}}/image_raw[/compressed])'
                )
            missing_info = [t for t in INFO_TOPICS.values() if t not in topics]
            if missing_info:
                raise BagInputError(f'{path}: no camera info topic {missing_info[0]}')
            info_side = {t: s for s, t in INFO_TOPICS.items()}
            wanted = [*image_topics, *INFO_TOPICS.values(), HEAD_TOPIC, INDEX_TOPIC,
                      GROUND_TRUTH_TOPIC]
            index_changes: list[tuple[float, int]] = []
            last_t = 0.0
            for topic, t_ns, msg in bag.messages([t for t in wanted if t in topics]):
                last_t = t_ns * 1e-9
                try:
                    if topic in image_topics:
                        side = image_topics[topic]
                        if topic.endswith('compressed'):
                            image = conv.compressed_to_bgr(msg)
                        else:
                            image = conv.image_to_bgr(msg)
                        outputs = pipeline.add_image(side, _stamp_ns(msg, t_ns), image)
                    elif topic in info_side:
                        pipeline.set_camera(info_side[topic], conv.camera_info_to_camera(msg))
                        outputs = []
                    elif topic == HEAD_TOPIC:
                        stamp, pan, tilt = conv.joint_state_to_head(msg)
                        outputs = pipeline.add_head_state(
                            stamp if stamp > 0 else t_ns * 1e-9, pan, tilt
                        )
                    elif topic == INDEX_TOPIC:
                        if not index_changes or index_changes[-1][1] != int(msg.data):
                            index_changes.append((t_ns * 1e-9, int(msg.data)))
                        outputs = []
                    else:
                        stamp, observations = conv.markers_to_observations(msg)
                        for name, scale in conv.markers_to_scales(msg).items():
                            result.ground_truth_scales.setdefault(name, scale)
                        result.ground_truth.append(
                            (stamp if math.isfinite(stamp) else t_ns * 1e-9, observations)
                        )
                        outputs = []
                except TrackerError as err:
                    result.count_dropped(err)
                    continue
                _collect(result, outputs, pipeline, keep_outputs)
            _collect(result, pipeline.flush(), pipeline, keep_outputs)
    except BagError as err:
        raise BagInputError(str(err)) from err
    result.segments = segments_from_indices(index_changes, last_t)
    result.rig = pipeline.tracker.rig if pipeline.tracker is not None else None
    return result


def _collect(result: TrackedBag, outputs: list[PipelineOutput], pipeline: TrackingPipeline,
             keep: bool) -> None:
    for err in pipeline.take_errors():
        result.count_dropped(err)
    for out in outputs:
        result.frames.append((out.frame.stamp, out.frame.observations()))
        result.salient.append((out.frame.stamp, out.saliency.salient))
        result.saliency.append((out.frame.stamp, dict(out.saliency.saliency)))
        if keep:
            result.outputs.append(out)
