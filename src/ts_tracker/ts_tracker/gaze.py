"""Gaze controller core: turn the head towards the salient object with bounded velocity (no ROS).

The robot "detects and then focuses on the most salient object in the scene" (paper V-A). The
desired pan/tilt put the target on the optical axis of the camera midpoint
(:func:`ts_tracker.head_kinematics.look_at`, clamped into the joint limits); the commanded
position moves towards it with a proportional rate that is clipped to the velocity bounds, so
the head never jumps. The output is the ``[pan, tilt]`` position command of
``/head_controller/commands``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ts_tracker.errors import ConfigError, HeadStateError
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, HeadGeometry, look_at


@dataclass(frozen=True)
class GazeConfig:
    """Velocity bounds (rad/s), proportional gain (1/s), dead band (rad), how long a target
    stays valid without a new observation (s), and the look-ahead: the target is aimed at where
    it will be ``lead_s`` later at its (exponentially smoothed, factor ``velocity_smoothing``)
    observed velocity, which compensates the tracking and control lag of a moving object."""

    max_pan_velocity: float = 1.2
    max_tilt_velocity: float = 0.9
    gain: float = 6.0
    deadband_rad: float = 0.004
    target_timeout_s: float = 1.5
    resync_rad: float = 0.3
    lead_s: float = 0.15
    velocity_smoothing: float = 0.5

    def __post_init__(self) -> None:
        if self.max_pan_velocity <= 0.0 or self.max_tilt_velocity <= 0.0 or self.gain <= 0.0:
            raise ConfigError('gaze velocities and gain must be > 0')
        if self.deadband_rad < 0.0 or self.target_timeout_s <= 0.0 or self.resync_rad <= 0.0:
            raise ConfigError('deadband_rad must be >= 0, target_timeout_s and resync_rad > 0')
        if self.lead_s < 0.0 or not 0.0 < self.velocity_smoothing <= 1.0:
            raise ConfigError('lead_s must be >= 0 and velocity_smoothing in (0, 1]')


class GazeController:
    """Keeps the commanded head position and steps it towards the current target."""

    def __init__(self, config: GazeConfig | None = None,
                 geometry: HeadGeometry = DEFAULT_GEOMETRY) -> None:
        self.config = config or GazeConfig()
        self.geometry = geometry
        self._command: tuple[float, float] | None = None
        self._measured: tuple[float, float] | None = None
        self._target: np.ndarray | None = None
        self._target_stamp = -math.inf
        self._target_arrival = -math.inf
        self._velocity = np.zeros(3)

    @property
    def command(self) -> tuple[float, float] | None:
        return self._command

    @property
    def target(self) -> np.ndarray | None:
        return None if self._target is None else self._target.copy()

    def set_head_state(self, pan: float, tilt: float) -> None:
        """Measured head joints; the command starts from (and re-syncs to) them."""
        if not (math.isfinite(pan) and math.isfinite(tilt)):
            raise HeadStateError(f'head state pan={pan}, tilt={tilt} is not finite')
        self._measured = (float(pan), float(tilt))
        if self._command is None:
            self._command = self.geometry.limits.clamp(pan, tilt)
        elif max(abs(pan - self._command[0]),
                 abs(tilt - self._command[1])) > self.config.resync_rad:
            # the head is far from what we commanded (moved by someone else, or lagging a lot)
            self._command = self.geometry.limits.clamp(pan, tilt)

    def set_target(self, stamp: float, point_world: ArrayLike,
                   arrival: float | None = None) -> None:
        """Position (3,) in world of the object to look at, observed at ``stamp`` (s); its
        velocity is estimated from consecutive observations. ``arrival`` is the clock of
        :meth:`step` (defaults to ``stamp``), used for the target timeout."""
        p = np.asarray(point_world, dtype=float).reshape(3)
        if not np.all(np.isfinite(p)):
            raise ValueError(f'gaze target {p} is not finite')
        if self._target is not None and 0.0 < stamp - self._target_stamp <= 0.5:
            v = (p - self._target) / (stamp - self._target_stamp)
            a = self.config.velocity_smoothing
            self._velocity = a * v + (1.0 - a) * self._velocity
        elif self._target is None or stamp - self._target_stamp > 0.5:
            self._velocity = np.zeros(3)
        self._target = p
        self._target_stamp = float(stamp)
        self._target_arrival = float(stamp if arrival is None else arrival)

    def clear_target(self) -> None:
        self._target = None
        self._velocity = np.zeros(3)

    def desired(self) -> tuple[float, float] | None:
        """Pan/tilt that centre the target, or None without a target."""
        if self._target is None:
            return None
        aim = self._target + self.config.lead_s * self._velocity
        return look_at(aim, self.geometry, clamp=True)

    def step(self, now: float, dt: float) -> tuple[float, float] | None:
        """Advance the command by ``dt`` s towards the target; None until a head state arrived.

        Without a (recent) target the command holds its position.
        """
        if self._command is None:
            return None
        if self._target is not None and now - self._target_arrival > self.config.target_timeout_s:
            self.clear_target()
        goal = self.desired()
        if goal is None:
            return self._command
        c = self.config
        pan, tilt = self._command
        new = []
        for value, target, vmax in ((pan, goal[0], c.max_pan_velocity),
                                    (tilt, goal[1], c.max_tilt_velocity)):
            error = target - value
            if abs(error) <= c.deadband_rad:
                new.append(value)
                continue
            rate = max(-vmax, min(vmax, c.gain * error))
            step = rate * dt
            new.append(target if abs(step) >= abs(error) else value + step)
        self._command = self.geometry.limits.clamp(new[0], new[1])
        return self._command
