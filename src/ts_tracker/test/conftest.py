"""Test helpers of ts_tracker: a small silhouette renderer of coloured cylinders (no ts_sim)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import pytest

from ts_tracker.camera_model import StereoRig, invert_transform, transform_points
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, camera_poses

BGR = {'red': (30, 30, 220), 'green': (40, 200, 40), 'blue': (220, 80, 30),
       'yellow': (30, 220, 230)}


@dataclass(frozen=True)
class Cylinder:
    name: str
    centre: tuple[float, float, float]
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    radius: float = 0.03
    height: float = 0.12


def _surface(c: Cylinder, n: int = 72) -> np.ndarray:
    a = np.asarray(c.axis, float) / np.linalg.norm(c.axis)
    u = np.cross(a, [1.0, 0, 0] if abs(a[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = c.radius * (np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * v)
    ends = [np.asarray(c.centre) + s * 0.5 * c.height * a for s in (-1, 1)]
    return np.vstack([ring + e for e in ends])


def render_pair(
    objects: Sequence[Cylinder], pan: float = 0.0, tilt: float = 0.0,
    rig: StereoRig | None = None, noise: float = 2.0, seed: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """Left and right BGR images of the cylinders (convex silhouettes, painter's order)."""
    rig = rig or StereoRig.default()
    poses = camera_poses(pan, tilt, DEFAULT_GEOMETRY)
    rng = np.random.default_rng(seed)
    images = []
    for camera, frame in ((rig.left, 'camera_left'), (rig.right, 'camera_right')):
        image = np.full((camera.height, camera.width, 3), 120, np.uint8)
        T = invert_transform(poses[frame])
        depth = [transform_points(T, np.asarray(o.centre)[None])[0, 2] for o in objects]
        for k in np.argsort(depth)[::-1]:
            points = transform_points(T, _surface(objects[k]))
            if np.any(points[:, 2] <= 0.05):
                continue
            uv = camera.project_raw(points)
            hull = cv2.convexHull(np.round(uv * 16).astype(np.int32))
            cv2.fillConvexPoly(image, hull, BGR[objects[k].name], lineType=cv2.LINE_AA, shift=4)
        if noise > 0:
            image = np.clip(image + rng.normal(0, noise, image.shape), 0, 255).astype(np.uint8)
        images.append(image)
    return images[0], images[1]


@pytest.fixture
def render() -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    return render_pair


@pytest.fixture
def cylinder() -> type[Cylinder]:
    return Cylinder
