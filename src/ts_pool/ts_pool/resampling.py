"""Uniform resampling of raw demonstrations, gap interpolation and rejection.

Every demonstration is put on a uniform grid ``t_k = k * dt`` (k = 0..N-1) counted from its first
observation. An object that is not seen for at most ``max_gap_s`` (between two sightings, or at
the start or end of the demonstration) is interpolated linearly (held at the ends); a longer gap
rejects the whole demonstration with :class:`DemonstrationRejected`, whose reason names the
object, the gap length and where it is.

Orientations are carried as the object's principal axis (local z axis of the quaternion, a unit
vector in world) with a continuous sign (:func:`continuous_axis`), interpolated component-wise and
renormalised.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .demonstration import RawDemonstration
from .errors import DemonstrationRejected, PoolError


@dataclass(frozen=True)
class ResampleConfig:
    """``dt`` grid step (s); ``max_gap_s`` longest interpolated gap (s); ``min_duration_s``."""

    dt: float = 0.05
    max_gap_s: float = 1.0
    min_duration_s: float = 0.2

    def __post_init__(self) -> None:
        if not (np.isfinite(self.dt) and self.dt > 0.0):
            raise PoolError(f'dt must be a positive number of seconds, got {self.dt}')
        if not (np.isfinite(self.max_gap_s) and self.max_gap_s >= 0.0):
            raise PoolError(f'max_gap_s must be >= 0 seconds, got {self.max_gap_s}')


@dataclass
class ResampledDemonstration:
    """A demonstration on the uniform grid: ``times`` (N,), per object ``positions`` (N, 3) and
    ``axes`` (N, 3) unit principal axes, all finite; ``salient`` and ``other`` roles."""

    index: int
    times: NDArray[np.float64]
    positions: dict[str, NDArray[np.float64]]
    axes: dict[str, NDArray[np.float64]]
    salient: str | None
    other: str | None = None


def principal_axis(quaternions: NDArray[np.float64]) -> NDArray[np.float64]:
    """Local z axis in world of quaternions (..., 4) as x, y, z, w -> (..., 3)."""
    x, y, z, w = (quaternions[..., i] for i in range(4))
    return np.stack(
        [2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)], axis=-1
    )


def continuous_axis(axes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Principal axes (N, 3) with a consistent sign: the axis is a line, so the first one is made
    to point upwards (z >= 0) and every next one to the side of its predecessor (dot >= 0). This
    undoes sign flips of an observer that only sees the object's long axis."""
    out = np.array(axes, dtype=float, copy=True)
    if out.size == 0:
        return out
    if out[0, 2] < 0:
        out[0] = -out[0]
    for k in range(1, len(out)):
        if float(out[k] @ out[k - 1]) < 0:
            out[k] = -out[k]
    return out


def _check_gaps(index: int, name: str, t: NDArray[np.float64], tv: NDArray[np.float64],
                max_gap: float) -> None:
    if tv.size == 0:
        raise DemonstrationRejected(index, f'object {name!r} is never seen')
    lead = tv[0] - t[0]
    if lead > max_gap + 1e-9:
        raise DemonstrationRejected(
            index, f'object {name!r} unseen for the first {lead:.3f} s (> max_gap_s {max_gap} s)'
        )
    trail = t[-1] - tv[-1]
    if trail > max_gap + 1e-9:
        raise DemonstrationRejected(
            index, f'object {name!r} unseen for the last {trail:.3f} s (> max_gap_s {max_gap} s)'
        )
    if tv.size > 1:
        gaps = np.diff(tv)
        k = int(np.argmax(gaps))
        if gaps[k] > max_gap + 1e-9:
            raise DemonstrationRejected(
                index,
                f'object {name!r} unseen for {gaps[k]:.3f} s from t={tv[k] - t[0]:.3f} s '
                f'(> max_gap_s {max_gap} s)',
            )


def resample(demo: RawDemonstration, config: ResampleConfig) -> ResampledDemonstration:
    """Put ``demo`` on the uniform grid of ``config`` (see module doc); raises on long gaps."""
    t = np.asarray(demo.times, dtype=float)
    if t.size < 2 or not np.all(np.diff(t) > 0):
        raise DemonstrationRejected(demo.index, f'needs >= 2 increasing time stamps, has {t.size}')
    if demo.start_s is not None and t[0] - demo.start_s > config.max_gap_s:
        raise DemonstrationRejected(
            demo.index, f'first frame {t[0] - demo.start_s:.2f} s after its start boundary '
            f'(> max_gap_s {config.max_gap_s} s): recorded from its middle on (a pool started '
            'or restarted inside it, or a producer skipped its first frames)')
    duration = float(t[-1] - t[0])
    if duration < config.min_duration_s:
        raise DemonstrationRejected(
            demo.index, f'lasts {duration:.3f} s (< min_duration_s {config.min_duration_s} s)'
        )
    n = int(np.floor(duration / config.dt + 1e-9)) + 1
    grid = np.arange(n) * config.dt
    tq = t[0] + grid
    positions: dict[str, NDArray[np.float64]] = {}
    axes: dict[str, NDArray[np.float64]] = {}
    for name in sorted(demo.positions):
        p = np.asarray(demo.positions[name], dtype=float)
        q = np.asarray(demo.orientations[name], dtype=float)
        valid = np.all(np.isfinite(p), axis=1) & np.all(np.isfinite(q), axis=1)
        tv = t[valid]
        _check_gaps(demo.index, name, t, tv, config.max_gap_s)
        a = continuous_axis(principal_axis(q[valid]))
        positions[name] = np.stack([np.interp(tq, tv, p[valid, i]) for i in range(3)], axis=1)
        ai = np.stack([np.interp(tq, tv, a[:, i]) for i in range(3)], axis=1)
        norm = np.linalg.norm(ai, axis=1, keepdims=True)
        axes[name] = ai / np.where(norm > 1e-12, norm, 1.0)
    return ResampledDemonstration(
        index=demo.index, times=grid, positions=positions, axes=axes, salient=demo.salient
    )
