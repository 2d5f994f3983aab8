"""Time-indexed Gaussian Mixture Models, BIC model order and Gaussian Mixture Regression.

Paper section II: the DTW-aligned demonstrations are encoded as a GMM trained with EM and
k-means initialisation (scikit-learn's ``GaussianMixture`` does the EM); the number of components
comes from a fast heuristic based on the Bayesian Information Criterion; GMR gives the mean and
covariance of the movement over time.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from sklearn.exceptions import ConvergenceWarning
from sklearn.mixture import GaussianMixture
from threadpoolctl import threadpool_limits

from ts_reproduction.errors import InputError, InsufficientDataError, SingularCovarianceError

DEFAULT_REG_COVAR = 1e-6
# Covariance floor of the model that is reproduced, on the standardised columns (about 3 % of
# each column's spread): the model order is chosen on the nearly unregularised fits that BIC is
# defined on, then EM is continued from the chosen fit with this floor. It smooths the GMR mean
# (LASA: every shape's 10-run mean RMSE at or below gmr's, docs/reproduction.md) without moving
# the BIC minimum, which the floor itself would (K = 9-15 instead of 15 on LASA).
DEFAULT_MODEL_REG_COVAR = 1e-3
DEFAULT_REFINE_ITER = 10  # LASA converges in 3-8; the 10 x 200 x 7 case would take 19
DEFAULT_K_MAX = 15
DEFAULT_N_INIT = 1
# Fast heuristic (select_order_fast), tuned on bench/bench_bic.py (docs/reproduction.md)
DEFAULT_PROXY_ITER = 5
DEFAULT_PROXY_REG_COVAR = 1e-5
DEFAULT_PATIENCE = 2
# BIC units (2 x log-likelihood ratio; Kass & Raftery call > 10 'very strong evidence')
DEFAULT_PRUNE_BIC = 200.0
DEFAULT_PRUNE_BIC_CONFIRM = 50.0


@dataclass(frozen=True)
class GaussianMixtureModel:
    """A fitted GMM in the original (unscaled) coordinates.

    weights: (K,), means: (K, D), covariances: (K, D, D); ``log_likelihood`` is the total
    log-likelihood of the training data and ``bic`` its Bayesian Information Criterion.
    """

    weights: NDArray[np.float64]
    means: NDArray[np.float64]
    covariances: NDArray[np.float64]
    log_likelihood: float
    bic: float
    n_samples: int

    @property
    def n_components(self) -> int:
        return int(self.weights.shape[0])

    @property
    def n_dims(self) -> int:
        return int(self.means.shape[1])


@dataclass(frozen=True)
class ModelOrderResult:
    """Outcome of a BIC model-order search: the chosen K, the BIC per evaluated K, the time."""

    n_components: int
    bic: dict[int, float]
    seconds: float
    model: GaussianMixtureModel = field(repr=False)


def n_parameters(n_components: int, n_dims: int) -> int:
    """Free parameters of a full-covariance GMM: weights, means and covariances."""
    return (n_components - 1) + n_components * n_dims + n_components * n_dims * (n_dims + 1) // 2


def _check_data(data: NDArray[np.float64]) -> NDArray[np.float64]:
    X = np.asarray(data, dtype=float)
    if X.ndim != 2 or X.shape[0] == 0 or X.shape[1] == 0:
        raise InputError(f'GMM data must be a non-empty (N, D) array, got shape {X.shape}')
    if not np.all(np.isfinite(X)):
        raise InputError('GMM data contains NaN or infinite values; fill or drop those samples')
    return X


def _scaling(X: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    offset = X.mean(axis=0)
    scale = X.std(axis=0)
    scale[scale < 1e-12] = 1.0
    return offset, scale


def _one_thread() -> threadpool_limits:
    """One BLAS/OpenMP thread for a whole search: on these small matrices a single thread is
    faster and immune to oversubscription (entered once per public call, not per fit, because
    entering it costs about 1.5 ms)."""
    return threadpool_limits(limits=1)


def _fit_scaled(Z: NDArray[np.float64], n_components: int, reg_covar: float, seed: int,
                max_iter: int = 100) -> GaussianMixture:
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', ConvergenceWarning)
        gm = GaussianMixture(n_components=n_components, covariance_type='full',
                             reg_covar=reg_covar, init_params='kmeans', random_state=seed,
                             max_iter=max_iter)
        try:
            gm.fit(Z)
        except ValueError as err:
            raise SingularCovarianceError(
                f'EM with K={n_components} produced a singular covariance ({err}); '
                f'increase reg_covar (now {reg_covar:g}) or use fewer components') from err
    return gm


def _restarts(Z: NDArray[np.float64], n_components: int, reg_covar: float, seed: int,
              n_init: int) -> Iterator[tuple[GaussianMixture, float]]:
    """EM from the k-means inits with seeds ``seed .. seed + n_init - 1``, one at a time.

    Yields each fit with its total log-likelihood on Z. Every search uses the same seeds, so a
    fit at a given K is the same model whichever search asks for it.
    """
    if n_init < 1:
        raise InputError(f'n_init must be >= 1, got {n_init}')
    for i in range(n_init):
        gm = _fit_scaled(Z, n_components, reg_covar, seed + i)
        yield gm, float(gm.score(Z)) * Z.shape[0]


def _best_fit(Z: NDArray[np.float64], n_components: int, reg_covar: float, seed: int,
              n_init: int) -> GaussianMixture:
    """The restart with the highest likelihood (the well-defined fit at one K)."""
    return max(_restarts(Z, n_components, reg_covar, seed, n_init), key=lambda r: r[1])[0]


def _unscale(gm: GaussianMixture, offset: NDArray[np.float64], scale: NDArray[np.float64],
             Z: NDArray[np.float64]) -> GaussianMixtureModel:
    n, d = Z.shape
    log_likelihood = float(gm.score(Z) * n) - n * float(np.sum(np.log(scale)))
    bic = -2.0 * log_likelihood + n_parameters(gm.n_components, d) * np.log(n)
    means = gm.means_ * scale + offset
    covariances = gm.covariances_ * np.outer(scale, scale)[None, :, :]
    return GaussianMixtureModel(weights=gm.weights_.copy(), means=means, covariances=covariances,
                                log_likelihood=log_likelihood, bic=float(bic), n_samples=n)


def fit_gmm(data: NDArray[np.float64], n_components: int, reg_covar: float = DEFAULT_REG_COVAR,
            seed: int = 0, n_init: int = DEFAULT_N_INIT) -> GaussianMixtureModel:
    """Fit a full-covariance GMM by EM with k-means initialisation.

    data: (N, D) samples (for a time-indexed model column 0 is time). The data are standardised
    per column before EM (``reg_covar`` acts on the standardised scale) and the result is mapped
    back, so the model is in the units of ``data``. With ``n_init`` > 1 the k-means seeds
    ``seed .. seed + n_init - 1`` are tried and the most likely fit is kept.
    """
    X = _check_data(data)
    if n_components < 1:
        raise InputError(f'number of components must be >= 1, got {n_components}')
    if X.shape[0] < n_components:
        raise InsufficientDataError(
            f'{X.shape[0]} samples are fewer than the {n_components} components asked for; '
            'use fewer components or more demonstrations')
    offset, scale = _scaling(X)
    Z = (X - offset) / scale
    with _one_thread():
        return _unscale(_best_fit(Z, n_components, reg_covar, seed, n_init), offset, scale, Z)


def refine_gmm(data: NDArray[np.float64], model: GaussianMixtureModel,
               reg_covar: float = DEFAULT_MODEL_REG_COVAR,
               max_iter: int = DEFAULT_REFINE_ITER) -> GaussianMixtureModel:
    """Continue EM from ``model`` with the covariance floor ``reg_covar`` (standardised scale,
    as in :func:`fit_gmm`); same number of components."""
    X = _check_data(data)
    if X.shape[1] != model.n_dims:
        raise InputError(f'data have {X.shape[1]} columns, the model {model.n_dims}')
    if max_iter < 1:
        raise InputError(f'max_iter must be >= 1, got {max_iter}')
    offset, scale = _scaling(X)
    Z = (X - offset) / scale
    covariances = (model.covariances / np.outer(scale, scale)[None, :, :]
                   + reg_covar * np.eye(X.shape[1])[None, :, :])
    with _one_thread(), warnings.catch_warnings():
        warnings.simplefilter('ignore', ConvergenceWarning)
        try:
            precisions = np.linalg.inv(covariances)
            gm = GaussianMixture(n_components=model.n_components, covariance_type='full',
                                 reg_covar=reg_covar,
                                 weights_init=model.weights / model.weights.sum(),
                                 means_init=(model.means - offset) / scale,
                                 precisions_init=precisions, max_iter=max_iter)
            gm.fit(Z)
        except (ValueError, np.linalg.LinAlgError) as err:
            raise SingularCovarianceError(
                f'EM refinement with K={model.n_components} produced a singular covariance '
                f'({err}); increase reg_covar (now {reg_covar:g})') from err
        return _unscale(gm, offset, scale, Z)


def _k_range(n_samples: int, k_max: int) -> int:
    if k_max < 1:
        raise InputError(f'k_max must be >= 1, got {k_max}')
    return max(1, min(k_max, n_samples))


def select_order_exhaustive(data: NDArray[np.float64], k_max: int = DEFAULT_K_MAX,
                            reg_covar: float = DEFAULT_REG_COVAR,
                            seed: int = 0, n_init: int = DEFAULT_N_INIT) -> ModelOrderResult:
    """Reference: fit every K = 1..k_max on the full data and keep the minimum BIC.

    The fit at each K is the most likely of the ``n_init`` k-means seeds ``seed ..``.
    """
    started = time.perf_counter()
    X = _check_data(data)
    k_top = _k_range(X.shape[0], k_max)
    offset, scale = _scaling(X)
    Z = (X - offset) / scale
    bic: dict[int, float] = {}
    best: GaussianMixtureModel | None = None
    with _one_thread():
        for k in range(1, k_top + 1):
            model = _unscale(_best_fit(Z, k, reg_covar, seed, n_init), offset, scale, Z)
            bic[k] = model.bic
            if best is None or model.bic < best.bic:
                best = model
    assert best is not None
    return ModelOrderResult(best.n_components, bic, time.perf_counter() - started, best)


def select_order_fast(data: NDArray[np.float64], k_max: int = DEFAULT_K_MAX,
                      reg_covar: float = DEFAULT_REG_COVAR, seed: int = 0,
                      decimation: int | None = None, proxy_iter: int = DEFAULT_PROXY_ITER,
                      n_init: int = DEFAULT_N_INIT, patience: int = DEFAULT_PATIENCE,
                      prune_bic: float = DEFAULT_PRUNE_BIC,
                      prune_bic_confirm: float = DEFAULT_PRUNE_BIC_CONFIRM,
                      proxy_reg_covar: float = DEFAULT_PROXY_REG_COVAR) -> ModelOrderResult:
    """Fast BIC heuristic for the number of components.

    1. Proxy sweep (bracketing): nested models for K = 1..k_max grown by splitting the widest
       component, warm-started EM of at most ``proxy_iter`` iterations (``proxy_reg_covar``)
       on every ``decimation``-th sample (default: about 350 samples), each scored by its BIC on
       the FULL data. Its minimum K_p brackets the exhaustive minimum.
    2. Exact local descent: the exhaustive search's own fits (same data, same seeds, best of
       ``n_init`` restarts, same EM settings) at K_p, then at K_p - 1, K_p - 2, ... and
       K_p + 1, ... while the BIC improves, stopping in each direction after ``patience``
       consecutive K without improvement.
    3. Restart pruning: at a neighbouring K the remaining restarts are skipped once the best
       BIC so far is more than ``prune_bic`` above the incumbent (``prune_bic_confirm`` for a K
       past one that did not improve); that K then counts as no improvement.

    Every model this search returns is the exhaustive search's model at that K, so both agree
    whenever the exhaustive minimum is reached by the descent.
    """
    started = time.perf_counter()
    X = _check_data(data)
    n = X.shape[0]
    k_top = _k_range(n, k_max)
    if patience < 1:
        raise InputError(f'patience must be >= 1, got {patience}')
    if proxy_iter < 1:
        raise InputError(f'proxy_iter must be >= 1, got {proxy_iter}')
    offset, scale = _scaling(X)
    Z = (X - offset) / scale
    step = max(1, n // 350) if decimation is None else max(1, int(decimation))
    bic: dict[int, float] = {}
    models: dict[int, GaussianMixtureModel] = {}
    log_jacobian = n * float(np.sum(np.log(scale)))  # BIC in the units of data, as _unscale

    def evaluate(k: int, incumbent: float, threshold: float) -> float:
        best_gm, best_ll = None, -np.inf
        for gm, ll in _restarts(Z, k, reg_covar, seed, n_init):
            if ll > best_ll:
                best_gm, best_ll = gm, ll
            value = -2.0 * (best_ll - log_jacobian) + n_parameters(k, Z.shape[1]) * np.log(n)
            if value - incumbent > threshold:
                return np.inf  # clearly worse: the remaining restarts are skipped
        model = _unscale(best_gm, offset, scale, Z)
        bic[k], models[k] = model.bic, model
        return model.bic

    with _one_thread():
        proxy = _proxy_bic_curve(Z, Z[::step], k_top, max(reg_covar, proxy_reg_covar), seed,
                                 proxy_iter)
        k_proxy = min(proxy, key=proxy.__getitem__)
        k_best = k_proxy
        best_bic = evaluate(k_proxy, np.inf, np.inf)
        for direction in (-1, 1):
            k, misses = k_proxy, 0
            while misses < patience:
                k += direction
                if k < 1 or k > k_top:
                    break
                value = evaluate(k, best_bic, prune_bic if misses == 0 else prune_bic_confirm)
                if value < best_bic:
                    k_best, best_bic, misses = k, value, 0
                else:
                    misses += 1
    return ModelOrderResult(k_best, bic, time.perf_counter() - started, models[k_best])


def _split_largest(gm: GaussianMixture) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                  NDArray[np.float64]]:
    """Warm start for K+1: split the heaviest component along its principal axis."""
    weights, means, covs = gm.weights_.copy(), gm.means_.copy(), gm.covariances_.copy()
    j = int(np.argmax(weights * np.array([np.linalg.eigvalsh(c)[-1] for c in covs])))
    lam, vec = np.linalg.eigh(covs[j])
    offset = 0.5 * np.sqrt(max(lam[-1], 1e-12)) * vec[:, -1]
    shrunk = covs[j] - 0.75 * lam[-1] * np.outer(vec[:, -1], vec[:, -1])
    weights = np.append(weights, weights[j] / 2.0)
    weights[j] /= 2.0
    means = np.vstack([means, means[j] + offset])
    means[j] = means[j] - offset
    covs = np.concatenate([covs, shrunk[None]], axis=0)
    covs[j] = shrunk
    return weights, means, covs


def _proxy_bic_curve(Z: NDArray[np.float64], Zs: NDArray[np.float64], k_top: int,
                     reg_covar: float, seed: int, proxy_iter: int) -> dict[int, float]:
    """BIC on the full data Z of nested models grown by splitting, fitted on the subset Zs.

    A split whose EM fails on the subset (a component collapsing onto too few samples) is
    retried once with 100 x ``reg_covar``; if that fails too the curve ends there.
    """
    n, d = Z.shape
    proxy: dict[int, float] = {}
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', ConvergenceWarning)
        gm = _fit_scaled(Zs, 1, reg_covar, seed, max_iter=proxy_iter)
        proxy[1] = -2.0 * float(gm.score(Z)) * n + n_parameters(1, d) * np.log(n)
        for k in range(2, min(k_top, Zs.shape[0]) + 1):
            weights, means, covs = _split_largest(gm)
            for reg in (reg_covar, 100.0 * reg_covar):
                precisions = np.linalg.inv(covs + reg * np.eye(d)[None])
                trial = GaussianMixture(n_components=k, covariance_type='full', reg_covar=reg,
                                        weights_init=weights, means_init=means,
                                        precisions_init=precisions, max_iter=proxy_iter,
                                        random_state=seed)
                try:
                    trial.fit(Zs)
                except (ValueError, np.linalg.LinAlgError):
                    continue
                break
            else:
                break
            gm = trial
            proxy[k] = -2.0 * float(gm.score(Z)) * n + n_parameters(k, d) * np.log(n)
    return proxy


def time_indexed_data(times: NDArray[np.float64], demonstrations: NDArray[np.float64]
                      ) -> NDArray[np.float64]:
    """Stack aligned demonstrations (n_demos, T, D) with their time grid (T,) into (n*T, 1+D)."""
    Y = np.asarray(demonstrations, dtype=float)
    t = np.asarray(times, dtype=float)
    if Y.ndim != 3:
        raise InputError(f'demonstrations must be (n_demos, T, D), got shape {Y.shape}')
    if t.shape != (Y.shape[1],):
        raise InputError(f'time grid has shape {t.shape}, demonstrations have T={Y.shape[1]}')
    n, T, D = Y.shape
    return np.column_stack([np.tile(t, n), Y.reshape(n * T, D)])


def gmr(model: GaussianMixtureModel, inputs: NDArray[np.float64],
        in_dims: tuple[int, ...] = (0,)) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gaussian Mixture Regression, vectorised over all query points.

    inputs: (T,) or (T, I) values of the input dimensions ``in_dims`` (time for a time-indexed
    model). Returns the conditional mean (T, O) and covariance (T, O, O) of the other dimensions:
    mu_k(t) = mu_O + S_OI S_II^-1 (t - mu_I), S_k = S_OO - S_OI S_II^-1 S_IO,
    mean = sum_k h_k mu_k, cov = sum_k h_k (S_k + mu_k mu_k^T) - mean mean^T.
    """
    x = np.asarray(inputs, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    i_idx = np.asarray(in_dims, dtype=int)
    if x.shape[1] != i_idx.size:
        raise InputError(f'inputs have {x.shape[1]} columns, in_dims has {i_idx.size}')
    o_idx = np.setdiff1d(np.arange(model.n_dims), i_idx)
    mu_i = model.means[:, i_idx]  # (K, I)
    mu_o = model.means[:, o_idx]  # (K, O)
    S = model.covariances
    S_ii = S[:, i_idx][:, :, i_idx]  # (K, I, I)
    S_oi = S[:, o_idx][:, :, i_idx]  # (K, O, I)
    S_oo = S[:, o_idx][:, :, o_idx]  # (K, O, O)
    try:
        S_ii_inv = np.linalg.inv(S_ii)
    except np.linalg.LinAlgError as err:
        raise SingularCovarianceError(
            'input covariance of a component is singular; refit with a larger reg_covar') from err
    gain = np.einsum('koi,kij->koj', S_oi, S_ii_inv)  # (K, O, I)
    diff = x[:, None, :] - mu_i[None, :, :]  # (T, K, I)
    maha = np.einsum('tki,kij,tkj->tk', diff, S_ii_inv, diff)
    _, logdet = np.linalg.slogdet(S_ii)
    log_resp = (np.log(np.maximum(model.weights, 1e-300))[None, :]
                - 0.5 * (maha + logdet[None, :] + i_idx.size * np.log(2.0 * np.pi)))
    log_resp -= log_resp.max(axis=1, keepdims=True)
    h = np.exp(log_resp)
    h /= h.sum(axis=1, keepdims=True)  # (T, K)
    cond_means = mu_o[None, :, :] + np.einsum('koi,tki->tko', gain, diff)  # (T, K, O)
    cond_covs = S_oo - np.einsum('koi,kpi->kop', gain, S_oi)  # (K, O, O)
    mean = np.einsum('tk,tko->to', h, cond_means)
    second = (np.einsum('tk,kop->top', h, cond_covs)
              + np.einsum('tk,tko,tkp->top', h, cond_means, cond_means))
    cov = second - np.einsum('to,tp->top', mean, mean)
    cov = 0.5 * (cov + np.transpose(cov, (0, 2, 1)))
    return mean, cov
