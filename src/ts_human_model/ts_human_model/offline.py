"""Offline processing of mocap bags (the same pipeline as the ``human_model`` node).

A bag's ``/mocap/markers`` frames are cut into demonstrations by their stamps at the bag's
``/demonstration/boundary`` stamps or, in a bag without them, by ``/demonstration/index`` (number
>= 0 while one runs, -1 between) in log-time order; without either topic the whole bag is
demonstration 0.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import HumanModelError
from .kinetic_criterion import ArmCostTrace, trace_from_sequence
from .pipeline import HumanModelPipeline, SequenceResult, collect, hand_observations

MARKERS_TOPIC = '/mocap/markers'
INDEX_TOPIC = '/demonstration/index'
BOUNDARY_TOPIC = '/demonstration/boundary'


@dataclass
class MocapFrames:
    """The frames of one demonstration: times (s) and per frame the labels and (K, 3) positions."""

    index: int
    times: list[float]
    labels: list[list[str]]
    positions: list[NDArray[np.float64]]


def read_mocap_bag(path: str | Path) -> list[MocapFrames]:
    """Demonstrations of a bag with /mocap/markers (and optionally /demonstration/index).

    Messages are decoded with rosbags' CDR deserializer (about 5x faster than rclpy's for a
    MarkerArray); the message objects have the same fields, so the same conversion applies.
    """
    from rosbags.typesys import Stores, get_typestore

    from ts_rosbag import BagError, open_bag

    from .conversions import markers_to_frame

    typestore = get_typestore(Stores.ROS2_JAZZY)

    try:
        with open_bag(path) as bag:
            if MARKERS_TOPIC not in bag.topics:
                raise HumanModelError(f'{path}: no {MARKERS_TOPIC} topic (topics: '
                                      f'{", ".join(sorted(bag.topics))})')
            boundaries = _boundaries(bag, typestore) if BOUNDARY_TOPIC in bag.topics else None
            segmented = boundaries is not None or INDEX_TOPIC in bag.topics
            current: int | None = None if segmented else 0
            demos: dict[int, MocapFrames] = {}
            wanted = [MARKERS_TOPIC] if boundaries is not None else [MARKERS_TOPIC, INDEX_TOPIC]
            for topic, _t, cdr, msgtype in bag.raw_messages(wanted):
                msg = typestore.deserialize_cdr(cdr, msgtype)
                if topic == INDEX_TOPIC:
                    current = int(msg.data) if msg.data >= 0 else None
                    continue
                try:
                    t, labels, xyz = markers_to_frame(msg)
                except HumanModelError:
                    continue  # an empty frame: nothing visible
                if boundaries is not None:
                    k = bisect.bisect_right(boundaries, t, key=lambda b: b[0])
                    current = boundaries[k - 1][1] if k and boundaries[k - 1][1] >= 0 else None
                if current is None:
                    continue
                frames = demos.setdefault(current, MocapFrames(current, [], [], []))
                frames.times.append(t)
                frames.labels.append(labels)
                frames.positions.append(xyz)
    except BagError as err:
        raise HumanModelError(str(err)) from err
    if not demos:
        raise HumanModelError(f'{path}: no /mocap/markers frame inside a demonstration')
    return [demos[k] for k in sorted(demos)]


def _boundaries(bag: Any, typestore: Any) -> list[tuple[float, int]]:
    """The bag's ``/demonstration/boundary`` messages as (stamp_s, index), sorted by stamp."""
    from ts_pool.conversions import boundary_from_message
    from ts_pool.errors import PoolMessageError

    out = []
    for _topic, _t, cdr, msgtype in bag.raw_messages([BOUNDARY_TOPIC]):
        try:
            out.append(boundary_from_message(typestore.deserialize_cdr(cdr, msgtype)))
        except PoolMessageError as err:
            raise HumanModelError(str(err)) from None
    return sorted(out)


def process_frames(frames: MocapFrames, pipeline: HumanModelPipeline) -> SequenceResult:
    """Run one demonstration through the pipeline from a fresh start."""
    pipeline.reset()
    return collect([pipeline.process(t, labels, xyz) for t, labels, xyz in
                    zip(frames.times, frames.labels, frames.positions, strict=True)])


def process_mocap_bag(path: str | Path, pipeline: HumanModelPipeline | None = None,
                      ) -> dict[int, SequenceResult]:
    """IK and costs for every demonstration of a mocap bag."""
    pipeline = pipeline or HumanModelPipeline()
    return {f.index: process_frames(f, pipeline) for f in read_mocap_bag(path)}


@dataclass
class KineticInputs:
    """What the selector needs from mocap bags: the hands as pool objects per demonstration
    (times, positions, orientations) and the kinetic criterion's cost traces."""

    times: dict[int, NDArray[np.float64]]
    positions: dict[int, dict[str, NDArray[np.float64]]]
    orientations: dict[int, dict[str, NDArray[np.float64]]]
    traces: dict[int, ArmCostTrace]


def kinetic_inputs_from_bag(path: str | Path,
                            pipeline: HumanModelPipeline | None = None) -> KineticInputs:
    """Hands and cost traces of every demonstration in a mocap bag."""
    pipeline = pipeline or HumanModelPipeline()
    out = KineticInputs({}, {}, {}, {})
    for index, seq in process_mocap_bag(path, pipeline).items():
        out.times[index] = seq.times
        out.positions[index], out.orientations[index] = hand_observations(pipeline.model, seq)
        out.traces[index] = trace_from_sequence(seq)
    return out
