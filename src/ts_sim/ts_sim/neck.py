"""The simulated pan/tilt neck: follows position commands within position and velocity limits.

The ros2_control forward-command convention: a command [pan, tilt] is a target position; the
neck moves towards it at no more than the joint velocity limit, and targets outside the position
limits are clamped into them.
"""

from __future__ import annotations

import math

from ts_tracker.head_kinematics import HeadLimits


class Neck:
    """Joint state (pan, tilt) in radians, integrated by :meth:`step`."""

    def __init__(self, limits: HeadLimits, initial: tuple[float, float] = (0.0, 0.45)) -> None:
        self.limits = limits
        self.pan, self.tilt = limits.clamp(*initial)
        self.target = (self.pan, self.tilt)
        self.velocity = (0.0, 0.0)

    def command(self, pan: float, tilt: float) -> None:
        """Set the target position; non-finite values raise ValueError, others are clamped."""
        if not (math.isfinite(pan) and math.isfinite(tilt)):
            raise ValueError(f'head command must be finite, got [{pan}, {tilt}]')
        self.target = self.limits.clamp(pan, tilt)

    def step(self, dt: float) -> tuple[float, float]:
        """Advance ``dt`` seconds towards the target; returns the new (pan, tilt)."""
        if dt <= 0.0:
            return self.pan, self.tilt
        new = []
        velocity = []
        for value, target, vmax in (
            (self.pan, self.target[0], self.limits.pan_velocity),
            (self.tilt, self.target[1], self.limits.tilt_velocity),
        ):
            delta = max(-vmax * dt, min(vmax * dt, target - value))
            new.append(value + delta)
            velocity.append(delta / dt)
        self.pan, self.tilt = self.limits.clamp(new[0], new[1])
        self.velocity = (velocity[0], velocity[1])
        return self.pan, self.tilt
