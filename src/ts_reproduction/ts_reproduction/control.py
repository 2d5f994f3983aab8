"""Kinematic whole-body control: resolved-rate motion control with null-space joint-limit
avoidance (paper section II, [12]).

At every step the hands are driven towards the next points of the task path:
  qdot = J# (x_{k+1} - y_k) / dt + (I - J# J) z,   z = -k_null grad H(q),
with J# the damped least-squares pseudo-inverse, H the joint-limit potential
H(q) = sum_i ((q_i - mid_i) / range_i)^2, velocities scaled to the URDF velocity limits and the
result clamped into the joint limits, so no joint is ever commanded beyond a limit. An
unreachable target leaves a residual that is reported, never a limit violation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ts_reproduction.robot import RobotModel


@dataclass(frozen=True)
class ControllerConfig:
    """Damping of the pseudo-inverse, null-space gain, number of IK iterations for a pose."""

    damping: float = 1e-3
    null_gain: float = 0.5
    ik_iterations: int = 200
    ik_tolerance: float = 1e-4


@dataclass
class Rollout:
    """Joint path q (T, n), hand path y (T, H, 3), pseudo-inverses J# (T, n, 3H), Jacobians
    (T, 3H, n) and the body capsule end points (T, C, 2, 3) in world."""

    q: NDArray[np.float64]
    y: NDArray[np.float64]
    pinv: NDArray[np.float64]
    jac: NDArray[np.float64]
    capsules: NDArray[np.float64]


def limit_potential_gradient(robot: RobotModel, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Gradient of H(q) = sum ((q - mid) / range)^2."""
    mid = 0.5 * (robot.lower + robot.upper)
    rng = robot.upper - robot.lower
    return 2.0 * (q - mid) / (rng * rng)


def _dls(J: NDArray[np.float64], damping: float) -> NDArray[np.float64]:
    JJt = J @ J.T
    return J.T @ np.linalg.solve(JJt + damping * np.eye(JJt.shape[0]), np.eye(JJt.shape[0]))


def _step(robot: RobotModel, q: NDArray[np.float64], y: NDArray[np.float64],
          J: NDArray[np.float64], target: NDArray[np.float64], dt: float,
          config: ControllerConfig) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    Jp = _dls(J, config.damping)
    qdot = Jp @ ((target - y) / dt)
    z = -config.null_gain * limit_potential_gradient(robot, q) * (robot.upper - robot.lower) ** 2
    qdot = qdot + z - Jp @ (J @ z)
    scale = np.max(np.abs(qdot) / robot.velocity_limit)
    if scale > 1.0:
        qdot = qdot / scale
    return robot.clip(q + qdot * dt), Jp


def track(robot: RobotModel, q0: NDArray[np.float64], path: NDArray[np.float64],
          hands: list[int], dt: float, config: ControllerConfig | None = None) -> Rollout:
    """Follow the task path (T, H, 3) of the hands ``hands`` from the posture q0."""
    config = config or ControllerConfig()
    T, H = path.shape[0], len(hands)
    n = robot.n_active
    qs = np.empty((T, n))
    ys = np.empty((T, H, 3))
    pinvs = np.empty((T, n, 3 * H))
    jacs = np.empty((T, 3 * H, n))
    caps = np.empty((T, len(robot.capsule_frames), 2, 3))
    q = robot.clip(np.asarray(q0, dtype=float))
    y, J = robot.kinematics(q, hands)
    for k in range(T):
        Jf = J.reshape(3 * H, n)
        qs[k], ys[k], jacs[k] = q, y, Jf
        caps[k] = robot.capsule_points()
        target = path[min(k + 1, T - 1)].reshape(-1)
        q, pinvs[k] = _step(robot, q, y.reshape(-1), Jf, target, dt, config)
        y, J = robot.kinematics(q, hands)
    return Rollout(q=qs, y=ys, pinv=pinvs, jac=jacs, capsules=caps)


def solve_ik(robot: RobotModel, q0: NDArray[np.float64], targets: NDArray[np.float64],
             hands: list[int], config: ControllerConfig | None = None
             ) -> tuple[NDArray[np.float64], float]:
    """Static pose: iterate the resolved-rate step towards fixed hand targets (H, 3).

    Returns the posture and the remaining position residual (m, max over the hands).
    """
    config = config or ControllerConfig()
    q = robot.clip(np.asarray(q0, dtype=float))
    goal = np.asarray(targets, dtype=float).reshape(-1)
    dt = 0.05
    residual = np.inf
    for _ in range(config.ik_iterations):
        y, J = robot.kinematics(q, hands)
        err = goal - y.reshape(-1)
        residual = float(np.max(np.linalg.norm(err.reshape(-1, 3), axis=1)))
        if residual < config.ik_tolerance:
            break
        step_target = y.reshape(-1) + np.clip(err, -0.05, 0.05)
        q, _ = _step(robot, q, y.reshape(-1), J.reshape(3 * len(hands), -1), step_target, dt,
                     config)
    return q, residual
