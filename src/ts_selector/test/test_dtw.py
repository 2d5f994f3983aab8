"""Own batched DTW against dtaidistance's C dtw_ndim (the reference)."""

from __future__ import annotations

import numpy as np
from dtaidistance import dtw_ndim

from ts_selector import dtw
from ts_selector.criteria import trimmed_rms


def test_batch_dtw_equals_dtaidistance_distances_and_paths() -> None:
    rng = np.random.default_rng(3)
    pairs = [(np.cumsum(rng.normal(size=(int(rng.integers(5, 60)), d)), axis=0),
              np.cumsum(rng.normal(size=(int(rng.integers(5, 60)), d)), axis=0))
             for d in (2, 3) for _ in range(10)]
    by_dim: dict[int, list] = {}
    for a, b in pairs:
        by_dim.setdefault(a.shape[1], []).append((a, b))
    for batch in by_dim.values():
        for (a, b), r in zip(batch, dtw.batch_dtw(batch), strict=True):
            ref = dtw_ndim.distance(a, b, use_c=True)
            assert abs(r.distance - ref) <= 1e-9 * max(ref, 1.0)
            ref_path = np.asarray(dtw_ndim.warping_path(a, b, use_c=True))
            assert np.array_equal(r.path, ref_path)
            assert np.isclose(np.sqrt(r.step_cost.sum()), r.distance)


def test_identical_series_have_zero_distance_and_diagonal_path() -> None:
    a = np.random.default_rng(0).normal(size=(20, 3))
    r = dtw.batch_dtw([(a, a)])[0]
    assert r.distance == 0.0
    assert np.array_equal(r.path, np.stack([np.arange(20)] * 2, axis=1))


def test_time_warp_is_absorbed() -> None:
    u = np.linspace(0, 1, 80)
    a = np.stack([np.sin(2 * np.pi * u), np.cos(2 * np.pi * u)], axis=1)
    w = u ** 1.3
    b = np.stack([np.sin(2 * np.pi * w), np.cos(2 * np.pi * w)], axis=1)
    r = dtw.batch_dtw([(a, b)])[0]
    plain = float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1)) / 2))
    assert trimmed_rms(r.step_cost, 2, 0.0) < 0.2 * plain


def test_trimmed_rms_zero_trim_is_path_normalised_dtw() -> None:
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=(30, 3)), rng.normal(size=(25, 3))
    r = dtw.batch_dtw([(a, b)])[0]
    assert np.isclose(trimmed_rms(r.step_cost, 3, 0.0), r.distance / np.sqrt(len(r.path) * 3))
    assert trimmed_rms(r.step_cost, 3, 0.25) < trimmed_rms(r.step_cost, 3, 0.0)


def test_backends_agree() -> None:
    rng = np.random.default_rng(9)
    pairs = [(rng.normal(size=(int(rng.integers(10, 40)), 3)),
              rng.normal(size=(int(rng.integers(10, 40)), 3))) for _ in range(12)]
    for a, b in zip(dtw.run(pairs, 'numpy'), dtw.run(pairs, 'dtaidistance'), strict=True):
        assert np.isclose(a.distance, b.distance, rtol=1e-12)
        assert np.array_equal(a.path, b.path)
        assert np.allclose(a.step_cost, b.step_cost)
