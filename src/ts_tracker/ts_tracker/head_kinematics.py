"""Kinematics of the pan/tilt stereo head (numpy only, no ROS).

Chain (docs/topics.md): ``world -> head_base -> head (pan, tilt) -> camera_left / camera_right``.

- ``world``: x towards the teacher, z up (as in the paper). The robot stands at negative x and
  looks along +x at a table whose objects are 0.8-1.5 m away.
- ``head_base``: fixed in world at ``HeadGeometry.base_position``, rotated by ``base_yaw`` about
  z; the pan axis is its z axis.
- ``head``: ``Trans(0, 0, neck_height) * Rz(pan) * Ry(tilt)``; x forward, y left, z up.
  Positive pan turns the head to its left (+y); positive tilt pitches it DOWN (right-hand rule
  about y).
- ``camera_left`` / ``camera_right``: optical frames (z forward, x right, y down) at
  ``(camera_forward, +-baseline / 2, camera_up)`` in ``head``; the left camera is at +y.

All transforms are 4x4 homogeneous matrices ``T_parent_child`` (the pose of the child in the
parent, mapping child coordinates to parent coordinates).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ts_tracker.errors import ConfigError

Array = NDArray[np.float64]

JOINT_NAMES: tuple[str, str] = ('head_pan', 'head_tilt')
WORLD_FRAME = 'world'
HEAD_BASE_FRAME = 'head_base'
HEAD_FRAME = 'head'
CAMERA_FRAMES: tuple[str, str] = ('camera_left', 'camera_right')

# Optical frame axes in head coordinates: x_opt = -y_head, y_opt = -z_head, z_opt = x_head.
R_HEAD_OPTICAL: Array = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])


def rotation_x(angle: float) -> Array:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rotation_y(angle: float) -> Array:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_z(angle: float) -> Array:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def homogeneous(R: ArrayLike | None = None, t: ArrayLike | None = None) -> Array:
    """4x4 transform from a rotation (3x3) and a translation (3,)."""
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = np.asarray(R, dtype=float)
    if t is not None:
        T[:3, 3] = np.asarray(t, dtype=float)
    return T


@dataclass(frozen=True)
class HeadLimits:
    """Joint position (rad) and velocity (rad/s) limits of pan and tilt."""

    pan_min: float = -1.0
    pan_max: float = 1.0
    tilt_min: float = -0.35
    tilt_max: float = 0.9
    pan_velocity: float = 2.0
    tilt_velocity: float = 1.5

    def __post_init__(self) -> None:
        values = (self.pan_min, self.pan_max, self.tilt_min, self.tilt_max, self.pan_velocity,
                  self.tilt_velocity)
        if not (all(math.isfinite(v) for v in values) and self.pan_min < self.pan_max
                and self.tilt_min < self.tilt_max and self.pan_velocity > 0.0
                and self.tilt_velocity > 0.0):
            raise ConfigError(
                f'head limits need pan_min < pan_max, tilt_min < tilt_max and velocities > 0, '
                f'got pan {self.pan_min}..{self.pan_max}, tilt {self.tilt_min}..'
                f'{self.tilt_max}, velocities {self.pan_velocity}, {self.tilt_velocity}')

    def clamp(self, pan: float, tilt: float) -> tuple[float, float]:
        """Pan and tilt clamped into the position limits."""
        return (
            float(min(max(pan, self.pan_min), self.pan_max)),
            float(min(max(tilt, self.tilt_min), self.tilt_max)),
        )

    def within(self, pan: float, tilt: float, tolerance: float = 1e-9) -> bool:
        return (
            self.pan_min - tolerance <= pan <= self.pan_max + tolerance
            and self.tilt_min - tolerance <= tilt <= self.tilt_max + tolerance
        )


@dataclass(frozen=True)
class HeadGeometry:
    """Placement of the head in world and the offsets along the chain (metres, radians)."""

    base_position: tuple[float, float, float] = (-1.0, 0.0, 1.2)
    base_yaw: float = 0.0
    neck_height: float = 0.08
    camera_forward: float = 0.06
    camera_up: float = 0.04
    baseline: float = 0.1
    limits: HeadLimits = field(default_factory=HeadLimits)

    def T_world_head_base(self) -> Array:
        return homogeneous(rotation_z(self.base_yaw), self.base_position)

    def T_head_base_head(self, pan: float, tilt: float) -> Array:
        return homogeneous(rotation_z(pan) @ rotation_y(tilt), (0.0, 0.0, self.neck_height))

    def T_head_camera(self, side: str) -> Array:
        """Pose of ``camera_left`` or ``camera_right`` (``side`` 'left'/'right') in ``head``."""
        if side not in ('left', 'right'):
            raise ValueError(f"camera side must be 'left' or 'right', got {side!r}")
        y = 0.5 * self.baseline if side == 'left' else -0.5 * self.baseline
        return homogeneous(R_HEAD_OPTICAL, (self.camera_forward, y, self.camera_up))

    def T_world_head(self, pan: float, tilt: float) -> Array:
        return self.T_world_head_base() @ self.T_head_base_head(pan, tilt)


DEFAULT_GEOMETRY = HeadGeometry()


def camera_poses(
    pan: float, tilt: float, geometry: HeadGeometry = DEFAULT_GEOMETRY
) -> dict[str, Array]:
    """Poses (4x4) of ``camera_left`` and ``camera_right`` optical frames in ``world``."""
    T_world_head = geometry.T_world_head(pan, tilt)
    return {
        'camera_left': T_world_head @ geometry.T_head_camera('left'),
        'camera_right': T_world_head @ geometry.T_head_camera('right'),
    }


def frame_transforms(
    pan: float, tilt: float, geometry: HeadGeometry = DEFAULT_GEOMETRY
) -> dict[tuple[str, str], Array]:
    """Every edge of the chain as ``{(parent, child): T_parent_child}`` (e.g. for TF)."""
    return {
        (WORLD_FRAME, HEAD_BASE_FRAME): geometry.T_world_head_base(),
        (HEAD_BASE_FRAME, HEAD_FRAME): geometry.T_head_base_head(pan, tilt),
        (HEAD_FRAME, 'camera_left'): geometry.T_head_camera('left'),
        (HEAD_FRAME, 'camera_right'): geometry.T_head_camera('right'),
    }


def look_at(
    point_world: ArrayLike, geometry: HeadGeometry = DEFAULT_GEOMETRY, clamp: bool = True
) -> tuple[float, float]:
    """Pan and tilt that put ``point_world`` on the optical axis of the camera midpoint.

    The point between the two cameras sits ``camera_up`` above the tilt axis and looks along the
    head's x axis, so the tilt solves ``sin(tilt + phi) * r = camera_up`` in the vertical plane
    through the point (r, phi: distance and elevation of the point from the tilt axis).
    Clamped into the joint limits unless ``clamp`` is False.
    """
    p = np.asarray(point_world, dtype=float).reshape(3)
    T_base_world = np.linalg.inv(geometry.T_world_head_base())
    q = T_base_world[:3, :3] @ p + T_base_world[:3, 3] - np.array([0, 0, geometry.neck_height])
    pan = math.atan2(q[1], q[0])
    rho = math.hypot(q[0], q[1])
    h = q[2]
    r = math.hypot(rho, h)
    phi = math.atan2(h, rho)
    ratio = geometry.camera_up / r if r > 0.0 else 0.0
    tilt = math.asin(max(-1.0, min(1.0, ratio))) - phi
    if clamp:
        return geometry.limits.clamp(pan, tilt)
    return float(pan), float(tilt)


def gaze_error(
    point_world: ArrayLike, pan: float, tilt: float, geometry: HeadGeometry = DEFAULT_GEOMETRY
) -> float:
    """Angle (rad) between the head's viewing direction and the direction to ``point_world``.

    Measured at the camera midpoint, the viewing direction being the head's x axis.
    """
    T = geometry.T_world_head(pan, tilt)
    centre = T[:3, :3] @ np.array([geometry.camera_forward, 0.0, geometry.camera_up]) + T[:3, 3]
    d = np.asarray(point_world, dtype=float).reshape(3) - centre
    axis = T[:3, 0]
    # atan2 of sine and cosine: acos near 1 resolves no angle below 1.5e-8 rad
    return float(math.atan2(float(np.linalg.norm(np.cross(d, axis))), float(np.dot(d, axis))))
