"""Conversion between ROS messages and the core types of ts_human_model (the only module that
knows the message layouts of docs/topics.md for /mocap/markers, /human_model/joint_states and
/human_model/costs; /human_model/hands uses ts_tracker's /tracker/objects conversion)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import SimpleNamespace

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from numpy.typing import NDArray
from sensor_msgs.msg import JointState
from visualization_msgs.msg import Marker, MarkerArray

from .costs import ArmCosts
from .errors import HumanModelError
from .kinetic_criterion import ArmCostTrace, trace_from_sequence
from .model import SIDES

MARKER_DIAMETER_M = 0.014


def stamp_from_seconds(t: float) -> Time:
    sec = math.floor(t)
    return Time(sec=int(sec), nanosec=round((t - sec) * 1e9) % 1_000_000_000)


def seconds_from_stamp(stamp: Time) -> float:
    return float(stamp.sec) + float(stamp.nanosec) * 1e-9


def frame_to_markers(t: float, labels: list[str], positions: NDArray[np.float64],
                     frame_id: str = 'world') -> MarkerArray:
    """One /mocap/markers message: a SPHERE per visible marker (NaN rows are left out)."""
    msg = MarkerArray()
    stamp = stamp_from_seconds(t)
    for i, (label, p) in enumerate(zip(labels, np.asarray(positions, dtype=float), strict=True)):
        if not np.all(np.isfinite(p)):
            continue
        m = Marker()
        m.header.frame_id = frame_id
        m.header.stamp = stamp
        m.ns = label
        m.id = i
        m.type = Marker.SPHERE
        m.action = Marker.ADD
        m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in p)
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = MARKER_DIAMETER_M
        m.color.r, m.color.g, m.color.b, m.color.a = 0.9, 0.1, 0.1, 1.0
        msg.markers.append(m)
    return msg


def markers_to_frame(msg: MarkerArray) -> tuple[float, list[str], NDArray[np.float64]]:
    """(stamp in s, labels, (K, 3) positions) from a /mocap/markers message.

    Markers with action DELETE or non-finite positions are skipped; raises HumanModelError for a
    message without any usable marker. Works on rclpy messages and on rosbags' decoded ones.
    """
    labels, xyz, stamp = [], [], None
    for m in msg.markers:
        if m.action != Marker.ADD:
            continue
        p = (m.pose.position.x, m.pose.position.y, m.pose.position.z)
        if not all(math.isfinite(v) for v in p):
            continue
        labels.append(m.ns)
        xyz.append(p)
        if stamp is None:
            stamp = seconds_from_stamp(m.header.stamp)
    if not labels:
        raise HumanModelError('marker message holds no visible marker with a finite position')
    return float(stamp), labels, np.array(xyz, dtype=float)


def joint_state(t: float, names: list[str], angles: NDArray[np.float64]) -> JointState:
    """/human_model/joint_states: the 49 joint angles (rad)."""
    msg = JointState()
    msg.header.stamp = stamp_from_seconds(t)
    msg.name = list(names)
    msg.position = [float(v) for v in angles]
    return msg


def costs_to_diagnostics(t: float, costs: dict[str, ArmCosts], held: bool = False,
                         hardware_id: str = 'human_model') -> DiagnosticArray:
    """/human_model/costs: one status per arm, ``costs/<left|right>_arm``."""
    msg = DiagnosticArray()
    msg.header.stamp = stamp_from_seconds(t)
    for side, c in costs.items():
        st = DiagnosticStatus()
        st.name = f'costs/{side}_arm'
        st.hardware_id = hardware_id
        st.level = DiagnosticStatus.WARN if held else DiagnosticStatus.OK
        st.message = 'markers missing: last solution held' if held else (
            'important posture' if c.important else 'ok')
        st.values = [KeyValue(key='effort', value=f'{c.effort:.6g}'),
                     KeyValue(key='discomfort', value=f'{c.discomfort:.6g}'),
                     KeyValue(key='combined', value=f'{c.combined:.6g}'),
                     KeyValue(key='static', value='true' if c.static else 'false'),
                     KeyValue(key='important', value='true' if c.important else 'false')]
        msg.status.append(st)
    return msg


def diagnostics_to_costs(msg: DiagnosticArray) -> tuple[float, dict[str, ArmCosts]]:
    """The reverse of :func:`costs_to_diagnostics` (for the selector and tests)."""
    out = {}
    for st in msg.status:
        if not st.name.startswith('costs/') or not st.name.endswith('_arm'):
            continue
        side = st.name[len('costs/'):-len('_arm')]
        values = {kv.key: kv.value for kv in st.values}
        try:
            out[side] = ArmCosts(float(values['effort']), float(values['discomfort']),
                                 float(values['combined']), values.get('static') == 'true',
                                 values.get('important') == 'true')
        except (KeyError, ValueError) as err:
            raise HumanModelError(f'status {st.name!r} lacks a numeric {err}') from err
    return seconds_from_stamp(msg.header.stamp), out


def costs_to_trace(samples: Sequence[tuple[float, Mapping[str, ArmCosts]]]) -> ArmCostTrace:
    """The :class:`ArmCostTrace` of one demonstration from its /human_model/costs samples
    (``diagnostics_to_costs`` results in stamp order; a sample not newer than the one before
    is dropped), built by the same
    ``trace_from_sequence`` as the offline path; raises HumanModelError if empty or an arm is
    missing."""
    if not samples:
        raise HumanModelError('no /human_model/costs sample in the demonstration')
    kept = [samples[0]]
    for sample in samples[1:]:  # one sample per stamp: a sample may come on two readers
        if sample[0] > kept[-1][0]:
            kept.append(sample)
    samples = kept
    for t, costs in samples:
        missing = [side for side in SIDES if side not in costs]
        if missing:
            raise HumanModelError(f'costs sample at {t:.3f} s lacks the arms {missing}')
    sequence = SimpleNamespace(
        times=np.array([t for t, _ in samples], dtype=float),
        combined={side: np.array([c[side].combined for _, c in samples]) for side in SIDES},
        static={side: np.array([c[side].static for _, c in samples]) for side in SIDES})
    return trace_from_sequence(sequence)
