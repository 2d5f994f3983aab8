"""The scripted teacher: object trajectories of demonstrations from a scenario (no rendering).

One demonstration is the motion through the scenario keyframes (phases are fractions of the
duration), preceded by a shaking phase (the teacher shakes the object that will move, which marks
it as salient, paper V-A). Every demonstration draws, from the given generator:

- new placements of all objects inside their regions (kept ``min_separation_m`` apart);
- which candidate of ``moving`` moves (with two candidates both occur in a run of >= 2 demos);
- a random non-linear, strictly monotonic time warp and a duration jitter;
- a uniform offset of up to ``jitter_m`` (x, y) on keyframes that ask for one;
- optional teacher noise (i.i.d. Gaussian, ``noise_m`` per axis) on the moving object.

Quaternions are (x, y, z, w) with the local z axis the object's principal axis, minimal rotation
from world z (the ``/tracker/objects`` convention of docs/topics.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import PchipInterpolator

from ts_sim.errors import ScenarioError
from ts_sim.scenario import Keyframe, Scenario

Array = NDArray[np.float64]
UPRIGHT = np.array([0.0, 0.0, 0.0, 1.0])


@dataclass
class SimDemonstration:
    """One generated demonstration.

    ``times`` (N,) run from 0 at the start of the demonstration proper (the segment marked by
    ``/demonstration/index``); ``positions`` / ``orientations`` hold every object's (N, 3) centre
    and (N, 4) quaternion on those times. The shaking phase that precedes it (the teacher shakes
    the salient object until the robot looks at it, then demonstrates, paper V-A) is
    ``prelude_times`` (M,) (negative, ending one sample before 0) with ``prelude_positions`` /
    ``prelude_orientations`` of the same objects.
    """

    index: int
    times: Array
    positions: dict[str, Array]
    orientations: dict[str, Array]
    salient: str
    moving: str
    prelude_times: Array
    prelude_positions: dict[str, Array]
    prelude_orientations: dict[str, Array]
    placements: dict[str, Array]
    yaws: dict[str, float]

    @property
    def duration_s(self) -> float:
        return float(self.times[-1])

    @property
    def shake_duration_s(self) -> float:
        return float(-self.prelude_times[0]) if self.prelude_times.size else 0.0


def time_warp(u: Array, coefficients: Array) -> Array:
    """Monotonic warp of the phase u in [0, 1]: w(u) = u + sum_k a_k sin(k pi u) / (k pi).

    w(0) = 0, w(1) = 1 and w'(u) = 1 + sum_k a_k cos(k pi u) > 0 while sum |a_k| < 1.
    """
    u = np.asarray(u, dtype=float)
    w = u.copy()
    for k, a in enumerate(coefficients, start=1):
        w = w + a * np.sin(k * math.pi * u) / (k * math.pi)
    return np.clip(w, 0.0, 1.0)


def draw_placements(
    scenario: Scenario, rng: np.random.Generator, moving: str
) -> tuple[dict[str, Array], dict[str, float]]:
    """Start positions (world, object centres) and yaws of every object for one demonstration."""
    first = scenario.keyframes[0]
    names = sorted(scenario.objects)
    for _ in range(500):
        positions: dict[str, Array] = {}
        for name in names:
            if name == moving and first.frame != 'start':
                continue
            spec = scenario.objects[name]
            (x0, x1), (y0, y1) = spec.region
            positions[name] = np.array(
                [rng.uniform(x0, x1), rng.uniform(y0, y1), scenario.rest_height(name)]
            )
        if moving not in positions:
            positions[moving] = _resolve(scenario, first, moving, positions, None)
            if first.jitter_m > 0.0:
                positions[moving][:2] += rng.uniform(-first.jitter_m, first.jitter_m, size=2)
        points = np.array([positions[n][:2] for n in names])
        gaps = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
        gaps[np.diag_indices(len(names))] = np.inf
        if gaps.min() >= scenario.min_separation_m:
            yaws = {
                n: math.radians(rng.uniform(*scenario.objects[n].yaw_range_deg)) for n in names
            }
            return positions, yaws
    raise ScenarioError(
        f'scenario {scenario.name!r}: could not place the objects {scenario.min_separation_m} m '
        'apart inside their regions; widen the regions or lower min_separation_m'
    )


def _resolve(
    scenario: Scenario,
    keyframe: Keyframe,
    moving: str,
    placements: dict[str, Array],
    start: Array | None,
) -> Array:
    """World position of a keyframe for this demonstration's placements."""
    frame = keyframe.frame
    offset = np.array(keyframe.position, dtype=float)
    if frame == 'world':
        return offset
    if frame == 'start':
        if start is None:
            raise ScenarioError(f'scenario {scenario.name!r}: frame start needs a start position')
        return start + offset
    reference = scenario.other(moving) if frame == 'other' else frame
    if reference == moving:
        raise ScenarioError(
            f'scenario {scenario.name!r}: keyframe frame {frame!r} is the moving object'
        )
    return placements[reference] + offset


def choose_moving(scenario: Scenario, rng: np.random.Generator, n: int) -> list[str]:
    """Which object moves in each of ``n`` demonstrations (both candidates occur if n >= 2)."""
    candidates = list(scenario.moving)
    choice = [candidates[int(rng.integers(len(candidates)))] for _ in range(n)]
    if len(candidates) > 1 and n >= 2 and len(set(choice)) == 1:
        flip = int(rng.integers(n))
        others = [c for c in candidates if c != choice[flip]]
        choice[flip] = others[int(rng.integers(len(others)))]
    return choice


def generate_demonstrations(
    scenario: Scenario,
    rng: np.random.Generator,
    n_demonstrations: int | None = None,
    noise_m: float = 0.0,
    time_warp: bool = True,
    rate_hz: float | None = None,
) -> list[SimDemonstration]:
    """Demonstrations of ``scenario`` sampled at ``rate_hz`` (default: the scenario's rate)."""
    n = scenario.n_demonstrations if n_demonstrations is None else int(n_demonstrations)
    if n < 1:
        raise ScenarioError(f'n_demonstrations must be >= 1, got {n_demonstrations}')
    if not math.isfinite(noise_m) or noise_m < 0.0:
        raise ScenarioError(f'noise_m must be a finite number >= 0, got {noise_m}')
    rate = scenario.rate_hz if rate_hz is None else float(rate_hz)
    if not math.isfinite(rate) or rate <= 0.0:
        raise ScenarioError(f'rate_hz must be positive, got {rate_hz}')
    movers = choose_moving(scenario, rng, n)
    return [
        _demonstration(scenario, rng, j, movers[j], noise_m, time_warp, rate) for j in range(n)
    ]


def _demonstration(
    scenario: Scenario,
    rng: np.random.Generator,
    index: int,
    moving: str,
    noise_m: float,
    warped: bool,
    rate: float,
) -> SimDemonstration:
    placements, yaws = draw_placements(scenario, rng, moving)
    start = placements[moving]
    motion_s = scenario.duration_s
    coefficients = np.zeros(3)
    if warped:
        motion_s *= 1.0 + rng.uniform(-scenario.duration_jitter, scenario.duration_jitter)
        coefficients = rng.uniform(-scenario.warp_strength, scenario.warp_strength, size=3)
    dt = 1.0 / rate
    n_samples = max(2, round(motion_s * rate) + 1)
    times = np.arange(n_samples) * dt

    # Keyframes in world for this demonstration's placements, with the teacher's imprecision.
    kf_t = np.array([k.t for k in scenario.keyframes])
    kf_p = np.array([_resolve(scenario, k, moving, placements, start) for k in scenario.keyframes])
    kf_p[0] = start
    for i, k in enumerate(scenario.keyframes):
        if k.jitter_m > 0.0 and i > 0:
            kf_p[i, :2] += rng.uniform(-k.jitter_m, k.jitter_m, size=2)
    kf_tilt = np.radians([k.tilt_deg for k in scenario.keyframes])
    path = PchipInterpolator(kf_t, kf_p, axis=0)
    tilt_path = PchipInterpolator(kf_t, kf_tilt)
    u = times / times[-1]
    phase = time_warp(u, coefficients) if warped else u
    position = path(phase)
    tilt = tilt_path(phase)
    if noise_m > 0.0:
        position = position + rng.normal(0.0, noise_m, size=position.shape)

    # Shaking phase before the demonstration: a sin^2-windowed lateral and upward oscillation
    # of the salient object with a wobble of its axis, at its start pose.
    shake = scenario.shake
    shake_s = shake.duration_s * (rng.uniform(0.9, 1.1) if warped else 1.0)
    m = round(shake_s * rate)
    prelude_times = (np.arange(m) - m) * dt
    ts = prelude_times - prelude_times[0] if m else prelude_times
    shake_position = np.repeat(position[:1], m, axis=0)
    shake_tilt = np.full(m, tilt[0])
    if m:
        window = np.sin(math.pi * ts / (m * dt)) ** 2
        w = 2.0 * math.pi * shake.frequency_hz * ts + (rng.uniform(0, 2 * math.pi) if warped else 0)
        amplitude = shake.amplitude_m * (rng.uniform(0.85, 1.15) if warped else 1.0)
        shake_position[:, 1] += amplitude * window * np.sin(w)
        shake_position[:, 2] += 0.3 * amplitude * window * np.abs(np.sin(w))
        shake_tilt = shake_tilt + math.radians(shake.wobble_deg) * window * np.sin(w + 1.0)

    axis = np.array(scenario.tilt_axis)
    positions: dict[str, Array] = {}
    orientations: dict[str, Array] = {}
    prelude_positions: dict[str, Array] = {}
    prelude_orientations: dict[str, Array] = {}
    for name in sorted(scenario.objects):
        if name == moving:
            positions[name] = position
            orientations[name] = _quaternions(axis, tilt)
            prelude_positions[name] = shake_position
            prelude_orientations[name] = _quaternions(axis, shake_tilt)
        else:
            positions[name] = np.repeat(placements[name][None, :], n_samples, axis=0)
            orientations[name] = np.repeat(UPRIGHT[None, :], n_samples, axis=0)
            prelude_positions[name] = np.repeat(placements[name][None, :], m, axis=0)
            prelude_orientations[name] = np.repeat(UPRIGHT[None, :], m, axis=0)
    return SimDemonstration(
        index=index,
        times=times,
        positions=positions,
        orientations=orientations,
        salient=moving,
        moving=moving,
        prelude_times=prelude_times,
        prelude_positions=prelude_positions,
        prelude_orientations=prelude_orientations,
        placements={k: v.copy() for k, v in placements.items()},
        yaws=yaws,
    )


def _quaternions(axis: Array, tilt: Array) -> Array:
    """(N, 4) quaternions of world z tilted by ``tilt`` (N,) about ``axis``.

    Vectorised form of ``ts_tracker.geometry.axis_to_quaternion`` (minimal rotation from z).
    """
    if tilt.size == 0:
        return np.zeros((0, 4))
    z = np.array([0.0, 0.0, 1.0])
    c, s = np.cos(tilt)[:, None], np.sin(tilt)[:, None]
    a = z * c + np.cross(axis, z) * s + axis * np.dot(axis, z) * (1.0 - c)  # Rodrigues
    q = np.column_stack([-a[:, 1], a[:, 0], np.zeros(len(a)), 1.0 + a[:, 2]])
    flipped = q[:, 3] < 1e-9
    q[flipped] = (1.0, 0.0, 0.0, 0.0)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


