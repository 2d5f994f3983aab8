"""Both DTW backends (C core through its C API, own numpy batch) against dtaidistance's
C dtw_ndim (the reference)."""

from __future__ import annotations

import numpy as np
import pytest
from dtaidistance import dtw_ndim

from ts_selector import dtw
from ts_selector.criteria import pairwise_dtw, trimmed_rms, trimmed_rms_many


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


def _random_pairs(seed: int, count: int, dims: int) -> list:
    rng = np.random.default_rng(seed)
    return [(np.cumsum(rng.normal(size=(int(rng.integers(1, 50)), dims)), axis=0),
             np.cumsum(rng.normal(size=(int(rng.integers(1, 50)), dims)), axis=0))
            for _ in range(count)]


def _wrapper_results(pairs: list) -> list:
    out = []
    for a, b in pairs:
        path = np.asarray(dtw_ndim.warping_path(a, b, use_c=True), dtype=np.int64)
        diff = a[path[:, 0]] - b[path[:, 1]]
        out.append((dtw_ndim.distance(a, b, use_c=True), path, np.einsum('ld,ld->l', diff, diff)))
    return out


def test_c_api_is_used_and_equals_the_python_wrapper_bit_for_bit() -> None:
    assert dtw.c_api_available()
    pairs = _random_pairs(4, 25, 3) + _random_pairs(5, 15, 2) + _random_pairs(6, 5, 6)
    for r, (dist, path, cost) in zip(dtw.run(pairs), _wrapper_results(pairs), strict=True):
        assert r.distance == dist
        assert np.array_equal(r.path, path)
        assert np.array_equal(r.step_cost, cost)


def test_all_pairs_order_and_parts() -> None:
    rng = np.random.default_rng(8)
    groups = [[rng.normal(size=(int(rng.integers(5, 30)), 2)) for _ in range(n)] for n in (4, 3)]
    batch = dtw.all_pairs(groups)
    expected = [(g[j], g[k]) for g in groups for j in range(len(g)) for k in range(j + 1, len(g))]
    assert len(batch) == 6 + 3
    for p, (dist, path, cost) in enumerate(_wrapper_results(expected)):
        assert batch.distance[p] == dist
        assert np.array_equal(batch[p].path, path)
        assert np.array_equal(batch[p].step_cost, cost)
    tail = batch.part(6, 9)
    assert np.array_equal(tail.distance, batch.distance[6:])
    assert all(np.array_equal(tail[p].path, batch[6 + p].path) for p in range(3))
    numpy_batch = dtw.all_pairs(groups, 'numpy')
    assert np.allclose(numpy_batch.distance, batch.distance, rtol=1e-12)
    assert np.array_equal(numpy_batch.path, batch.path)


def test_distances_and_medoid_paths() -> None:
    rng = np.random.default_rng(10)
    series = [np.cumsum(rng.normal(size=(int(rng.integers(10, 40)), 3)), axis=0)
              for _ in range(6)]
    m = dtw.distance_matrix(series)
    for j in range(6):
        for k in range(6):
            ref = 0.0 if j == k else dtw_ndim.distance(series[j], series[k], use_c=True)
            assert m[j, k] == ref
    ref, paths = dtw.medoid_paths(series)
    assert ref == int(np.argmin(m.sum(axis=1)))
    assert paths[ref] is None
    for j, path in enumerate(paths):
        if j != ref:
            assert np.array_equal(path, dtw_ndim.warping_path(series[j], series[ref], use_c=True))
    assert np.allclose(dtw.distance_matrix(series, 'numpy'), m, rtol=1e-12)


def test_bad_series_are_rejected() -> None:
    with pytest.raises(ValueError, match='same D'):
        dtw.run([(np.zeros((3, 2)), np.zeros((3, 3)))])
    with pytest.raises(ValueError, match='empty'):
        dtw.run([(np.zeros((0, 2)), np.zeros((3, 2)))])
    with pytest.raises(ValueError, match='unknown DTW backend'):
        dtw.run([], 'fast')


def test_trimmed_rms_many_is_bit_identical_to_trimmed_rms() -> None:
    pairs = _random_pairs(11, 40, 3)
    batch = dtw.PairBatch.of(dtw.run(pairs))
    for trim in (0.0, 0.25, 0.9):
        many = trimmed_rms_many(batch.step_cost, batch.bounds, 3, trim)
        assert many.tolist() == [trimmed_rms(batch[p].step_cost, 3, trim)
                                 for p in range(len(batch))]
    part = batch.part(5, 9)
    assert np.array_equal(trimmed_rms_many(part.step_cost, part.bounds, 3, 0.25),
                          trimmed_rms_many(batch.step_cost, batch.bounds, 3, 0.25)[5:9])


def test_pairwise_dtw_shares_identical_task_spaces() -> None:
    rng = np.random.default_rng(12)
    a = [rng.normal(size=(20 + j, 3)) for j in range(4)]
    series = {'A.1[red]': a, 'A.1[salient]': [x.copy() for x in a],
              'A.1[green]': [x + 1e-9 for x in a], 'A.2[red]': [x[:, :2].copy() for x in a]}
    out = pairwise_dtw(series)
    assert out['A.1[salient]'] is out['A.1[red]']
    assert out['A.1[green]'] is not out['A.1[red]']
    assert len(out['A.2[red]']) == 6
    for name, trajectories in series.items():
        expected = [(trajectories[j], trajectories[k]) for j in range(4) for k in range(j + 1, 4)]
        assert out[name].distance.tolist() == [d for d, _, _ in _wrapper_results(expected)]


def test_wrapper_fallback_gives_the_same_results(monkeypatch: pytest.MonkeyPatch) -> None:
    pairs = _random_pairs(13, 12, 3)
    direct = dtw.run(pairs)
    groups = [[a for a, _ in pairs[:5]]]
    direct_all = dtw.all_pairs(groups)
    monkeypatch.setattr(dtw, '_C_API', [None])
    assert not dtw.c_api_available()
    for r, w in zip(direct, dtw.run(pairs), strict=True):
        assert r.distance == w.distance
        assert np.array_equal(r.path, w.path)
        assert np.array_equal(r.step_cost, w.step_cost)
    fallback_all = dtw.all_pairs(groups)
    assert np.array_equal(fallback_all.distance, direct_all.distance)
    assert np.array_equal(fallback_all.path, direct_all.path)
    assert np.array_equal(dtw.distances(pairs), [r.distance for r in direct])
