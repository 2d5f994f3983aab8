"""Saliency of tracked objects with hysteresis (paper V-A, attention-based criterion; no ROS).

"Saliency [...] is defined using the weighted variances of each object's position and orientation
over a specific number of timesteps. The object that is moved and shaken most strongly is selected
as the salient one. [...] In order to avoid too hectic fixation changes if the teacher is shaking
two objects alternately, a simple hysteresis is incorporated."

Per object, over a sliding window of ``window_s``, samples are weighted by recency
(w_k = exp(-(t - t_k) / time_constant_s)) and the weighted variance (trace of the weighted
covariance) of the position (m^2) and of the unit principal axis (~rad^2) is taken. With
``detrend`` (default) the variance is taken about the weighted straight-line fit over time, so a
smooth transport counts far less than shaking, which is how the teacher marks the important
object. The saliency is ``position_weight * var_pos + orientation_weight * var_ori``.

Hysteresis: the current salient object keeps a *held* saliency that follows its saliency up at
once and decays with ``hold_time_constant_s``; another object takes over only when its saliency
exceeds ``(1 + hysteresis_margin)`` times that held value (and ``min_saliency``). So two objects
shaken alternately with similar strength do not make the gaze jump, while a clearly stronger
shake wins at once. An object unseen for ``lost_timeout_s`` loses its salience. A position jump
faster than ``max_speed_mps``, or larger than ``rest_jump_m`` straight out of rest or
``jump_ratio`` times the largest step of the last 0.25 s (an object re-placed, also while it
was still settling from being put down, or a tracking switch), restarts its window; a re-placed
salient object also drops its held saliency to the largest saliency the other objects have at
that moment (the next shake need not beat the last one, only what is already there).
"""

from __future__ import annotations

import itertools
import math
from collections import deque
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ts_tracker.errors import ConfigError

Array = NDArray[np.float64]


@dataclass(frozen=True)
class SaliencyConfig:
    window_s: float = 0.6
    time_constant_s: float = 0.2
    detrend: bool = True
    position_weight: float = 1.0e4
    orientation_weight: float = 10.0
    min_saliency: float = 0.5
    hysteresis_margin: float = 0.7
    hold_time_constant_s: float = 3.0
    lost_timeout_s: float = 2.0
    min_samples: int = 4
    max_speed_mps: float = 1.5
    rest_jump_m: float = 0.03
    rest_speed_mps: float = 0.05
    jump_ratio: float = 4.0

    def __post_init__(self) -> None:
        if self.window_s <= 0.0 or self.time_constant_s <= 0.0 or self.hold_time_constant_s <= 0:
            raise ConfigError('window_s, time_constant_s and hold_time_constant_s must be > 0')
        if self.hysteresis_margin < 0.0 or self.min_saliency < 0.0:
            raise ConfigError('hysteresis_margin and min_saliency must be >= 0')
        if self.position_weight < 0.0 or self.orientation_weight < 0.0:
            raise ConfigError('position_weight and orientation_weight must be >= 0')
        if self.min_samples < 2:
            raise ConfigError(f'min_samples must be >= 2, got {self.min_samples}')
        if not self.jump_ratio > 1.0:
            raise ConfigError(f'jump_ratio must be > 1, got {self.jump_ratio}')


@dataclass(frozen=True)
class SaliencyState:
    """Saliency of every object known so far at ``stamp`` and the salient object (or None)."""

    stamp: float
    saliency: dict[str, float]
    position_variance: dict[str, float]
    orientation_variance: dict[str, float]
    salient: str | None
    switched: bool


def weighted_variance(times: Array, values: Array, t_now: float, time_constant_s: float,
                      detrend: bool) -> float:
    """Trace of the recency-weighted covariance of ``values`` (N, D) sampled at ``times`` (N,),
    about the weighted mean or, with ``detrend``, about the weighted straight line over time."""
    w = np.exp(-(t_now - times) / time_constant_s)
    sw = float(w.sum())
    t_mean = float(w @ times) / sw
    x_mean = (w @ values) / sw
    residual = values - x_mean
    if detrend:
        dt = times - t_mean
        stt = float(w @ (dt * dt))
        if stt > 0.0:
            slope = (w * dt) @ residual / stt
            residual = residual - np.outer(dt, slope)
    return float(w @ np.einsum('ij,ij->i', residual, residual)) / sw


class SaliencyEstimator:
    """Feeds on object observations over time and says which object is salient."""

    def __init__(self, config: SaliencyConfig | None = None) -> None:
        self.config = config or SaliencyConfig()
        self._history: dict[str, deque[tuple[float, Array, Array | None]]] = {}
        self._last_seen: dict[str, float] = {}
        self._salient: str | None = None
        self._held = 0.0
        self._last_stamp: float | None = None

    @property
    def salient(self) -> str | None:
        return self._salient

    def reset(self) -> None:
        self._history.clear()
        self._last_seen.clear()
        self._salient = None
        self._held = 0.0
        self._last_stamp = None

    def update(
        self, stamp: float, observations: Mapping[str, tuple[Array, Array | None]]
    ) -> SaliencyState:
        """Add the objects seen at ``stamp`` ({name: (position (3,), unit axis (3,) or None when
        not measured)}) and return the saliency of every object and the salient one after
        hysteresis."""
        c = self.config
        if self._last_stamp is not None and stamp < self._last_stamp - 1e-9:
            self.reset()  # time went backwards (bag restarted): start over
        salient_replaced = False
        for name, (position, axis) in observations.items():
            history = self._history.setdefault(name, deque())
            if history and self._replaced(history, stamp, np.asarray(position, float)):
                history.clear()  # re-placed or re-identified: not a movement
                salient_replaced = salient_replaced or name == self._salient
            history.append((float(stamp), np.asarray(position, float),
                            None if axis is None else np.asarray(axis, float)))
            self._last_seen[name] = float(stamp)
        saliency: dict[str, float] = {}
        var_pos: dict[str, float] = {}
        var_ori: dict[str, float] = {}
        for name, history in self._history.items():
            while history and history[0][0] < stamp - c.window_s:
                history.popleft()
            if len(history) < c.min_samples:
                var_pos[name] = var_ori[name] = saliency[name] = 0.0
                continue
            times = np.array([h[0] for h in history])
            positions = np.array([h[1] for h in history])
            var_pos[name] = weighted_variance(times, positions, stamp, c.time_constant_s,
                                              c.detrend)
            # orientation only from measured axes, and only when most samples have one (an
            # object that is elongated in some views only would add noise, not motion)
            measured = [k for k, h in enumerate(history) if h[2] is not None]
            var_ori[name] = 0.0
            if len(measured) >= max(c.min_samples, len(history) // 2 + 1):
                axes = np.array([history[k][2] for k in measured])
                axes = axes * np.sign(axes @ axes[-1] + 1e-12)[:, None]  # one sign per window
                var_ori[name] = weighted_variance(times[measured], axes, stamp,
                                                  c.time_constant_s, c.detrend)
            saliency[name] = (c.position_weight * var_pos[name]
                              + c.orientation_weight * var_ori[name])
        if salient_replaced:
            # what it is held salient for happened somewhere else: a new demonstration
            # starts, and the next shake need not beat the last one, only what the other
            # objects show now (a container that an object was just put into wobbles by 1-2 cm
            # while it is partly hidden, and is re-placed by too little to tell)
            self._held = max((v for n, v in saliency.items() if n != self._salient),
                             default=0.0)
        switched = self._apply_hysteresis(stamp, saliency)
        self._last_stamp = float(stamp)
        return SaliencyState(float(stamp), saliency, var_pos, var_ori, self._salient, switched)

    def _replaced(self, history: deque[tuple[float, Array, Array | None]], stamp: float,
                  position: Array) -> bool:
        """A jump faster than ``max_speed_mps``, or of more than ``rest_jump_m`` straight out of
        rest (the last samples slower than ``rest_speed_mps``) or out of steps ``jump_ratio``
        times smaller (an object still settling after being put down, then re-placed between
        two frames: 8 cm in one frame after steps of 9 mm is 1.2 m/s, as fast as a shake): the
        object was put somewhere else (between demonstrations) or the track switched, it did not
        move there. A shake's steps change gradually from frame to frame.

        Skipped frames (a live node that falls behind the images) leave a sparse history: the
        step ratio is one of speeds (a step across a skipped frame is two frames' way), and at
        rest the jump must also be ``jump_ratio`` times the farthest the object got in the last
        0.25 s, so that a shake starting in a sparse history is not taken for a re-placement."""
        c = self.config
        t_last, p_last, _ = history[-1]
        gap = max(stamp - t_last, 1e-3)
        jump = float(np.linalg.norm(position - p_last))
        if jump > c.max_speed_mps * gap:
            return True
        if jump <= c.rest_jump_m or len(history) < 3:
            return False
        # speed over the last ~0.25 s (long enough that tracking noise does not look like
        # motion), by the farthest the object got from where it was then: an oscillation (a
        # shake starting) can come back near its start within that time and is not at rest
        k = len(history) - 3
        while k > 0 and t_last - history[k - 1][0] <= 0.25:
            k -= 1
        t_old, p_old, _ = history[k]
        recent = list(itertools.islice(history, k, None))
        points = np.array([h[1] for h in recent])
        excursion = float(np.linalg.norm(points[1:] - p_old, axis=1).max())
        if excursion / max(t_last - t_old, 1e-3) < c.rest_speed_mps:
            # and the jump stands out of that: a sparse history (skipped frames) of a shake
            # that is only starting can look slow, but its next step is no larger than the
            # way it already went
            return jump > c.jump_ratio * excursion
        steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
        intervals = np.maximum(np.diff([h[0] for h in recent]), 1e-3)
        return jump / gap > c.jump_ratio * float((steps / intervals).max())

    def _apply_hysteresis(self, stamp: float, saliency: dict[str, float]) -> bool:
        c = self.config
        previous = self._salient
        if previous is not None:
            dt = 0.0 if self._last_stamp is None else max(stamp - self._last_stamp, 0.0)
            self._held = max(saliency.get(previous, 0.0),
                             self._held * math.exp(-dt / c.hold_time_constant_s))
            if stamp - self._last_seen.get(previous, -math.inf) > c.lost_timeout_s:
                self._salient, self._held = None, 0.0
        candidates = {n: s for n, s in saliency.items() if n != self._salient}
        if candidates:
            best = max(candidates, key=lambda n: candidates[n])
            threshold = max(c.min_saliency, (1.0 + c.hysteresis_margin) * self._held
                            if self._salient is not None else c.min_saliency)
            if candidates[best] > threshold:
                self._salient, self._held = best, candidates[best]
        return self._salient != previous
