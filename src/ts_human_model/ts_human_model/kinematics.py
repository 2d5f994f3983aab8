"""Batched kinematics on a :class:`HumanModel`: world points, point Jacobians, capsule distances.

Pinocchio's ``computeJointJacobians`` fills ``data.J`` (6 x nv) with every joint's motion axis as a
spatial velocity at the world origin; the velocity of a world point p carried by a body is
v + w x p summed over the joints that support the body. Stacking this for many points at once
keeps the per-frame Python overhead small.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from .model import HumanModel


def point_jacobians(J: NDArray[np.float64], points: NDArray[np.float64],
                    masks: NDArray[np.float64]) -> NDArray[np.float64]:
    """(K, 3, nv) Jacobians of world points from the joint Jacobian J (6, nv) at the origin.

    Column-wise v_p = v + w x p, masked to the joints that support each point's body.
    """
    v, w = J[:3], J[3:]
    px, py, pz = points[:, 0:1], points[:, 1:2], points[:, 2:3]
    out = np.empty((len(points), 3, J.shape[1]))
    out[:, 0] = v[0] + w[1] * pz - w[2] * py
    out[:, 1] = v[1] + w[2] * px - w[0] * pz
    out[:, 2] = v[2] + w[0] * py - w[1] * px
    out *= masks[:, None, :]
    return out


def support_mask(model: HumanModel, segment: str) -> NDArray[np.bool_]:
    """Boolean (nv,) mask of the velocity indices that move ``segment``."""
    mask = np.zeros(model.nv, dtype=bool)
    jid = model.segment_joint[segment]
    for j in model.model.supports[jid]:
        if j == 0:
            continue
        joint = model.model.joints[j]
        mask[joint.idx_v:joint.idx_v + joint.nv] = True
    return mask


class PointSet:
    """Fixed points on body segments (marker landmarks, centres of mass, capsule ends).

    segments: one segment name per point; offsets: (K, 3) in the segment frames (m).
    """

    def __init__(self, model: HumanModel, segments: list[str],
                 offsets: NDArray[np.float64]) -> None:
        self.model = model
        self.segments = list(segments)
        self.joint_ids = [model.segment_joint[s] for s in segments]
        self.unique_joints = sorted(set(self.joint_ids))
        self.point_to_unique = np.array([self.unique_joints.index(j) for j in self.joint_ids],
                                        dtype=int)
        self.offsets = np.asarray(offsets, dtype=float).reshape(-1, 3)
        masks = {s: support_mask(model, s) for s in set(segments)}
        self.masks = np.array([masks[s] for s in segments], dtype=float).reshape(-1, model.nv)

    def __len__(self) -> int:
        return len(self.segments)

    def positions(self, data: pin.Data) -> NDArray[np.float64]:
        """(K, 3) world positions after forward kinematics on ``data``."""
        if not self.segments:
            return np.zeros((0, 3))
        oMi = data.oMi
        T = np.array([oMi[j].homogeneous for j in self.unique_joints])[self.point_to_unique]
        return np.einsum('kij,kj->ki', T[:, :3, :3], self.offsets) + T[:, :3, 3]

    def jacobians(self, data: pin.Data, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """(K, 3, nv) Jacobians of the world ``points`` after ``computeJointJacobians``."""
        return point_jacobians(data.J, points, self.masks)


def segment_distances(a0: NDArray[np.float64], a1: NDArray[np.float64], b0: NDArray[np.float64],
                      b1: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                       NDArray[np.float64]]:
    """Closest points between segment pairs a0-a1 and b0-b1 (each (P, 3)).

    Returns (distance (P,), point on a (P, 3), point on b (P, 3)); the clamped closed form of
    Ericson, Real-Time Collision Detection, section 5.1.9.
    """
    d1, d2, r = a1 - a0, b1 - b0, a0 - b0
    a = np.einsum('ij,ij->i', d1, d1)
    e = np.einsum('ij,ij->i', d2, d2)
    f = np.einsum('ij,ij->i', d2, r)
    c = np.einsum('ij,ij->i', d1, r)
    b = np.einsum('ij,ij->i', d1, d2)
    denom = a * e - b * b
    s = np.where(denom > 1e-12, np.clip((b * f - c * e) / np.where(denom > 1e-12, denom, 1.0),
                                        0.0, 1.0), 0.0)
    t = (b * s + f) / np.maximum(e, 1e-12)
    t_clamped = np.clip(t, 0.0, 1.0)
    s = np.where(t != t_clamped, np.clip((b * t_clamped - c) / np.maximum(a, 1e-12), 0.0, 1.0), s)
    pa = a0 + d1 * s[:, None]
    pb = b0 + d2 * t_clamped[:, None]
    return np.linalg.norm(pa - pb, axis=1), pa, pb


class CapsuleModel:
    """The capsule collision model (Fig. 4) and its self-collision pairs."""

    def __init__(self, model: HumanModel) -> None:
        caps = model.body.capsules
        self.model = model
        self.radii = np.array([c.radius for c in caps])
        self.segments = [c.segment for c in caps]
        self.ends = PointSet(model, [c.segment for c in caps] * 2,
                             np.array([c.p0 for c in caps] + [c.p1 for c in caps], dtype=float))
        self.pairs = np.array(model.collision_pairs, dtype=int).reshape(-1, 2)
        self.n = len(caps)

    def distances(self, data: pin.Data) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                 NDArray[np.float64]]:
        """Surface distance (m, negative = penetration) per pair and the closest axis points."""
        ends = self.ends.positions(data)
        p0, p1 = ends[:self.n], ends[self.n:]
        i, j = self.pairs[:, 0], self.pairs[:, 1]
        d, pa, pb = segment_distances(p0[i], p1[i], p0[j], p1[j])
        return d - self.radii[i] - self.radii[j], pa, pb

    def point_jacobians(self, data: pin.Data, capsule_index: NDArray[np.int_],
                        points: NDArray[np.float64]) -> NDArray[np.float64]:
        """(K, 3, nv) Jacobians of world points rigidly attached to the given capsules."""
        return point_jacobians(data.J, points, self.ends.masks[capsule_index])
