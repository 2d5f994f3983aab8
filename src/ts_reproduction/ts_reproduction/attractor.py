"""Attractor-based trajectory generation (paper section II, [11]).

A sparse sequence of task-space attractor vectors A (M, D) at the times ``tau`` (M,) is
interpolated linearly into an attractor signal a(t) that drives critically damped second-order
dynamics  x'' = omega^2 (a(t) - x) - 2 omega x'  from rest at x0. The discretisation
(semi-implicit Euler) is linear in x0 and A, so the whole task path is  X = p x0^T + G A  with
G (T, M) and p (T,) computed once; gradients with respect to A are exact.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ts_reproduction.errors import InputError


@dataclass(frozen=True)
class AttractorDynamics:
    """Linear map from (x0, attractors) to the task path on a grid of T steps of ``dt``."""

    dt: float
    tau: NDArray[np.float64]
    omega: float
    G: NDArray[np.float64]
    p: NDArray[np.float64]

    @property
    def n_steps(self) -> int:
        return int(self.G.shape[0])

    @property
    def n_attractors(self) -> int:
        return int(self.G.shape[1])

    def path(self, x0: NDArray[np.float64], A: NDArray[np.float64]) -> NDArray[np.float64]:
        """Task path (T, D) from the start x0 (D,) and the attractors A (M, D)."""
        return self.p[:, None] * np.asarray(x0)[None, :] + self.G @ A


def _simulate(signal: NDArray[np.float64], x0: float, dt: float, omega: float
              ) -> NDArray[np.float64]:
    T = signal.shape[0]
    out = np.empty((T, *signal.shape[1:]))
    x = np.full(signal.shape[1:], x0, dtype=float)
    v = np.zeros_like(x)
    out[0] = x
    for k in range(1, T):
        v = v + dt * (omega * omega * (signal[k - 1] - x) - 2.0 * omega * v)
        x = x + dt * v
        out[k] = x
    return out


def make_attractor_dynamics(n_steps: int, dt: float, n_attractors: int,
                            omega: float | None = None) -> AttractorDynamics:
    """Attractors evenly spread over the movement, the last one held over the final steps.

    ``omega`` (rad/s) defaults to 4 / (attractor spacing), fast enough to follow the attractor
    signal and slow enough to keep the path smooth.
    """
    if n_steps < 2 or n_attractors < 1 or dt <= 0:
        raise InputError(f'attractor dynamics need n_steps >= 2, n_attractors >= 1 and dt > 0 '
                         f'(got {n_steps}, {n_attractors}, {dt})')
    duration = (n_steps - 1) * dt
    tau = np.linspace(0.0, duration, n_attractors + 1)[1:]
    spacing = tau[0]
    omega = float(omega) if omega is not None else 4.0 / spacing
    if omega * dt > 1.0:
        omega = 1.0 / dt
    t = np.arange(n_steps) * dt
    # hat-function interpolation of the attractors; before tau[0] the first one is active
    Phi = np.zeros((n_steps, n_attractors))
    for k, tk in enumerate(t):
        if tk <= tau[0]:
            Phi[k, 0] = 1.0
        elif tk >= tau[-1]:
            Phi[k, -1] = 1.0
        else:
            j = int(np.searchsorted(tau, tk)) - 1
            w = (tk - tau[j]) / (tau[j + 1] - tau[j])
            Phi[k, j] = 1.0 - w
            Phi[k, j + 1] = w
    G = _simulate(Phi, 0.0, dt, omega)
    p = _simulate(np.zeros((n_steps, 1)), 1.0, dt, omega)[:, 0]
    return AttractorDynamics(dt=float(dt), tau=tau, omega=omega, G=G, p=p)
