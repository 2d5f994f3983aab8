"""Small rotation helpers shared by the tracker core (numpy only, no ROS).

Quaternions are (x, y, z, w). Object orientations follow docs/topics.md: the local z axis of the
rotation is the object's principal (long) axis; rotation about that axis is unobservable and is
set to the minimal rotation from world z.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def axis_to_quaternion(axis: Array) -> Array:
    """Minimal rotation (x, y, z, w) taking world z onto the unit vector ``axis`` (3,)."""
    a = np.asarray(axis, dtype=float)
    norm = float(np.linalg.norm(a))
    if not np.isfinite(norm) or norm == 0.0:
        return np.array([0.0, 0.0, 0.0, 1.0])
    a = a / norm
    # q = (z x a, 1 + z.a) normalised; z x a = (-a_y, a_x, 0).
    w = 1.0 + a[2]
    if w < 1e-9:  # axis = -z: half turn about x
        return np.array([1.0, 0.0, 0.0, 0.0])
    q = np.array([-a[1], a[0], 0.0, w])
    return q / np.linalg.norm(q)


def quaternion_to_axis(q: Array) -> Array:
    """Local z axis (3,) in the parent frame of the rotation ``q`` (x, y, z, w)."""
    x, y, z, w = (float(v) for v in np.asarray(q, dtype=float) / np.linalg.norm(q))
    return np.array([2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)])


def quaternion_to_matrix(q: Array) -> Array:
    """3x3 rotation matrix of the unit quaternion ``q`` (x, y, z, w)."""
    x, y, z, w = (float(v) for v in np.asarray(q, dtype=float) / np.linalg.norm(q))
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def axis_angle_deg(a: Array, b: Array, signed: bool = False) -> float:
    """Angle in degrees between two axes; unsigned axes (default) treat a and -a as equal."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    c = float(np.dot(a, b) / (np.linalg.norm(a) * np.linalg.norm(b)))
    if not signed:
        c = abs(c)
    return float(np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
