"""Saliency with hysteresis (paper V-A) on synthetic object tracks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ts_tracker.errors import ConfigError
from ts_tracker.saliency import SaliencyConfig, SaliencyEstimator, weighted_variance

RATE = 30.0
Z = np.array([0.0, 0.0, 1.0])


def shake(t: float, start: float, amplitude: float, duration: float = 1.0,
          frequency: float = 2.5) -> np.ndarray:
    """Lateral shake of an object at rest at the origin (like ts_sim's teacher)."""
    local = t - start
    if not 0.0 <= local <= duration:
        return np.zeros(3)
    window = math.sin(math.pi * local / duration) ** 2
    return np.array([0.0, amplitude * window * math.sin(2 * math.pi * frequency * local), 0.0])


def run(tracks, t_end: float, estimator: SaliencyEstimator | None = None, noise: float = 0.001):
    """Feed tracks {name: f(t) -> position} and return [(t, salient)]."""
    rng = np.random.default_rng(0)
    estimator = estimator or SaliencyEstimator()
    out = []
    for k in range(round(t_end * RATE)):
        t = k / RATE
        obs = {n: (np.array(base) + f(t) + rng.normal(0, noise, 3), Z)
               for n, (base, f) in tracks.items()}
        out.append((t, estimator.update(t, obs).salient))
    return out


def first_time(history, name: str, after: float) -> float:
    return next(t for t, s in history if t >= after and s == name)


def test_objects_at_rest_are_not_salient() -> None:
    history = run({'red': ((1, 0, 0.8), lambda t: np.zeros(3)),
                   'blue': ((1, 0.3, 0.8), lambda t: np.zeros(3))}, 3.0)
    assert all(s is None for _, s in history)


def test_shaken_object_becomes_salient_within_half_a_second() -> None:
    history = run({'red': ((1, 0, 0.8), lambda t: shake(t, 1.0, 0.03)),
                   'blue': ((1, 0.3, 0.8), lambda t: np.zeros(3))}, 3.0)
    assert first_time(history, 'red', 1.0) - 1.0 <= 0.5
    assert all(s is None for t, s in history if t < 1.0)
    assert history[-1][1] == 'red'  # and stays salient after the shake


def test_shaking_wins_over_a_smooth_transport_of_another_object() -> None:
    # the sim teacher's sequence: red shaken (1 s), red carried 30 cm over 3 s, a 0.6 s pause,
    # then blue shaken to mark it for the next demonstration
    def red(t: float) -> np.ndarray:
        s = min(max((t - 1.0) / 3.0, 0.0), 1.0)
        carry = np.array([0.0, 0.3 * (3 * s * s - 2 * s * s * s), 0.15 * math.sin(math.pi * s)])
        return shake(t, 0.0, 0.03) + carry

    history = run({'red': ((1, 0, 0.8), red),
                   'blue': ((1, 0.3, 0.8), lambda t: shake(t, 4.6, 0.03))}, 6.0)
    assert first_time(history, 'red', 0.0) <= 0.5
    assert all(s == 'red' for t, s in history if 0.5 < t < 4.6)
    assert first_time(history, 'blue', 4.6) - 4.6 <= 0.5


@pytest.mark.parametrize(('ratio', 'flips'), [(1.3, False), (2.5, True)])
def test_alternating_shaking_flips_only_above_the_margin(ratio: float, flips: bool) -> None:
    # red and blue shaken alternately in 0.6 s bursts; blue's amplitude gives ratio x saliency
    burst = 0.6
    amp_blue = 0.03 * math.sqrt(ratio)

    def red(t: float) -> np.ndarray:
        k = int(t // burst)
        return shake(t, k * burst, 0.03, burst) if k % 2 == 0 else np.zeros(3)

    def blue(t: float) -> np.ndarray:
        k = int(t // burst)
        return shake(t, k * burst, amp_blue, burst) if k % 2 == 1 else np.zeros(3)

    history = run({'red': ((1, 0, 0.8), red), 'blue': ((1, 0.3, 0.8), blue)}, 6.0)
    after_first = [s for t, s in history if t > 0.5]
    assert after_first[0] == 'red'
    assert ('blue' in after_first) is flips


def test_lost_salient_object_is_released() -> None:
    estimator = SaliencyEstimator(SaliencyConfig(lost_timeout_s=0.5))
    run({'red': ((1, 0, 0.8), lambda t: shake(t, 0.0, 0.03))}, 1.0, estimator)
    assert estimator.salient == 'red'
    state = estimator.update(2.0, {'blue': (np.array([1, 0, 0.8]), Z)})
    assert state.salient is None


def test_detrended_variance_ignores_a_straight_line() -> None:
    t = np.linspace(0, 0.6, 19)
    line = np.column_stack([0.2 * t, 0.1 * t, 0 * t])
    assert weighted_variance(t, line, 0.6, 0.3, detrend=True) < 1e-12
    assert weighted_variance(t, line, 0.6, 0.3, detrend=False) > 1e-4


def test_bad_config() -> None:
    with pytest.raises(ConfigError):
        SaliencyConfig(window_s=0.0)
    with pytest.raises(ConfigError):
        SaliencyConfig(hysteresis_margin=-1)


def test_an_object_re_placed_between_demonstrations_does_not_become_salient() -> None:
    def replaced(t: float) -> np.ndarray:  # put 5 cm aside in one frame at t = 1.0
        return np.array([0.0, 0.05, 0.0]) if t >= 1.0 else np.zeros(3)

    history = run({'blue': ((1, 0.3, 0.8), replaced),
                   'red': ((1, 0, 0.8), lambda t: shake(t, 1.2, 0.03))}, 3.0)
    assert all(s != 'blue' for _, s in history)
    assert first_time(history, 'red', 1.2) - 1.2 <= 0.5


def _settling_then_replaced(t: float) -> np.ndarray:
    """Put down (sinking 12 cm/s until t = 1.0, as ts_sim's teacher ends a demonstration), then
    re-placed 8 cm aside between two frames at t = 1.0 (1.2 m/s over one 15 Hz frame, slower
    than ``max_speed_mps``), then at rest."""
    if t < 1.0:
        return np.array([0.0, 0.0, 0.12 * (1.0 - t)])
    return np.array([0.065, 0.045, 0.0])


@pytest.mark.parametrize('jump_ratio, spike', [(4.0, False), (1e9, True)])
def test_a_re_placement_while_still_settling_restarts_the_window(jump_ratio: float,
                                                                 spike: bool) -> None:
    # 15 Hz as the bags, so that the re-placement is one 8 cm step
    estimator = SaliencyEstimator(SaliencyConfig(jump_ratio=jump_ratio))
    peak = 0.0
    for k in range(30):
        t = k / 15.0
        state = estimator.update(t, {'green': (np.array([1.0, 0.2, 0.8])
                                               + _settling_then_replaced(t), Z)})
        if t >= 1.0:
            peak = max(peak, state.saliency['green'])
    # with the step-ratio rule the jump is no movement; without it, it looks like a strong shake
    assert (peak > 1.0) == spike
    assert peak < 0.1 or spike


def test_a_re_placed_salient_object_drops_its_held_saliency() -> None:
    # red shaken hard (held saliency high), then re-placed at t = 2.0; green's milder shake at
    # t = 2.3 wins at once although it is far below (1 + margin) x red's held saliency
    def red(t: float) -> np.ndarray:
        return shake(t, 0.2, 0.05) + (np.array([0.0, 0.1, 0.0]) if t >= 2.0 else np.zeros(3))

    def green(t: float) -> np.ndarray:
        return shake(t, 2.3, 0.025)

    history = run({'red': ((1, 0, 0.8), red), 'green': ((1, 0.3, 0.8), green)}, 3.5)
    assert first_time(history, 'red', 0.0) < 1.0
    assert first_time(history, 'green', 2.3) - 2.3 <= 0.5
    # the same without the re-placement: red's held saliency keeps green out
    unmoved = run({'red': ((1, 0, 0.8), lambda t: shake(t, 0.2, 0.05)),
                   'green': ((1, 0.3, 0.8), green)}, 3.5)
    assert all(s == 'red' for t, s in unmoved if t > 1.0)


# the pairs a live tracker kept of 45 frames at 15 Hz (x) and skipped (.), 40 % at random
_SPARSE = '...xx.xx.xx.x.x.....x.xxx.xxxxxx.xx....xx.xx.'


def test_a_shake_starting_in_a_sparse_history_is_no_re_placement() -> None:
    # with skipped frames the history before the shake's first large step can be a few samples
    # that came back near their start (the shake's sin^2 onset): the net displacement over the
    # last 0.25 s reads as rest, but the step is no larger than the way the object already went,
    # so the window must not restart (it did until 2026-12-22, and the object never became
    # salient in this sampling)
    estimator = SaliencyEstimator()
    rng = np.random.default_rng(0)
    salient_at = None
    for k, kept in enumerate(_SPARSE):
        t = k / 15.0
        if kept != 'x':
            continue
        position = (np.array([1.0, 0.0, 0.8]) + shake(t, 1.0, 0.03, duration=0.8)
                    + rng.normal(0.0, 0.001, 3))
        if estimator.update(t, {'red': (position, Z)}).salient == 'red' and salient_at is None:
            salient_at = t
    assert salient_at is not None and salient_at - 1.0 <= 0.7


def test_a_re_placed_salient_object_is_not_replaced_by_an_object_only_wobbling() -> None:
    # seed 509's basket bag: red, salient, is put into the basket (blue), whose tracked centre
    # wobbles by 1-2 cm while red hides part of it; both are re-placed for the next
    # demonstration, red by 25 cm, blue by 2.5 cm (too little to count as a re-placement).
    # With red's held saliency dropped to zero, blue's wobble made blue salient, and red's next
    # shake won back only 0.53 s after it started.
    rng = np.random.default_rng(1)
    estimator, history = SaliencyEstimator(), []
    for k in range(round(5.0 * RATE)):
        t = k / RATE
        red = np.array([0.2, 0.2, 0.85]) + shake(t, 0.2, 0.04)
        blue = np.array([0.2, 0.2, 0.8])
        if 1.5 <= t < 2.5:  # red lowered into the basket: blue's centre follows it
            red = red + np.array([0.0, 0.0, -0.05 * (t - 1.5)])
            blue = blue + rng.normal(0.0, 0.012, 3)
        if t >= 2.5:
            red = np.array([-0.05, 0.05, 0.78]) + shake(t, 3.2, 0.04)
            blue = np.array([0.184, 0.185, 0.8])
        state = estimator.update(t, {'red': (red, Z), 'blue': (blue, Z)})
        history.append((t, state.salient))
        if abs(t - 2.4) < 0.5 / RATE:
            assert state.saliency['blue'] > 2.0 * estimator.config.min_saliency  # it wobbles
    assert first_time(history, 'red', 0.0) < 0.7
    assert all(s == 'red' for t, s in history if t >= 0.7)
