"""Gaze controller core: bounded velocity, convergence, hold without target, limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ts_tracker.errors import ConfigError, HeadStateError
from ts_tracker.gaze import GazeConfig, GazeController
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, gaze_error


def simulate(controller: GazeController, target, seconds: float, dt: float = 1 / 30):
    pan, tilt = 0.0, 0.3
    controller.set_head_state(pan, tilt)
    trace = []
    for k in range(round(seconds / dt)):
        t = k * dt
        controller.set_target(t, target(t) if callable(target) else target)
        command = controller.step(t, dt)
        trace.append((t, *command))
        pan, tilt = command  # an ideal neck follows the position command
        controller.set_head_state(pan, tilt)
    return np.array(trace)


def test_converges_within_2_degrees_in_1_s_with_bounded_velocity() -> None:
    controller = GazeController()
    target = np.array([0.2, 0.45, 0.8])
    trace = simulate(controller, target, 1.0)
    _, pan, tilt = trace[-1]
    assert math.degrees(gaze_error(target, pan, tilt, DEFAULT_GEOMETRY)) < 2.0
    rates = np.abs(np.diff(trace[:, 1:], axis=0)) * 30
    assert rates[:, 0].max() <= GazeConfig().max_pan_velocity + 1e-9
    assert rates[:, 1].max() <= GazeConfig().max_tilt_velocity + 1e-9


def test_follows_a_moving_target() -> None:
    def target(t: float) -> np.ndarray:
        return np.array([0.1, -0.2 + 0.15 * t, 0.8 + 0.05 * math.sin(2 * t)])

    trace = simulate(GazeController(), target, 3.0)
    errors = [math.degrees(gaze_error(target(t), p, q)) for t, p, q in trace if t > 1.0]
    assert max(errors) < 2.0


def test_holds_without_target_and_returns_none_before_a_head_state() -> None:
    controller = GazeController()
    assert controller.step(0.0, 0.1) is None
    controller.set_head_state(0.1, 0.2)
    assert controller.step(0.0, 0.1) == (0.1, 0.2)
    controller.set_target(0.0, [0.3, 0.2, 0.8])
    moved = controller.step(0.1, 0.1)
    assert moved != (0.1, 0.2)
    assert controller.step(5.0, 0.1) == moved  # target timed out: hold


def test_commands_stay_within_joint_limits() -> None:
    trace = simulate(GazeController(), np.array([-0.5, 3.0, 0.8]), 3.0)  # far to the left
    assert trace[:, 1].max() <= DEFAULT_GEOMETRY.limits.pan_max + 1e-12


def test_bad_input() -> None:
    controller = GazeController()
    with pytest.raises(HeadStateError):
        controller.set_head_state(math.nan, 0.0)
    with pytest.raises(ValueError):
        controller.set_target(0.0, [math.nan, 0, 0])
    with pytest.raises(ConfigError):
        GazeConfig(gain=0.0)


def test_look_ahead_reduces_the_lag_behind_a_moving_target() -> None:
    def target(t: float) -> np.ndarray:
        return np.array([0.1, -0.3 + 0.2 * t, 0.8])  # 0.2 m/s sideways

    lagging = []
    for lead in (0.0, 0.15):
        trace = simulate(GazeController(GazeConfig(lead_s=lead)), target, 3.0)
        lagging.append(np.mean([math.degrees(gaze_error(target(t), p, q))
                                for t, p, q in trace if t > 1.5]))
    assert lagging[1] < 0.5 * lagging[0]
