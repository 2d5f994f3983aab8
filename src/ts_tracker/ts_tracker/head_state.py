"""Head joint states over time, interpolated at image time stamps (numpy only, no ROS)."""

from __future__ import annotations

import bisect
import math
from collections import deque

from ts_tracker.errors import HeadStateError


class HeadStateBuffer:
    """Recent (t, pan, tilt) samples; :meth:`at` interpolates linearly at a time stamp.

    A stamp before the first or after the last sample is answered with the nearest sample if it
    is at most ``max_extrapolation_s`` away, otherwise HeadStateError is raised.
    """

    def __init__(self, horizon_s: float = 2.0, max_extrapolation_s: float = 0.1) -> None:
        self.horizon_s = float(horizon_s)
        self.max_extrapolation_s = float(max_extrapolation_s)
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
            items = sorted([*zip(self._t, self._pan, self._tilt, strict=True), (t, pan, tilt)])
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

    def at(self, t: float) -> tuple[float, float]:
        """(pan, tilt) at time ``t`` (seconds)."""
        if not self._t:
            raise HeadStateError('no head joint state received yet')
        ts = self._t
        if t <= ts[0] or t >= ts[-1]:
            k = 0 if t <= ts[0] else len(ts) - 1
            if abs(t - ts[k]) > self.max_extrapolation_s:
                raise HeadStateError(
                    f'no head joint state within {self.max_extrapolation_s} s of t={t:.3f} '
                    f'(have {ts[0]:.3f}..{ts[-1]:.3f})'
                )
            return self._pan[k], self._tilt[k]
        i = bisect.bisect_right(ts, t)
        t0, t1 = ts[i - 1], ts[i]
        w = (t - t0) / (t1 - t0)
        return (
            (1.0 - w) * self._pan[i - 1] + w * self._pan[i],
            (1.0 - w) * self._tilt[i - 1] + w * self._tilt[i],
        )
