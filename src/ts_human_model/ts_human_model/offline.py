"""Offline processing of mocap bags (the same pipeline as the ``human_model`` node).

A bag's ``/mocap/markers`` frames are cut into demonstrations by ``/demonstration/index``
(number >= 0 while one runs, -1 between); without that topic the whole bag is demonstration 0.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .errors import HumanModelError
from .kinetic_criterion import ArmCostTrace, trace_from_sequence
from .pipeline import HumanModelPipeline, SequenceResult, collect, hand_observations

MARKERS_TOPIC = '/mocap/markers'
INDEX_TOPIC = '/demonstration/index'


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
            segmented = INDEX_TOPIC in bag.topics
            current: int | None = None if segmented else 0
            demos: dict[int, MocapFrames] = {}
            for topic, _t, cdr, msgtype in bag.raw_messages([MARKERS_TOPIC, INDEX_TOPIC]):
                msg = typestore.deserialize_cdr(cdr, msgtype)
                if topic == INDEX_TOPIC:
                    current = int(msg.data) if msg.data >= 0 else None
                    continue
                if current is None:
                    continue
                try:
                    t, labels, xyz = markers_to_frame(msg)
                except HumanModelError:
                    continue  # an empty frame: nothing visible
                frames = demos.setdefault(current, MocapFrames(current, [], [], []))
                frames.times.append(t)
                frames.labels.append(labels)
                frames.positions.append(xyz)
    except BagError as err:
        raise HumanModelError(str(err)) from err
    if not demos:
        raise HumanModelError(f'{path}: no /mocap/markers frame inside a demonstration')
    return [demos[k] for k in sorted(demos)]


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
