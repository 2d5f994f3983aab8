"""The simulated world over time: demonstrations on one timeline, the neck, the stereo views.

``Timeline`` strings the demonstrations of a scenario together: for each one a pause (objects at
their new placements, index -1), the shaking prelude (index -1) and the demonstration proper
(index j), and a final pause. ``SimWorld`` adds the pan/tilt neck and the two renderers; both
``scene_sim`` (live) and ``make_bags`` (offline) drive it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ts_sim.neck import Neck
from ts_sim.render import (
    COLOURS_BGR,
    Renderer,
    RenderResult,
    SceneObject,
    default_room,
    object_faces,
)
from ts_sim.scenario import Scenario
from ts_sim.teacher import SimDemonstration
from ts_tracker.camera_model import StereoRig
from ts_tracker.geometry import quaternion_to_matrix
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, HeadGeometry, camera_poses, rotation_z

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Segment:
    """A span of the timeline: [start_s, end_s), which demonstration, and what happens."""

    start_s: float
    end_s: float
    demo: int  # position in the demonstrations list
    kind: str  # 'pause', 'shake' or 'demo'

    @property
    def index(self) -> int:
        """The ``/demonstration/index`` value during this segment."""
        return self.demo if self.kind == 'demo' else -1


@dataclass(frozen=True)
class WorldState:
    """Objects at one time: positions (3,), quaternions (4,), yaw about the axis, and index."""

    time_s: float
    index: int
    salient: str
    positions: dict[str, Array]
    orientations: dict[str, Array]
    yaws: dict[str, float]


class Timeline:
    """Demonstrations laid out one after the other with pauses in between."""

    def __init__(self, scenario: Scenario, demonstrations: list[SimDemonstration]) -> None:
        if not demonstrations:
            raise ValueError('a timeline needs at least one demonstration')
        self.scenario = scenario
        self.demonstrations = demonstrations
        segments = []
        t = 0.0
        for j, demo in enumerate(demonstrations):
            dt = float(demo.times[1] - demo.times[0]) if demo.times.size > 1 else 0.0
            segments.append(Segment(t, t + scenario.pause_s, j, 'pause'))
            t += scenario.pause_s
            shake = demo.shake_duration_s
            segments.append(Segment(t, t + shake, j, 'shake'))
            t += shake
            segments.append(Segment(t, t + demo.duration_s + dt, j, 'demo'))
            t += demo.duration_s + dt
        segments.append(Segment(t, t + scenario.pause_s, len(demonstrations) - 1, 'pause'))
        self.segments = segments
        self.duration_s = t + scenario.pause_s

    def segment_at(self, t: float) -> Segment:
        for seg in self.segments:
            if t < seg.end_s:
                return seg
        return self.segments[-1]

    def demo_start_s(self, j: int) -> float:
        """Timeline time at which demonstration ``j`` proper (index j) begins."""
        return next(s.start_s for s in self.segments if s.kind == 'demo' and s.demo == j)

    def state_at(self, t: float) -> WorldState:
        """Object poses at timeline time ``t`` (linear interpolation between teacher samples)."""
        seg = self.segment_at(t)
        demo = self.demonstrations[seg.demo]
        last = seg is self.segments[-1]
        positions: dict[str, Array] = {}
        orientations: dict[str, Array] = {}
        for name in sorted(demo.positions):
            if seg.kind == 'pause' and last:
                p, q = demo.positions[name][-1], demo.orientations[name][-1]
            elif seg.kind == 'pause':
                p, q = demo.positions[name][0], demo.orientations[name][0]
            elif seg.kind == 'shake':
                local = t - seg.end_s  # negative, as the prelude times
                p = _interp(demo.prelude_times, demo.prelude_positions[name], local)
                q = _interp(demo.prelude_times, demo.prelude_orientations[name], local)
            else:
                local = t - seg.start_s
                p = _interp(demo.times, demo.positions[name], local)
                q = _interp(demo.times, demo.orientations[name], local)
            positions[name] = p
            orientations[name] = q / np.linalg.norm(q)
        return WorldState(t, seg.index, demo.salient, positions, orientations, dict(demo.yaws))


def _interp(times: Array, values: Array, t: float) -> Array:
    if times.size == 1 or t <= times[0]:
        return values[0].copy()
    if t >= times[-1]:
        return values[-1].copy()
    i = int(np.searchsorted(times, t, side='right')) - 1
    a = (t - times[i]) / (times[i + 1] - times[i])
    return (1.0 - a) * values[i] + a * values[i + 1]


def scene_objects(scenario: Scenario, state: WorldState) -> list[SceneObject]:
    """Drawable objects of a world state (rotation = axis tilt times the object's yaw)."""
    out = []
    for name, spec in sorted(scenario.objects.items()):
        rotation = quaternion_to_matrix(state.orientations[name]) @ rotation_z(
            state.yaws.get(name, 0.0)
        )
        out.append(
            SceneObject(
                name=name,
                faces=tuple(_faces(spec.shape, spec.size)),
                color_bgr=COLOURS_BGR.get(spec.color, (128, 128, 128)),
                rotation=rotation,
                position=np.asarray(state.positions[name], dtype=float),
            )
        )
    return out


_FACE_CACHE: dict[tuple[str, tuple[float, float, float]], list] = {}


def _faces(shape: str, size: tuple[float, float, float]) -> list:
    key = (shape, size)
    if key not in _FACE_CACHE:
        _FACE_CACHE[key] = object_faces(shape, size)
    return _FACE_CACHE[key]


class SimWorld:
    """Stereo head on its neck looking at the scenario's objects."""

    def __init__(
        self,
        scenario: Scenario,
        rig: StereoRig | None = None,
        geometry: HeadGeometry = DEFAULT_GEOMETRY,
        seed: int = 0,
        noise_sigma: float = 2.0,
        initial_head: tuple[float, float] = (0.0, 0.45),
    ) -> None:
        self.scenario = scenario
        self.rig = rig or StereoRig.default(baseline_m=geometry.baseline)
        self.geometry = geometry
        room_rng = np.random.default_rng(seed)
        room = default_room(room_rng, scenario.table_height)
        self.renderers = {
            'left': Renderer(self.rig.left, room, noise_sigma=noise_sigma, seed=seed + 2),
            'right': Renderer(self.rig.right, room, noise_sigma=noise_sigma, seed=seed + 3),
        }
        self.neck = Neck(geometry.limits, initial_head)
        self.noise_rng = np.random.default_rng(seed + 1)

    def render(self, state: WorldState, pan: float, tilt: float) -> dict[str, RenderResult]:
        """Left and right views of ``state`` with the head at (pan, tilt)."""
        poses = camera_poses(pan, tilt, self.geometry)
        objects = scene_objects(self.scenario, state)
        return {
            side: self.renderers[side].render(objects, poses[f'camera_{side}'], self.noise_rng)
            for side in ('left', 'right')
        }


def frame_times(duration_s: float, rate_hz: float) -> Array:
    """Frame times 0, 1/rate, ... strictly below ``duration_s``."""
    n = max(1, math.ceil(duration_s * rate_hz - 1e-9))
    return np.arange(n) / rate_hz
