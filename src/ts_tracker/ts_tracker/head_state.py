"""Head joint states over time, interpolated at image time stamps (numpy only, no ROS)."""

from __future__ import annotations

import bisect
import math
from collections import deque

from ts_tracker.errors import ConfigError, HeadStateError

# a stamp this close to a head state's is that state's (stamps from the same clock)
_SAME_STAMP_S = 1e-9


class HeadStateBuffer:
    """Recent (t, pan, tilt) samples; :meth:`at` interpolates linearly at a time stamp.

    A stamp before the first or after the last sample is answered with the nearest sample if it
    is at most ``max_extrapolation_s`` away and the head stands still there (the two samples at
    that end give the speed); otherwise HeadStateError is raised. A wrong head pose moves every
    object in ``world``, 10 cm at 1 m for 0.1 rad, and a saliency estimator reads that as the
    objects being moved (a live tracker whose head states matched after its images once made
    the wrong object salient, docs/robustness.md), so a pair with an uncertain head pose is
    better dropped than tracked:

    - holding the nearest sample must err by at most ``max_error_rad`` (its speed times the time
      to it), and with one sample the speed is not known;
    - between two samples, where the head's speed changes around them (the slopes of the
      neighbouring intervals), constant acceleration puts the true pose
      ``|delta slope| h^2 / (4 (h + h_neighbour))`` off the interpolation line at the middle of
      the interval of length h: at most ``max_error_rad``. This holds the regular intervals of a
      smooth movement and refuses a gap of lost samples across a start or a stop (head states
      at 0 and 0.1 s around a 2 rad/s turn that stops at 0.067 s: 0.03 rad).

    :meth:`settled` says when the answer can no longer change: an interval the head moved over
    is judged with the one after it, so a caller that waits for a pair's head state waits for
    that sample too.
    """

    def __init__(self, horizon_s: float = 2.0, max_extrapolation_s: float = 0.1,
                 max_error_rad: float = 0.002) -> None:
        if not (math.isfinite(max_extrapolation_s) and max_extrapolation_s >= 0.0
                and math.isfinite(max_error_rad) and max_error_rad >= 0.0):
            raise ConfigError(f'max_head_extrapolation_s and max_head_error_rad must be finite '
                              f'and >= 0, got {max_extrapolation_s}, {max_error_rad}')
        self.horizon_s = float(horizon_s)
        self.max_extrapolation_s = float(max_extrapolation_s)
        self.max_error_rad = float(max_error_rad)
        self._t: deque[float] = deque()
        self._pan: deque[float] = deque()
        self._tilt: deque[float] = deque()

    def __len__(self) -> int:
        return len(self._t)

    def add(self, t: float, pan: float, tilt: float) -> None:
        """Add a sample; NaN values raise HeadStateError; out-of-order samples are re-sorted."""
        if not all(math.isfinite(v) for v in (t, pan, tilt)):
            raise HeadStateError(f'head state (t={t}, pan={pan}, tilt={tilt}) is not finite')
        if self._t and t < self._t[-1]:
            # re-sorted; a state at a stamp already held replaces it (no zero-length interval)
            items = sorted([*((s, p, q) for s, p, q in zip(self._t, self._pan, self._tilt,
                                                          strict=True) if s != t),
                            (t, pan, tilt)])
            self._t, self._pan, self._tilt = (deque(v) for v in zip(*items, strict=True))
        elif self._t and t == self._t[-1]:
            self._pan[-1], self._tilt[-1] = pan, tilt
        else:
            self._t.append(t)
            self._pan.append(pan)
            self._tilt.append(tilt)
        while len(self._t) > 2 and self._t[-1] - self._t[0] > self.horizon_s:
            self._t.popleft()
            self._pan.popleft()
            self._tilt.popleft()

    def settled(self, t: float) -> bool:
        """Whether :meth:`at` ``(t)`` is final: ``t`` is no later than the newest sample, and
        where the head moved over the interval around ``t``, a sample after it has come (the
        interval is judged with the next one)."""
        ts = self._t
        if not ts or t > ts[-1] + _SAME_STAMP_S:
            return False
        i = bisect.bisect_left(ts, t - _SAME_STAMP_S)
        if i == 0 or abs(ts[i] - t) <= _SAME_STAMP_S:
            return True
        return i + 1 < len(ts) or self._change(i - 1, i) <= self.max_error_rad

    def at(self, t: float) -> tuple[float, float]:
        """(pan, tilt) at time ``t`` (seconds)."""
        if not self._t:
            raise HeadStateError('no head joint state received yet')
        ts = self._t
        if t <= ts[0] or t >= ts[-1]:
            k = 0 if t <= ts[0] else len(ts) - 1
            away = abs(t - ts[k])
            if away > self.max_extrapolation_s:
                raise HeadStateError(
                    f'no head joint state within {self.max_extrapolation_s} s of t={t:.3f} '
                    f'(have {ts[0]:.3f}..{ts[-1]:.3f})'
                )
            if away > _SAME_STAMP_S:
                self._check_hold(k, t, away)
            return self._pan[k], self._tilt[k]
        i = bisect.bisect_right(ts, t)
        t0, t1 = ts[i - 1], ts[i]
        if t - t0 <= _SAME_STAMP_S:  # the state at the image's stamp (a simulated head)
            return self._pan[i - 1], self._tilt[i - 1]
        error = self._interpolation_error(i)
        if error > self.max_error_rad:
            why = ('no state around them tells how' if math.isinf(error) else
                   f'its speed changes around them, the interpolation may be {error:.4f} rad '
                   f'off (more than {self.max_error_rad} rad)')
            raise HeadStateError(
                f'head joint states at {t0:.3f} and {t1:.3f} s ({t1 - t0:.3f} s apart) do not '
                f'give the head pose at t={t:.3f}: the head moved '
                f'{self._change(i - 1, i):.3f} rad between them and {why}; head states lost?')
        w = (t - t0) / (t1 - t0)
        return (
            (1.0 - w) * self._pan[i - 1] + w * self._pan[i],
            (1.0 - w) * self._tilt[i - 1] + w * self._tilt[i],
        )

    def _change(self, a: int, b: int) -> float:
        """Largest joint change (rad) from sample ``a`` to sample ``b``."""
        return max(abs(self._pan[b] - self._pan[a]), abs(self._tilt[b] - self._tilt[a]))

    def _slopes(self, a: int, b: int) -> tuple[float, float]:
        dt = self._t[b] - self._t[a]
        return (self._pan[b] - self._pan[a]) / dt, (self._tilt[b] - self._tilt[a]) / dt

    def _check_hold(self, k: int, t: float, away: float) -> None:
        """HeadStateError unless holding sample ``k`` for ``t`` (``away`` s from it) errs by at
        most ``max_error_rad``."""
        ts = self._t
        if len(ts) < 2:
            raise HeadStateError(
                f'one head joint state only (t={ts[0]:.3f}): whether the head moves at '
                f't={t:.3f} is not known')
        j = 1 if k == 0 else len(ts) - 2
        speed = max(abs(v) for v in self._slopes(min(j, k), max(j, k)))
        if speed * away > self.max_error_rad:
            raise HeadStateError(
                f'the head moves at {speed:.2f} rad/s at its head joint state t={ts[k]:.3f}: '
                f'held for t={t:.3f} it would be {speed * away:.4f} rad off (more than '
                f'{self.max_error_rad} rad)')

    def _interpolation_error(self, i: int) -> float:
        """Estimated largest error (rad) of the linear interpolation between samples ``i - 1``
        and ``i`` (class docstring); 0 where the head did not move over it, infinite where it
        moved and no neighbouring interval tells how."""
        if self._change(i - 1, i) <= self.max_error_rad:
            return 0.0
        ts = self._t
        h = ts[i] - ts[i - 1]
        slope = self._slopes(i - 1, i)
        errors = []
        for a, b in ((i - 2, i - 1), (i, i + 1)):
            if a >= 0 and b < len(ts):
                neighbour = self._slopes(a, b)
                change = max(abs(neighbour[0] - slope[0]), abs(neighbour[1] - slope[1]))
                errors.append(change * h * h / (4.0 * (h + ts[b] - ts[a])))
        return max(errors, default=math.inf)
