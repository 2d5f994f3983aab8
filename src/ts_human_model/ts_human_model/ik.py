"""Marker IK: map observed markers onto the human model by task-space control (section V-C).

Each frame runs a few damped-least-squares steps, warm-started from the previous frame:

    dq = z + (J^T W J + lambda^2 I)^-1 J^T W (e - J z),   lambda^2 = lambda_0^2 + e^T W e

(the error-dependent damping of Sugihara, IEEE T-RO 27(5), 2011, which keeps the steps short
while the model is far from the markers and vanishes near a fit) with e the weighted marker
errors (absolute markers, or marker minus reference marker for relative tasks such as hand
relative to shoulder) and z a null-space step that keeps joints away from their limits (and
near the rest posture) and pushes capsules apart (self-collision avoidance). Angles are clipped
to the joint limits after each step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.linalg.lapack import dposv as _dposv

from .errors import MarkerMapError, ModelError
from .kinematics import CapsuleModel, PointSet, point_jacobians
from .markers import MarkerMap
from .model import HumanModel


@dataclass(frozen=True)
class IKSettings:
    """Solver constants (damping in metres, gains per step, tolerance in rad)."""

    damping: float = 0.01  # lambda_0 (m)
    iterations: int = 3  # per frame once warm-started
    initial_iterations: int = 150  # first frame, or after a reset
    tolerance: float = 1e-4
    rest_gain: float = 0.01  # pull of the null space towards the rest posture
    limit_gain: float = 0.5  # push away from a limit inside the margin
    limit_margin: float = 0.05  # fraction of the joint range
    collision_gain: float = 0.5  # push apart per metre of intrusion into the margin
    collision_margin: float = 0.01  # m of clearance kept between capsules
    min_markers: int = 4  # fewer visible markers: hold the last solution
    max_step: float = 0.3  # largest |dq| per step (rad, m): a safety bound

    def __post_init__(self) -> None:
        if self.iterations < 1 or self.initial_iterations < 1:
            raise ModelError(f'IK iterations must be >= 1, got {self.iterations} and '
                             f'{self.initial_iterations}')
        if not self.damping > 0 or not self.max_step > 0 or self.min_markers < 1:
            raise ModelError(f'IK damping ({self.damping}) and max_step ({self.max_step}) must be '
                             f'> 0 and min_markers ({self.min_markers}) >= 1')


@dataclass
class IKResult:
    """One frame's solution.

    q: configuration (nq,); residuals: (M,) per map marker distance (m), NaN if unused;
    residual_rms: RMS over used markers (m); held: True when the frame had too few markers and
    the previous solution was kept; clearance: smallest capsule distance (m).
    """

    q: NDArray[np.float64]
    residuals: NDArray[np.float64]
    residual_rms: float
    n_markers: int
    iterations: int
    held: bool
    clearance: float


def _solve_spd(A: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Solve A x = b for symmetric positive definite A (Cholesky, LAPACK dposv)."""
    _c, x, info = _dposv(A, b)
    return x if info == 0 else np.linalg.solve(A, b)


class MarkerIK:
    """Warm-started damped-least-squares marker IK for one marker map."""

    def __init__(self, model: HumanModel, marker_map: MarkerMap,
                 settings: IKSettings | None = None) -> None:
        segments = set(model.segment_joint)
        for m in marker_map.markers:
            if m.segment not in segments:
                raise MarkerMapError(f'marker {m.label!r}: unknown segment {m.segment!r}; '
                                     f'segments are {", ".join(sorted(segments))}')
        self.model = model
        self.marker_map = marker_map
        self.settings = settings or IKSettings()
        self.data = model.model.createData()
        self.points = PointSet(model, [m.segment for m in marker_map.markers],
                               marker_map.scaled_offsets(model.height_m))
        labels = marker_map.labels
        self.reference = np.array([-1 if m.relative_to is None else labels.index(m.relative_to)
                                   for m in marker_map.markers], dtype=int)
        self.weights = np.array([m.weight for m in marker_map.markers])
        self.capsules = CapsuleModel(model)
        self.q: NDArray[np.float64] | None = None
        self._range = model.upper - model.lower
        # DOFs that move at least one marker; the others (legs without markers) stay put
        self._active = np.flatnonzero(self.points.masks.any(axis=0))

    def reset(self) -> None:
        """Forget the warm start (the next frame is solved from the rest posture)."""
        self.q = None

    def calibrate(self, frames: NDArray[np.float64], rounds: int = 3) -> NDArray[np.float64]:
        """Fit the marker offsets to a subject (static or slow frames, (F, M, 3), NaN = missing).

        Alternates IK over the frames with setting each marker's offset to its mean position in
        its segment frame; segment lengths stay as scaled. Returns the per-marker offset change
        (M,) in metres; markers never seen keep their map offsets. The warm start is reset.
        """
        frames = np.asarray(frames, dtype=float)
        start = self.points.offsets.copy()
        for _ in range(rounds):
            self.reset()
            total = np.zeros_like(self.points.offsets)
            count = np.zeros(len(self.points))
            for targets in frames:
                result = self.solve(targets)
                if result.held:
                    continue
                pin.forwardKinematics(self.model.model, self.data, result.q)
                seen = np.isfinite(targets).all(axis=1)
                for k in np.flatnonzero(seen):
                    frame = self.data.oMi[self.points.joint_ids[k]]
                    total[k] += frame.rotation.T @ (targets[k] - frame.translation)
                    count[k] += 1
            seen = count > 0
            self.points.offsets[seen] = total[seen] / count[seen, None]
        self.reset()
        return np.linalg.norm(self.points.offsets - start, axis=1)

    def marker_positions(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """(M, 3) world positions of the map's markers on the model at q."""
        pin.forwardKinematics(self.model.model, self.data, q)
        return self.points.positions(self.data)

    def initial_guess(self, targets: NDArray[np.float64],
                      valid: NDArray[np.bool_]) -> NDArray[np.float64]:
        """Rest posture with the pelvis placed by a heading-only Procrustes fit of the markers."""
        q = self.model.configuration(position=(0.0, 0.0, 0.0))
        model_pts = self.marker_positions(q)
        absolute = valid & (self.reference < 0)
        use = absolute if absolute.sum() >= 2 else valid
        a = model_pts[use]
        b = targets[use]
        ca, cb = a.mean(axis=0), b.mean(axis=0)
        h = (a - ca)[:, :2].T @ (b - cb)[:, :2]
        yaw = float(np.arctan2(h[0, 1] - h[1, 0], h[0, 0] + h[1, 1])) if len(a) >= 2 else 0.0
        c, s = np.cos(yaw), np.sin(yaw)
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        return self.model.configuration(position=tuple(cb - R @ ca), yaw=yaw)

    def _limit_step(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """Null-space step (nv,) away from joint limits and towards the rest posture."""
        st = self.settings
        z = np.zeros(self.model.nv)
        qa = q[7:]
        m = st.limit_margin * self._range
        za = -st.rest_gain * (qa - self.model.rest)
        za += st.limit_gain * np.maximum(0.0, m - (qa - self.model.lower))
        za -= st.limit_gain * np.maximum(0.0, m - (self.model.upper - qa))
        z[6:] = za
        return z

    def _collision_step(self) -> tuple[NDArray[np.float64], float]:
        """Null-space step (nv,) pushing close capsules apart, and the smallest clearance (m)."""
        st = self.settings
        z = np.zeros(self.model.nv)
        d, pa, pb = self.capsules.distances(self.data)
        close = d < st.collision_margin
        if np.any(close):
            pairs = self.capsules.pairs[close]
            n = pa[close] - pb[close]
            n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-9)
            Ja = self.capsules.point_jacobians(self.data, pairs[:, 0], pa[close])
            Jb = self.capsules.point_jacobians(self.data, pairs[:, 1], pb[close])
            grad = np.einsum('kiv,ki->kv', Ja - Jb, n)
            z += st.collision_gain * ((st.collision_margin - d[close])[:, None] * grad).sum(0)
        return z, float(d.min())

    def solve(self, targets: NDArray[np.float64]) -> IKResult:
        """Solve one frame; ``targets`` is (M, 3) in map order, NaN rows for missing markers."""
        st = self.settings
        targets = np.asarray(targets, dtype=float)
        M = len(self.points)
        if targets.shape != (M, 3):
            raise MarkerMapError(f'expected ({M}, 3) marker targets, got {targets.shape}')
        valid = np.isfinite(targets).all(axis=1)
        rel = self.reference >= 0
        valid[rel] &= valid[self.reference[rel]]
        n_valid = int(valid.sum())
        if n_valid < st.min_markers:
            q = self.q if self.q is not None else self.model.configuration()
            return IKResult(q.copy(), np.full(M, np.nan), float('nan'), n_valid, 0, True,
                            float('nan'))
        if self.q is None:
            q, iterations = self.initial_guess(targets, valid), st.initial_iterations
        else:
            q, iterations = self.q.copy(), st.iterations
        model, data = self.model.model, self.data
        active = self._active
        w = np.repeat(self.weights[valid], 3)
        lam2 = st.damping ** 2
        clearance = float('nan')
        z_collision = np.zeros(model.nv)
        err = np.zeros_like(targets)
        done = 0
        masks = self.points.masks[:, active]
        has_rel = bool(rel.any())
        for done in range(1, iterations + 1):
            pin.computeJointJacobians(model, data, q)
            p = self.points.positions(data)
            J = point_jacobians(data.J[:, active], p, masks)
            err = targets - p
            if has_rel:
                e_rel, J_rel = err.copy(), J.copy()
                e_rel[rel] -= err[self.reference[rel]]
                J_rel[rel] -= J[self.reference[rel]]
            else:
                e_rel, J_rel = err, J
            Jm = J_rel[valid].reshape(-1, len(active))
            em = e_rel[valid].reshape(-1)
            if done % 10 == 1:  # capsule test at the warm start (and every 10 steps)
                z_collision, clearance = self._collision_step()
            z = (self._limit_step(q) + z_collision)[active]
            JW = Jm.T * w
            A = JW @ Jm
            A.flat[::len(active) + 1] += lam2 + (em * w) @ em
            dq_active = z + _solve_spd(A, JW @ (em - Jm @ z))
            step = float(np.linalg.norm(dq_active))
            if step > st.max_step:
                dq_active *= st.max_step / step
            dq = np.zeros(model.nv)
            dq[active] = dq_active
            q = pin.integrate(model, q, dq)
            np.clip(q[7:], self.model.lower, self.model.upper, out=q[7:])
            if step < st.tolerance:
                break
        # residuals of the last linearisation point (at most one step behind the returned q)
        err[rel] -= np.where(valid[rel, None], err[self.reference[rel]], np.nan)
        residuals = np.where(valid, np.linalg.norm(err, axis=1), np.nan)
        self.q = q
        return IKResult(q.copy(), residuals, float(np.sqrt(np.nanmean(residuals ** 2))), n_valid,
                        done, False, clearance)
