"""Conversion of selector results to ROS messages (the only module of ts_selector that knows
message layouts; docs/topics.md). Pool messages are converted by ``ts_pool.conversions``.

Scores are written with ``repr`` of the float, so the text carries the exact float64 value and a
reader (the live/offline test) recovers it bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import yaml
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from std_msgs.msg import Header, String
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from ts_pool.conversions import seconds_to_duration

from .selection import SelectionResult


def _num(v: float) -> str:
    return repr(float(v)) if math.isfinite(v) else 'nan'


def result_to_scores(result: SelectionResult, header: Header | None = None) -> DiagnosticArray:
    """``/task_space_selector/scores``: one status per task space, ranked."""
    msg = DiagnosticArray()
    if header is not None:
        msg.header = header
    for s in result.spaces:
        values = [KeyValue(key=c, value=_num(s.scores[c])) for c in result.criteria]
        values += [
            KeyValue(key='score', value=_num(s.score)),
            KeyValue(key='dissimilarity_m', value=_num(s.dissimilarity)),
            KeyValue(key='kind', value=s.kind),
            KeyValue(key='objects', value=','.join(s.objects)),
            KeyValue(key='conflict_group', value=s.conflict_group),
            KeyValue(key='rank', value=str(s.rank)),
        ]
        msg.status.append(DiagnosticStatus(
            level=DiagnosticStatus.OK if s.selected else DiagnosticStatus.WARN,
            name=s.name, message=s.reason, hardware_id='task_space_selector', values=values))
    return msg


def scores_from_message(msg: DiagnosticArray) -> dict[str, dict[str, Any]]:
    """Inverse of :func:`result_to_scores`: name -> {criterion/score: float, selected: bool}."""
    out: dict[str, dict[str, Any]] = {}
    for st in msg.status:
        entry: dict[str, Any] = {'selected': st.level == DiagnosticStatus.OK,
                                 'reason': st.message}
        for kv in st.values:
            if kv.key in ('kind', 'objects', 'conflict_group'):
                entry[kv.key] = kv.value
            elif kv.key == 'rank':
                entry[kv.key] = int(kv.value)
            else:
                entry[kv.key] = float(kv.value)
        out[st.name] = entry
    return out


def result_to_selection(result: SelectionResult) -> String:
    """``/task_space_selector/selection``: YAML list of the selected names."""
    return String(data=yaml.safe_dump(list(result.selected), default_flow_style=True).strip())


def selection_from_message(msg: String) -> list[str]:
    """Inverse of :func:`result_to_selection`."""
    data = yaml.safe_load(msg.data)
    return [str(v) for v in data] if isinstance(data, list) else []


def difference_from_offline(scores: DiagnosticArray, selection: String,
                            offline: Mapping[str, Any]) -> float:
    """Worst relative difference of the published scores from a ``ts_select --json`` result
    (its ``selected`` and ``task_spaces``): how the live selector and the offline path are
    checked against each other. ValueError names the first disagreement that is not a number:
    the selection, the task spaces or their order, a selected flag, a score NaN on one side."""
    if selection_from_message(selection) != list(offline['selected']):
        raise ValueError(f'selection {selection_from_message(selection)} differs from the '
                         f'offline {offline["selected"]}')
    names = [e['name'] for e in offline['task_spaces']]
    if [st.name for st in scores.status] != names:
        raise ValueError(f'task spaces {[st.name for st in scores.status]} differ from the '
                         f'offline {names}')
    live = scores_from_message(scores)
    worst = 0.0
    for entry in offline['task_spaces']:
        got = live[entry['name']]
        if got['selected'] != entry['selected']:
            raise ValueError(f'{entry["name"]}: selected {got["selected"]}, offline '
                             f'{entry["selected"]}')
        for key, value in [*entry['scores'].items(), ('score', entry['score'])]:
            if value is None or math.isnan(got[key]):
                if not (value is None and math.isnan(got[key])):
                    raise ValueError(f'{entry["name"]} {key}: {got[key]}, offline {value}')
                continue
            worst = max(worst, abs(got[key] - value) / max(abs(value), 1e-12))
    return worst


def result_to_blending(result: SelectionResult, header: Header | None = None) -> JointTrajectory:
    """``/task_space_selector/blending``: diagonal of B_t per time step (eq. 7/8)."""
    msg = JointTrajectory()
    if header is not None:
        msg.header = header
    msg.joint_names = list(result.dimension_names)
    for t, row in zip(result.times, result.blending, strict=True):
        msg.points.append(JointTrajectoryPoint(positions=[float(v) for v in row],
                                               time_from_start=seconds_to_duration(t)))
    return msg
