"""Effort (eqs. 9-11), discomfort (eqs. 12-13) and their combination, per arm.

Effort: M = sum_{i in arm} J_COG_i^T m_i (eq. 9) with m_i the force that holds segment i
against gravity (mass_i * 9.81 m/s^2 upwards, so that M equals the generalized gravity torque
g(q) on the arm joints), C_effort = M^T S M (eq. 10) with S selecting the arm joints (eq. 11).
Discomfort: the squared deviation of each arm joint from its rest angle, normalised by the
distance from rest to the limit on that side (eq. 12), summed over the arm joints (eq. 13).
Combined: w_e C_effort / effort_scale + w_d C_discomfort / discomfort_scale, where the scales
are the costs of a reference posture (arm straight out sideways, section docs/human_model.md),
so both terms are about 1 in a tiring posture.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .errors import ModelError
from .kinematics import PointSet
from .model import SIDES, HumanModel


@dataclass(frozen=True)
class CostSettings:
    """Weights of the combined cost and the thresholds on it (dimensionless)."""

    effort_weight: float = 0.5
    discomfort_weight: float = 0.5
    important_threshold: float = 0.25  # combined cost above which a still arm is important
    static_speed: float = 0.05  # m/s hand speed below which an arm counts as held still

    def __post_init__(self) -> None:
        if self.effort_weight < 0 or self.discomfort_weight < 0 or not (
                self.effort_weight + self.discomfort_weight) > 0:
            raise ModelError(f'cost weights must be >= 0 and not both 0, got '
                             f'{self.effort_weight} and {self.discomfort_weight}')
        if not self.important_threshold > 0 or not self.static_speed > 0:
            raise ModelError(f'important_threshold ({self.important_threshold}) and static_speed '
                             f'({self.static_speed}) must be > 0')


@dataclass(frozen=True)
class ArmCosts:
    """Costs of one arm in one frame."""

    effort: float  # N^2 m^2 (eq. 10)
    discomfort: float  # dimensionless (eq. 13)
    combined: float  # weighted sum of the normalised costs
    static: bool = False
    important: bool = False


class CostModel:
    """Per-arm effort and discomfort on a :class:`HumanModel`."""

    def __init__(self, model: HumanModel, settings: CostSettings | None = None) -> None:
        self.model = model
        self.settings = settings or CostSettings()
        self.data = model.model.createData()
        gravity = -np.asarray(model.model.gravity.linear)
        self.com_points: dict[str, PointSet] = {}
        self.forces: dict[str, NDArray[np.float64]] = {}
        self.selection: dict[str, NDArray[np.float64]] = {}
        for side in SIDES:
            segs = model.arm_segments[side]
            coms = np.array([model.body.inertias[s].com for s in segs])
            self.com_points[side] = PointSet(model, segs, coms)
            self.forces[side] = np.array([model.segment_mass(s) * gravity for s in segs])
            S = np.zeros(model.nv)  # eq. 11: diagonal selection matrix
            S[model.arm_v[side]] = 1.0
            self.selection[side] = S
        self._rest = {side: model.rest[model.arm_v[side] - 6] for side in SIDES}
        self._lower = {side: model.lower[model.arm_v[side] - 6] for side in SIDES}
        self._upper = {side: model.upper[model.arm_v[side] - 6] for side in SIDES}
        self.effort_scale, self.discomfort_scale = self._reference_scales()

    def _reference_scales(self) -> tuple[float, float]:
        """Costs of the left arm straight out sideways (effort) and of a half-range posture."""
        m = self.model
        q = m.set_angles(m.configuration(), {'l_shoulder_abduction': np.pi / 2,
                                             'l_elbow_flexion': 0.0})
        pin.computeJointJacobians(m.model, self.data, q)
        effort = float(self.effort_torque(q, 'left', kinematics_done=True) @
                       self.effort_torque(q, 'left', kinematics_done=True))
        half = {}
        for name, lo, hi, r in zip(m.arm_joint_names['left'], self._lower['left'],
                                   self._upper['left'], self._rest['left'], strict=True):
            half[name] = r + 0.5 * (hi - r) if hi - r >= r - lo else r - 0.5 * (r - lo)
        discomfort = self.discomfort(m.set_angles(m.configuration(), half), 'left')
        return effort, discomfort

    def effort_torque(self, q: NDArray[np.float64], side: str,
                      kinematics_done: bool = False) -> NDArray[np.float64]:
        """Eq. 9 restricted to the arm joints: M_arm = S sum_i J_COG_i^T m_i (arm DOFs only)."""
        if not kinematics_done:
            pin.computeJointJacobians(self.model.model, self.data, q)
        pts = self.com_points[side]
        coms = pts.positions(self.data)
        J = pts.jacobians(self.data, coms)  # (3 segments, 3, nv): J_COG_i
        M = np.einsum('kiv,ki->v', J, self.forces[side])  # eq. 9
        return M[self.model.arm_v[side]]

    def effort(self, q: NDArray[np.float64], side: str, kinematics_done: bool = False) -> float:
        """C_effort = M^T S M (eqs. 10, 11)."""
        M = self.effort_torque(q, side, kinematics_done)
        return float(M @ M)

    def discomfort_terms(self, q: NDArray[np.float64], side: str) -> NDArray[np.float64]:
        """D_j of eq. 12 for the arm joints of one side (angles clipped to the limits)."""
        qa = np.clip(q[self.model.arm_v[side] + 1], self._lower[side], self._upper[side])
        q0, lo, hi = self._rest[side], self._lower[side], self._upper[side]
        below = np.where(q0 - lo > 0, (q0 - qa) / np.where(q0 - lo > 0, q0 - lo, 1.0), 0.0)
        above = np.where(hi - q0 > 0, (qa - q0) / np.where(hi - q0 > 0, hi - q0, 1.0), 0.0)
        return np.where(qa <= q0, below, above) ** 2

    def discomfort(self, q: NDArray[np.float64], side: str) -> float:
        """C_discomfort = sum_j D_j (eq. 13)."""
        return float(self.discomfort_terms(q, side).sum())

    def combined(self, effort: float, discomfort: float) -> float:
        """Weighted sum of the normalised effort and discomfort."""
        st = self.settings
        return (st.effort_weight * effort / self.effort_scale
                + st.discomfort_weight * discomfort / self.discomfort_scale)

    def arm_costs(self, q: NDArray[np.float64], static: dict[str, bool] | None = None
                  ) -> dict[str, ArmCosts]:
        """Effort, discomfort, combined cost and the importance decision for both arms."""
        pin.computeJointJacobians(self.model.model, self.data, q)
        out = {}
        for side in SIDES:
            e = self.effort(q, side, kinematics_done=True)
            d = self.discomfort(q, side)
            c = self.combined(e, d)
            is_static = bool(static.get(side, False)) if static else False
            out[side] = ArmCosts(e, d, c, is_static,
                                 is_static and c > self.settings.important_threshold)
        return out
