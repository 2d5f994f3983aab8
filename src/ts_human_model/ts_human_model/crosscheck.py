"""Cross-check of the arm's static gravity moments against a model nobody here wrote.

Reference: ``human_description`` of example-robot-data (Gepetto team, BSD-2-Clause; y up,
x forward, left = -z, 74.7 kg). Its masses are scaled to the same total as ours. For each arm
posture, given as the directions of the upper arm and the forearm in the body frame, both models
are put into that posture by a small least-squares IK on their shoulder and elbow joints; the
compared quantity is the magnitude of the static moment of the arm's segment weights about the
shoulder joint centre and about the elbow joint centre (axis-convention independent).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.optimize import least_squares

from .errors import HumanModelError
from .model import HumanModel

# posture name: (upper arm direction, forearm direction) as (forward, left, up)
POSTURES: dict[str, tuple[tuple[float, float, float], tuple[float, float, float]]] = {
    'abducted 90 deg, straight': ((0, 1, 0), (0, 1, 0)),
    'flexed 90 deg, straight': ((1, 0, 0), (1, 0, 0)),
    'abducted 45 deg, straight': ((0, 0.7071, -0.7071), (0, 0.7071, -0.7071)),
    'flexed 45 deg, elbow 45 deg': ((0.7071, 0, -0.7071), (1, 0, 0)),
    'hanging, forearm forward': ((0, 0, -1), (1, 0, 0)),
    'abducted 90 deg, forearm forward': ((0, 1, 0), (1, 0, 0)),
    'flexed 90 deg, forearm up': ((1, 0, 0), (0, 0, 1)),
}


def human_description_urdf() -> Path:
    """Path of example-robot-data's human.urdf (installed with the ``example-robot-data`` wheel)."""
    prefix = Path(pin.__file__).resolve().parents[4]  # .../cmeel.prefix
    path = prefix / 'share/example-robot-data/robots/human_description/robots/human.urdf'
    if not path.is_file():
        raise HumanModelError(f'human_description not found at {path}; install example-robot-data')
    return path


@dataclass
class _Arm:
    """A model's left arm: joints to pose, segment bodies, frame conventions."""

    model: pin.Model
    q0: NDArray[np.float64]
    joints: list[int]  # joint ids posed by the IK
    shoulder: int
    elbow: int
    wrist: int
    to_body: NDArray[np.float64]  # rows: forward, left, up in model coordinates
    mass_scale: float

    def q_of(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        q = self.q0.copy()
        for j, v in zip(self.joints, x, strict=True):
            q[self.model.joints[j].idx_q] = v
        return q

    def pose(self, upper: NDArray[np.float64], fore: NDArray[np.float64]) -> NDArray[np.float64]:
        data = self.model.createData()
        pin.forwardKinematics(self.model, data, self.q0)
        ps = data.oMi[self.shoulder].translation.copy()
        l_ua = np.linalg.norm(data.oMi[self.elbow].translation - ps)
        l_fa = np.linalg.norm(data.oMi[self.wrist].translation - data.oMi[self.elbow].translation)
        target_e = ps + l_ua * (self.to_body.T @ upper)
        target_w = target_e + l_fa * (self.to_body.T @ fore)

        def residual(x: NDArray[np.float64]) -> NDArray[np.float64]:
            pin.forwardKinematics(self.model, data, self.q_of(x))
            return np.concatenate([data.oMi[self.elbow].translation - target_e,
                                   data.oMi[self.wrist].translation - target_w])

        best = None
        for start in ((0.0,) * len(self.joints), (0.5,) * len(self.joints),
                      (-0.5,) * len(self.joints)):
            sol = least_squares(residual, np.array(start), xtol=1e-12, ftol=1e-12)
            if best is None or sol.cost < best.cost:
                best = sol
        if best is None or np.sqrt(2 * best.cost) > 1e-3:
            raise HumanModelError('posture not reachable in the cross-check IK')
        return self.q_of(best.x)

    def moments(self, q: NDArray[np.float64]) -> tuple[float, float]:
        """|moment| of the arm weights about the shoulder and the elbow centres (N m)."""
        data = self.model.createData()
        pin.forwardKinematics(self.model, data, q)
        up = self.to_body[2]
        out = []
        for pivot in (self.shoulder, self.elbow):
            c = data.oMi[pivot].translation
            moment = np.zeros(3)
            for j in self.model.subtrees[pivot]:
                inertia = self.model.inertias[j]
                if inertia.mass <= 0:
                    continue
                com = data.oMi[j].act(inertia.lever)
                force = -9.81 * inertia.mass * self.mass_scale * up
                moment += np.cross(com - c, force)
            out.append(float(np.linalg.norm(moment)))
        return out[0], out[1]


def _ours(model: HumanModel) -> _Arm:
    m = model.model
    names = ['l_shoulder_flexion', 'l_shoulder_abduction', 'l_shoulder_rotation',
             'l_elbow_flexion']
    q0 = model.configuration()
    return _Arm(m, q0, [m.getJointId(n) for n in names], m.getJointId('l_shoulder_flexion'),
                m.getJointId('l_elbow_flexion'), m.getJointId('l_wrist_flexion'),
                np.eye(3), 1.0)


def _gepetto(total_mass: float) -> _Arm:
    m = pin.buildModelFromUrdf(str(human_description_urdf()))
    names = ['left_shoulder_Z', 'left_shoulder_X', 'left_shoulder_Y', 'left_elbow_Z']
    scale = total_mass / sum(i.mass for i in m.inertias)
    to_body = np.array([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])  # forward x, left -z, up y
    return _Arm(m, pin.neutral(m), [m.getJointId(n) for n in names],
                m.getJointId('left_shoulder_Z'), m.getJointId('left_elbow_Z'),
                m.getJointId('left_wrist_Z'), to_body, scale)


@dataclass(frozen=True)
class CrossCheckRow:
    """One posture: shoulder and elbow moments (N m) of both models and their ratios."""

    posture: str
    shoulder_ours: float
    shoulder_reference: float
    elbow_ours: float
    elbow_reference: float

    @property
    def shoulder_ratio(self) -> float:
        """Ours / reference; NaN when the reference moment is below MIN_MOMENT (no lever)."""
        return _ratio(self.shoulder_ours, self.shoulder_reference)

    @property
    def elbow_ratio(self) -> float:
        return _ratio(self.elbow_ours, self.elbow_reference)


MIN_MOMENT = 0.5  # N m: below this a posture has (almost) no lever and a ratio means nothing


def _ratio(ours: float, reference: float) -> float:
    return ours / reference if reference >= MIN_MOMENT else float('nan')


def cross_check(model: HumanModel | None = None) -> list[CrossCheckRow]:
    """The table of arm gravity moments, ours against human_description."""
    model = model or HumanModel()
    ours, ref = _ours(model), _gepetto(model.total_mass())
    rows = []
    for name, (u, f) in POSTURES.items():
        u_, f_ = np.array(u, float), np.array(f, float)
        u_ /= np.linalg.norm(u_)
        f_ /= np.linalg.norm(f_)
        s1, e1 = ours.moments(ours.pose(u_, f_))
        s2, e2 = ref.moments(ref.pose(u_, f_))
        rows.append(CrossCheckRow(name, s1, s2, e1, e2))
    return rows


def format_table(rows: list[CrossCheckRow]) -> str:
    """Markdown table of :func:`cross_check`."""
    lines = ['| posture (left arm) | shoulder ours [N m] | shoulder human_description | ratio | '
             'elbow ours [N m] | elbow human_description | ratio |',
             '|---|---|---|---|---|---|---|']
    for r in rows:
        ratios = [f'{x:.3f}' if np.isfinite(x) else '- (no lever)'
                  for x in (r.shoulder_ratio, r.elbow_ratio)]
        lines.append(f'| {r.posture} | {r.shoulder_ours:.2f} | {r.shoulder_reference:.2f} | '
                     f'{ratios[0]} | {r.elbow_ours:.2f} | {r.elbow_reference:.2f} | '
                     f'{ratios[1]} |')
    return '\n'.join(lines)


def main() -> int:
    """Print the cross-check table (``python -m ts_human_model.crosscheck``)."""
    rows = cross_check()
    print(format_table(rows))
    ratios = [x for r in rows for x in (r.shoulder_ratio, r.elbow_ratio) if np.isfinite(x)]
    print(f'largest deviation: {max(abs(x - 1) for x in ratios) * 100:.1f} % over {len(ratios)} '
          'moments')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
