"""Frame-by-frame processing shared by the ``human_model`` node and the offline tools.

Markers (labels + positions) -> marker IK -> per-arm effort, discomfort, combined cost, whether
the arm is held still (hand speed below a threshold) and whether its posture is important.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .costs import ArmCosts, CostModel, CostSettings
from .errors import MarkerMapError
from .ik import IKResult, IKSettings, MarkerIK
from .kinematics import PointSet
from .markers import MarkerMap, load_marker_map
from .mocap_io import MocapRecording
from .model import SIDES, HumanModel


@dataclass
class FrameResult:
    """One processed frame: time (s), IK solution, costs per arm, hand positions and speeds."""

    t: float
    ik: IKResult
    costs: dict[str, ArmCosts]
    hand_positions: dict[str, NDArray[np.float64]]
    hand_speeds: dict[str, float]

    @property
    def held(self) -> bool:
        return self.ik.held


@dataclass
class SequenceResult:
    """Arrays over a recording: times (F,), q (F, nq), residual_rms (F,), held (F,), and per arm
    effort, discomfort, combined, static, important, hand position (F, 3)."""

    times: NDArray[np.float64]
    q: NDArray[np.float64]
    residual_rms: NDArray[np.float64]
    held: NDArray[np.bool_]
    effort: dict[str, NDArray[np.float64]]
    discomfort: dict[str, NDArray[np.float64]]
    combined: dict[str, NDArray[np.float64]]
    static: dict[str, NDArray[np.bool_]]
    important: dict[str, NDArray[np.bool_]]
    hand: dict[str, NDArray[np.float64]]


class HumanModelPipeline:
    """Marker IK plus costs with a per-arm stillness detector.

    The hand speed is the displacement of the model's hand over the last ``speed_window_s``
    seconds divided by that time (robust to marker noise, unlike a frame-to-frame difference).
    """

    def __init__(self, model: HumanModel | None = None, marker_map: MarkerMap | str | None = None,
                 ik_settings: IKSettings | None = None,
                 cost_settings: CostSettings | None = None, speed_window_s: float = 0.2,
                 max_gap_s: float = 0.5) -> None:
        self.model = model or HumanModel()
        if marker_map is None or isinstance(marker_map, str):
            marker_map = load_marker_map(marker_map or 'plug_in_gait_upper_body',
                                         set(self.model.segment_joint))
        self.marker_map = marker_map
        self.ik = MarkerIK(self.model, marker_map, ik_settings)
        self.costs = CostModel(self.model, cost_settings)
        self.speed_window_s = speed_window_s
        self.max_gap_s = max_gap_s
        hand_tip = (0.0, 0.0, -0.5 * self.model.body.lengths['hand_to_tip'])
        self._hands = PointSet(self.model, [f'{p}_hand' for p in ('l', 'r')],
                               np.array([hand_tip, hand_tip]))
        self._data = self.model.model.createData()
        self._label_cache: tuple[tuple[str, ...], list[int | None]] | None = None
        self.reset()

    def reset(self) -> None:
        """Forget the warm start and the speed filter (a new recording or demonstration)."""
        self.ik.reset()
        self._history: deque[tuple[float, NDArray[np.float64]]] = deque()
        self._speed = {side: float('nan') for side in SIDES}

    def targets(self, labels: list[str], positions: NDArray[np.float64]) -> NDArray[np.float64]:
        """(M, 3) IK targets in map order from recorded labels and (K, 3) positions."""
        key = tuple(labels)
        if self._label_cache is None or self._label_cache[0] != key:
            self._label_cache = (key, self.marker_map.resolve(list(labels)))
        index = self._label_cache[1]
        positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        if len(positions) != len(labels):
            raise MarkerMapError(f'{len(labels)} labels but {len(positions)} positions')
        out = np.full((len(index), 3), np.nan)
        for k, i in enumerate(index):
            if i is not None:
                out[k] = positions[i]
        return out

    def process(self, t: float, labels: list[str], positions: NDArray[np.float64]) -> FrameResult:
        """IK and costs for one frame at time ``t`` (s); NaN positions count as missing."""
        targets = self.targets(labels, positions)
        if self._history and not 0.0 < t - self._history[-1][0] <= self.max_gap_s:
            self._history.clear()  # a gap or a jump back in time: restart the speed estimate
        ik = self.ik.solve(targets)
        pin.forwardKinematics(self.model.model, self._data, ik.q)
        hands_xyz = self._hands.positions(self._data)
        hands = {'left': hands_xyz[0], 'right': hands_xyz[1]}
        if not ik.held:
            self._history.append((t, hands_xyz))
            while len(self._history) > 2 and t - self._history[1][0] >= self.speed_window_s:
                self._history.popleft()
            t0, old = self._history[0]
            if t - t0 >= 0.5 * self.speed_window_s:
                speeds = np.linalg.norm(hands_xyz - old, axis=1) / (t - t0)
                self._speed = {'left': float(speeds[0]), 'right': float(speeds[1])}
            else:
                self._speed = {side: float('nan') for side in SIDES}
        static = {side: not ik.held and bool(self._speed[side] < self.costs.settings.static_speed)
                  for side in SIDES}
        costs = self.costs.arm_costs(ik.q, static)
        return FrameResult(t, ik, costs, hands, dict(self._speed))

    def process_recording(self, recording: MocapRecording,
                          first: int = 0, last: int | None = None) -> SequenceResult:
        """Run every frame of a recording (frames ``first``..``last``-1) from a fresh start."""
        self.reset()
        frames = range(first, recording.n_frames if last is None else last)
        results = [self.process(float(k / recording.rate_hz), recording.labels,
                                recording.positions[k]) for k in frames]
        return collect(results)


def collect(results: list[FrameResult]) -> SequenceResult:
    """Stack frame results into arrays."""
    def per_arm(fn: Callable[[ArmCosts], float | bool]) -> dict[str, NDArray]:
        return {side: np.array([fn(r.costs[side]) for r in results]) for side in SIDES}

    return SequenceResult(
        times=np.array([r.t for r in results]),
        q=np.array([r.ik.q for r in results]),
        residual_rms=np.array([r.ik.residual_rms for r in results]),
        held=np.array([r.held for r in results]),
        effort=per_arm(lambda c: c.effort),
        discomfort=per_arm(lambda c: c.discomfort),
        combined=per_arm(lambda c: c.combined),
        static=per_arm(lambda c: c.static),
        important=per_arm(lambda c: c.important),
        hand={side: np.array([r.hand_positions[side] for r in results]) for side in SIDES},
    )


HAND_OBJECTS = {'left': 'left_hand', 'right': 'right_hand'}


def hand_observations(model: HumanModel, sequence: SequenceResult,
                      names: dict[str, str] | None = None, data: pin.Data | None = None,
                      ) -> tuple[dict[str, NDArray[np.float64]], dict[str, NDArray[np.float64]]]:
    """The hands as pool objects: positions (N, 3) and orientations (N, 4, x y z w) per name.

    The orientation's local z axis is the hand's long axis pointing from the fingers to the
    wrist (up in the rest posture, as docs/topics.md asks of object principal axes). ``data``:
    a Pinocchio data of ``model`` to reuse (creating one costs about a millisecond).
    """
    names = names or HAND_OBJECTS
    data = data if data is not None else model.model.createData()
    positions = {names[s]: np.asarray(sequence.hand[s], dtype=float) for s in SIDES}
    quats = {names[s]: np.zeros((len(sequence.q), 4)) for s in SIDES}
    for k, q in enumerate(sequence.q):
        pin.forwardKinematics(model.model, data, q)
        for side in SIDES:
            R = data.oMi[model.segment_joint[f'{side[0]}_hand']].rotation
            quats[names[side]][k] = pin.Quaternion(R).coeffs()
    held = np.asarray(sequence.held, dtype=bool)
    for name in positions:
        positions[name] = positions[name].copy()
        positions[name][held] = np.nan
        quats[name][held] = np.nan
    return positions, quats
