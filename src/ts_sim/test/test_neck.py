"""The simulated neck follows commands within position and velocity limits."""

from __future__ import annotations

import math

import pytest

from ts_sim.neck import Neck
from ts_tracker.head_kinematics import HeadLimits


def test_velocity_limited_approach_then_hold() -> None:
    limits = HeadLimits()
    neck = Neck(limits, (0.0, 0.0))
    neck.command(0.8, 0.5)
    dt = 0.01
    pan_prev, tilt_prev = neck.pan, neck.tilt
    for _ in range(200):
        pan, tilt = neck.step(dt)
        assert abs(pan - pan_prev) <= limits.pan_velocity * dt + 1e-12
        assert abs(tilt - tilt_prev) <= limits.tilt_velocity * dt + 1e-12
        pan_prev, tilt_prev = pan, tilt
    assert neck.pan == pytest.approx(0.8) and neck.tilt == pytest.approx(0.5)
    assert neck.velocity == (0.0, 0.0)


def test_time_to_target_matches_velocity_limit() -> None:
    limits = HeadLimits(pan_velocity=1.0)
    neck = Neck(limits, (0.0, 0.3))
    neck.command(0.5, 0.3)
    steps = 0
    while abs(neck.pan - 0.5) > 1e-9:
        neck.step(0.01)
        steps += 1
    assert steps == 50


def test_commands_beyond_limits_are_clamped_and_nan_rejected() -> None:
    limits = HeadLimits()
    neck = Neck(limits, (0.0, 0.0))
    neck.command(5.0, -3.0)
    for _ in range(500):
        neck.step(0.01)
    assert neck.pan == limits.pan_max and neck.tilt == limits.tilt_min
    with pytest.raises(ValueError, match='finite'):
        neck.command(math.nan, 0.0)
