"""GMM fitting, BIC order search and vectorised GMR (no DDS)."""

import sys

import numpy as np
import pytest

from ts_reproduction.errors import InputError, InsufficientDataError, SingularCovarianceError
from ts_reproduction.gmm import (
    fit_gmm,
    gmr,
    n_parameters,
    refine_gmm,
    select_order_exhaustive,
    select_order_fast,
    time_indexed_data,
)


def _clusters(rng: np.random.Generator, centres: list[list[float]], n: int = 150) -> np.ndarray:
    return np.vstack([rng.normal(c, 0.05, size=(n, len(c))) for c in centres])


def test_core_modules_do_not_import_rclpy() -> None:
    # In a fresh interpreter: other tests of the same pytest run import rclpy themselves.
    import subprocess

    code = ('import sys, ts_reproduction.generalisation, ts_reproduction.gmm, '
            'ts_reproduction.learning, ts_reproduction.optimisation; '
            'assert "rclpy" not in sys.modules, "a core module imported rclpy"')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 0, result.stderr


def test_fit_recovers_separated_components() -> None:
    rng = np.random.default_rng(0)
    X = _clusters(rng, [[0, 0], [1, 0], [0, 1]])
    m = fit_gmm(X, 3)
    found = sorted(map(tuple, np.round(m.means, 1)))
    assert found == [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0)]
    assert np.allclose(m.weights.sum(), 1.0)
    assert m.covariances.shape == (3, 2, 2)


def test_bic_orders_agree_on_clear_data() -> None:
    rng = np.random.default_rng(1)
    X = _clusters(rng, [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    ex = select_order_exhaustive(X, k_max=8)
    fast = select_order_fast(X, k_max=8)
    assert ex.n_components == 4
    assert fast.n_components == 4
    assert fast.bic[4] == pytest.approx(ex.bic[4])
    assert len(ex.bic) == 8


def test_fast_search_reuses_the_exhaustive_fits() -> None:
    # Same seeds in both searches: every K the heuristic fits is the exhaustive fit at that K,
    # and the descent from the proxy minimum fits only a few K.
    rng = np.random.default_rng(3)
    X = _clusters(rng, [[0, 0], [1, 0], [0, 1], [1, 1], [2, 0]], n=80)
    ex = select_order_exhaustive(X, k_max=10, n_init=3)
    fast = select_order_fast(X, k_max=10, n_init=3)
    assert fast.n_components == ex.n_components == 5
    for k, value in fast.bic.items():
        assert value == pytest.approx(ex.bic[k], rel=1e-12)
    assert len(fast.bic) < len(ex.bic)
    assert np.allclose(fast.model.means, ex.model.means)


def test_fast_search_rejects_bad_patience() -> None:
    with pytest.raises(InputError, match='patience'):
        select_order_fast(np.random.default_rng(0).normal(size=(50, 2)), patience=0)
    with pytest.raises(InputError, match='proxy_iter'):
        select_order_fast(np.random.default_rng(0).normal(size=(50, 2)), proxy_iter=0)


def test_fast_search_prunes_clearly_worse_restarts() -> None:
    # With a zero pruning threshold a neighbouring K stops after its first restart that is worse
    # than the incumbent, so it is not recorded; without pruning every visited K is complete.
    rng = np.random.default_rng(5)
    X = _clusters(rng, [[0, 0], [1, 0], [0, 1], [1, 1]], n=60)
    full = select_order_fast(X, k_max=8, n_init=3, prune_bic=np.inf, prune_bic_confirm=np.inf)
    pruned = select_order_fast(X, k_max=8, n_init=3, prune_bic=0.0, prune_bic_confirm=0.0)
    assert full.n_components == pruned.n_components == 4
    assert set(pruned.bic) < set(full.bic)
    ex = select_order_exhaustive(X, k_max=8, n_init=3)
    for k, value in full.bic.items():
        assert value == pytest.approx(ex.bic[k], rel=1e-12)


def test_bic_formula() -> None:
    rng = np.random.default_rng(2)
    X = rng.normal(size=(200, 2))
    m = fit_gmm(X, 1)
    mean, cov = X.mean(0), np.cov(X.T, bias=True)
    diff = X - mean
    ll = -0.5 * np.sum(diff @ np.linalg.inv(cov) * diff) - 100 * (
        2 * np.log(2 * np.pi) + np.log(np.linalg.det(cov)))
    assert m.log_likelihood == pytest.approx(ll, rel=1e-4)
    assert m.bic == pytest.approx(-2 * ll + n_parameters(1, 2) * np.log(200), rel=1e-4)


def test_fewer_samples_than_components() -> None:
    with pytest.raises(InsufficientDataError, match='fewer than the 5 components'):
        fit_gmm(np.random.default_rng(0).normal(size=(3, 2)), 5)


def test_nan_data_rejected() -> None:
    X = np.ones((10, 2))
    X[3, 1] = np.nan
    with pytest.raises(InputError, match='NaN'):
        fit_gmm(X, 1)


def test_singular_covariance_reported() -> None:
    X = np.repeat(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.5]]), 20, axis=0)
    with pytest.raises(SingularCovarianceError, match='reg_covar'):
        fit_gmm(X, 3, reg_covar=0.0)
    assert fit_gmm(X, 3, reg_covar=1e-6).n_components == 3


def test_gmr_matches_gmr_package() -> None:
    from gmr import GMM

    rng = np.random.default_rng(3)
    t = np.linspace(0, 1, 100)
    Y = np.stack([np.column_stack([np.sin(3 * t), np.cos(2 * t) + t])
                  + rng.normal(0, 0.02, (100, 2)) for _ in range(5)])
    model = fit_gmm(time_indexed_data(t, Y), 4)
    mean, cov = gmr(model, t)
    ref = GMM(n_components=4, priors=model.weights, means=model.means,
              covariances=model.covariances)
    assert np.allclose(mean, ref.predict(np.array([0]), t[:, None]), atol=1e-8)
    for k in (0, 37, 99):
        mvn = ref.condition(np.array([0]), t[k:k + 1]).to_mvn()
        assert np.allclose(cov[k], mvn.covariance, atol=1e-10)
    assert np.max(np.abs(mean - Y.mean(0))) < 0.1


def test_gmr_input_shape_checked() -> None:
    rng = np.random.default_rng(4)
    model = fit_gmm(rng.normal(size=(50, 3)), 2)
    with pytest.raises(InputError, match='in_dims'):
        gmr(model, np.zeros((5, 2)), in_dims=(0,))


def test_refinement_floors_every_covariance_and_continues_the_chosen_fit() -> None:
    rng = np.random.default_rng(5)
    t = np.linspace(0, 1, 120)
    Y = np.stack([np.column_stack([np.sin(4 * t), 1e3 * t ** 2])  # metres next to millimetres
                  + rng.normal(0, [0.01, 5.0], (120, 2)) for _ in range(6)])
    X = time_indexed_data(t, Y)
    chosen = fit_gmm(X, 6, reg_covar=1e-6)
    refined = refine_gmm(X, chosen, reg_covar=1e-3)
    assert refined.n_components == 6
    scale = X.std(axis=0)
    floor = [np.linalg.eigvalsh(c / np.outer(scale, scale)).min() for c in refined.covariances]
    assert min(floor) >= 1e-3 * (1 - 1e-9)  # on the standardised scale, whatever the units
    assert min(np.linalg.eigvalsh(c / np.outer(scale, scale)).min()
               for c in chosen.covariances) < 1e-3  # the floor is binding here
    # a continuation of the chosen fit, component by component, not a new fit
    moved = np.abs(refined.means - chosen.means) / scale
    assert moved.max() < 0.25  # a fresh fit orders and places its components anew
    mean, _ = gmr(refined, t)
    assert np.max(np.abs(mean - Y.mean(0)) / Y.std(axis=(0, 1))) < 0.1
    with pytest.raises(InputError, match='columns'):
        refine_gmm(X[:, :2], refined)
