"""Synthetic stereo views of coloured cylinders, for tests and benchmarks (numpy/OpenCV).

Not part of the tracking path: a deliberately simple renderer (convex silhouettes of sampled
cylinder surfaces, flat colours, painter's order, Gaussian noise) that gives the tracker inputs
with an exactly known geometry. The realistic renderer of the bundled bags is ts_sim's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import numpy as np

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


def shaken_scene(t: float, shake_start: float = 0.5, shake_end: float = 1.5,
                 demo_start: float = 1.5) -> tuple[list[Cylinder], int]:
    """Red and blue cylinders on a table; red shaken from ``shake_start`` to ``shake_end``, then
    carried 20 cm to the side from ``demo_start`` for 1.5 s (demonstration 0)."""
    shake = 0.03 * np.sin(2 * np.pi * 2.5 * t) if shake_start <= t <= shake_end else 0.0
    s = min(max((t - demo_start) / 1.5, 0.0), 1.0)
    carry = 0.2 * (3 * s * s - 2 * s * s * s)
    index = 0 if demo_start <= t <= demo_start + 1.5 else -1
    return [Cylinder('red', (0.0, -0.1 + shake + carry, 0.8)),
            Cylinder('blue', (0.1, 0.3, 0.8))], index


def write_synthetic_bag(path, frames: int = 45, rate_hz: float = 15.0,
                        bad_frame: int | None = None, with_info: bool = True,
                        epoch_ns: int = 1_000_000_000_000, tilt: float = 0.3) -> None:
    """A small rosbag2 folder in the layout of the bundled bags (compressed stereo images,
    camera infos, head joint states, /demonstration/index, /sim/ground_truth) of
    :func:`shaken_scene`. ``bad_frame``: that frame's left image is half size."""
    from std_msgs.msg import Int32

    from ts_rosbag import BagWriter
    from ts_tracker import conversions as conv

    rig = StereoRig.default()
    with BagWriter(path) as bag:
        for side in ('left', 'right'):
            bag.add_topic(f'/stereo/{side}/image_raw/compressed',
                          'sensor_msgs/msg/CompressedImage', 'sensor')
            bag.add_topic(f'/stereo/{side}/camera_info', 'sensor_msgs/msg/CameraInfo', 'latched')
        bag.add_topic('/head/joint_states', 'sensor_msgs/msg/JointState', 'sensor')
        bag.add_topic('/demonstration/index', 'std_msgs/msg/Int32', 'latched')
        bag.add_topic('/sim/ground_truth', 'visualization_msgs/msg/MarkerArray', 'reliable')
        last_index = None
        for k in range(frames):
            t = k / rate_hz
            ns = epoch_ns + round(t * 1e9)
            scene, index = shaken_scene(t)
            left, right = render_pair(scene, 0.0, tilt, rig, seed=k)
            if k == bad_frame:
                left = left[: left.shape[0] // 2, : left.shape[1] // 2]
            if index != last_index:
                bag.write('/demonstration/index', ns, Int32(data=index))
                last_index = index
            if with_info:
                for side, camera in (('left', rig.left), ('right', rig.right)):
                    bag.write(f'/stereo/{side}/camera_info', ns,
                              conv.camera_to_camera_info(camera, f'camera_{side}', ns * 1e-9))
            bag.write('/head/joint_states', ns, conv.head_to_joint_state(ns * 1e-9, 0.0, tilt))
            for side, image in (('left', left), ('right', right)):
                bag.write(f'/stereo/{side}/image_raw/compressed', ns,
                          conv.bgr_to_compressed(image, ns * 1e-9, f'camera_{side}', 90))
            truth = {o.name: (np.array(o.centre), np.array([0.0, 0.0, 0.0, 1.0])) for o in scene}
            bag.write('/sim/ground_truth', ns, conv.observations_to_markers(ns * 1e-9, truth))
