"""Multi-dimensional Euclidean Dynamic Time Warping (paper section V-B).

The DTW distance between a (n, D) and b (m, D) is
``DTW(a, b) = sqrt(min over warping paths P of sum_{(k,l) in P} |a_k - b_l|^2)`` (no window,
steps (1,0), (0,1), (1,1), path from (0,0) to (n-1,m-1)), the definition of dtaidistance's
``dtw_ndim`` whose C core is the reference (``reference_distance``; the tests hold both equal).

Two backends give the same :class:`PairResult` (distance, warping path, squared distance of
every path step: what alignment and the variance criterion's statistic need); the choice is the
``backend`` argument everywhere, default ``'dtaidistance'`` (``VarianceConfig.dtw_backend``):

- ``'dtaidistance'`` (:func:`reference_dtw`): dtaidistance's C core. Every pair is one call of
  its C function ``dtw_warping_path_ndim`` (the function behind ``dtw_ndim.warping_path``: the
  accumulated cost matrix, then the optimal path traced back through it) on one contiguous
  float64 array holding every series of the batch once, with the path written into one
  preallocated index buffer; the paths are then reversed, and the per-step costs gathered, for
  all pairs in one numpy step. The call goes through ``ctypes`` into dtaidistance's compiled
  extension (C API ``dd_dtw.h``, settings from its ``dtw_settings_default``), which skips the
  Python wrapper's per-call argument checks and its Python list of index tuples. Before the
  first use the C API is checked against dtaidistance's own wrapper on a test pair (same path,
  same distance); if it cannot be loaded or disagrees (another dtaidistance version), the same
  results come from the wrapper, ``dtw_ndim.warping_path`` per pair
  (:func:`c_api_available` says which). Distances only (medoid of the alignment,
  :func:`distances`) use its ``dtw_distance_ndim`` (``dtw_ndim.distance``) the same way.
- ``'numpy'`` (:func:`batch_dtw`): this package's own implementation, the documented fallback
  that needs no compiled code: all pairs of one batch at once, the cumulative cost matrix filled
  anti-diagonal by anti-diagonal with numpy over (pairs x diagonal cells), then every optimal
  path traced back for all pairs together. Exact (equal distances and paths, tested) but 4-14x
  slower than the C core's distance matrix (bench/bench_dtw.py).

Distances come from the C core's accumulated cost (equal to ``dtw_ndim.distance`` bit for bit);
``sqrt(sum(step_cost))`` along the path equals them to round-off (~1e-15 relative).
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from dtaidistance import dtw_cc, dtw_ndim
from numpy.typing import NDArray

Series = NDArray[np.float64]


@dataclass
class PairResult:
    """One pair: ``distance`` DTW(a, b); ``path`` (L, 2) index pairs (into a, into b);
    ``step_cost`` (L,) squared Euclidean distance at every path step."""

    distance: float
    path: NDArray[np.int64]
    step_cost: NDArray[np.float64]


def reference_distance(a: Series, b: Series) -> float:
    """dtaidistance's C ``dtw_ndim.distance`` (the reference)."""
    return float(dtw_ndim.distance(np.ascontiguousarray(a, dtype=np.double),
                                   np.ascontiguousarray(b, dtype=np.double), use_c=True))


def batch_dtw(pairs: Sequence[tuple[Series, Series]]) -> list[PairResult]:
    """DTW of every (a, b) in ``pairs`` (same D within the batch; lengths may differ)."""
    P = len(pairs)
    if P == 0:
        return []
    D = pairs[0][0].shape[1]
    n = np.array([len(a) for a, _ in pairs])
    m = np.array([len(b) for _, b in pairs])
    N, M = int(n.max()), int(m.max())
    A = np.zeros((P, N, D))
    B = np.zeros((P, M, D))
    for p, (a, b) in enumerate(pairs):
        A[p, : len(a)] = a
        B[p, : len(b)] = b
    # squared Euclidean cost C[p, i, j], then in anti-diagonal layout Cd[s, i, p] = cost of
    # cell (i-1, s-i-1) of pair p
    S = N + M + 1
    ss, ii = np.meshgrid(np.arange(S), np.arange(N + 1), indexing='ij')
    jj = ss - ii
    valid = (ii >= 1) & (jj >= 1) & (jj <= M)
    C = np.zeros((P, N, M))
    for k in range(D):  # sum of squared differences, exact for identical samples
        diff = A[:, :, None, k] - B[:, None, :, k]
        C += diff * diff
    Cd = np.full((S, N + 1, P), np.inf)
    Cd[valid] = C.reshape(P, -1)[:, (ii[valid] - 1) * M + (jj[valid] - 1)].T
    # cumulative cost in the same layout: Rd[s, i, p] = R[i, s - i], where R[i, j] is the
    # cumulative cost of cell (i-1, j-1) and row/column 0 is the border; the three predecessors
    # of a diagonal are contiguous slices of the two previous diagonals.
    Rd = np.full((S, N + 1, P), np.inf)
    Rd[0, 0] = 0.0
    for s in range(2, S):
        i0, i1 = max(1, s - M), min(N, s - 1)
        if i0 > i1:
            continue
        best = np.minimum(Rd[s - 2, i0 - 1:i1], Rd[s - 1, i0 - 1:i1])  # (i-1,j-1), (i-1,j)
        np.minimum(best, Rd[s - 1, i0:i1 + 1], out=best)  # (i, j-1)
        np.add(Cd[s, i0:i1 + 1], best, out=Rd[s, i0:i1 + 1])
    # trace back all pairs together from (n, m)
    rows = np.arange(P)
    i, j = n.copy(), m.copy()
    steps_i, steps_j = [i - 1], [j - 1]
    active = (i > 1) | (j > 1)
    while np.any(active):
        diag = Rd[i + j - 2, i - 1, rows]
        up = Rd[i + j - 1, i - 1, rows]
        left = Rd[i + j - 1, i, rows]
        choice = np.argmin(np.stack([diag, up, left]), axis=0)
        di = np.where(choice == 2, 0, 1)
        dj = np.where(choice == 1, 0, 1)
        i = np.where(active, i - di, i)
        j = np.where(active, j - dj, j)
        steps_i.append(np.where(active, i - 1, -1))
        steps_j.append(np.where(active, j - 1, -1))
        active = (i > 1) | (j > 1)
    SI = np.stack(steps_i, axis=1)[:, ::-1]
    SJ = np.stack(steps_j, axis=1)[:, ::-1]
    total = Rd[n + m, n, rows]
    out = []
    for p in range(P):
        keep = SI[p] >= 0
        path = np.stack([SI[p, keep], SJ[p, keep]], axis=1).astype(np.int64)
        out.append(PairResult(distance=float(np.sqrt(total[p])), path=path,
                              step_cost=Cd[path[:, 0] + path[:, 1] + 2, path[:, 0] + 1, p]))
    return out


class _Settings(ctypes.Structure):
    """``DTWSettings`` of dtaidistance's ``dd_dtw.h`` (filled by ``dtw_settings_default``)."""

    _fields_ = [('window', ctypes.c_ssize_t), ('max_dist', ctypes.c_double),
                ('max_step', ctypes.c_double), ('max_length_diff', ctypes.c_ssize_t),
                ('penalty', ctypes.c_double), ('psi_1b', ctypes.c_ssize_t),
                ('psi_1e', ctypes.c_ssize_t), ('psi_2b', ctypes.c_ssize_t),
                ('psi_2e', ctypes.c_ssize_t), ('use_pruning', ctypes.c_bool),
                ('inner_dist', ctypes.c_int)]


class _CApi:
    """dtaidistance's C functions ``dtw_warping_path_ndim`` and ``dtw_distance_ndim``."""

    def __init__(self) -> None:
        lib = ctypes.CDLL(dtw_cc.__file__)
        ptr, size = ctypes.c_void_p, ctypes.c_ssize_t
        lib.dtw_settings_default.restype = _Settings
        lib.dtw_settings_default.argtypes = []
        self.settings = lib.dtw_settings_default()
        self.settings_ref = ctypes.byref(self.settings)
        self.path = lib.dtw_warping_path_ndim
        self.path.restype = ctypes.c_double
        self.path.argtypes = [ptr, size, ptr, size, ptr, ptr, ptr, ctypes.c_int,
                              ctypes.POINTER(_Settings)]
        self.distance = lib.dtw_distance_ndim
        self.distance.restype = ctypes.c_double
        self.distance.argtypes = [ptr, size, ptr, size, ctypes.c_int, ctypes.POINTER(_Settings)]


_C_API: list[_CApi | None] = []


def _c_api() -> _CApi | None:
    """The checked C API, or None when it cannot be used (loaded and checked once)."""
    if not _C_API:
        api: _CApi | None
        try:
            api = _CApi()
        except (OSError, AttributeError):
            api = None
        if api is not None:
            rng = np.random.default_rng(0)
            a, b = rng.normal(size=(9, 3)), rng.normal(size=(12, 3))
            ref_path, ref_dist = dtw_cc.warping_path_ndim(a, b, ndim=3, include_distance=True)
            st, ia, ib = _index_pairs([(a, b)])
            r = _c_batch(st, ia, ib, api)[0]
            if not (np.array_equal(r.path, np.asarray(ref_path)) and r.distance == ref_dist
                    and _c_distances(st, ia, ib, api)[0] == dtw_cc.distance_ndim(a, b)):
                api = None
        _C_API.append(api)
    return _C_API[0]


def c_api_available() -> bool:
    """True when the ``'dtaidistance'`` backend calls dtaidistance's C API directly (False:
    through its Python wrapper, same results)."""
    return _c_api() is not None


@dataclass
class PairBatch:
    """DTW of P pairs in flat arrays: ``distance`` (P,); the path steps of pair p are the rows
    ``bounds[p]:bounds[p + 1]`` of ``path`` (L_total, 2) and ``step_cost`` (L_total,)."""

    distance: NDArray[np.float64]
    bounds: NDArray[np.intp]
    path: NDArray[np.int64]
    step_cost: NDArray[np.float64]

    def __len__(self) -> int:
        return len(self.distance)

    def __getitem__(self, p: int) -> PairResult:
        e0, e1 = int(self.bounds[p]), int(self.bounds[p + 1])
        return PairResult(distance=float(self.distance[p]), path=self.path[e0:e1],
                          step_cost=self.step_cost[e0:e1])

    def results(self) -> list[PairResult]:
        """One :class:`PairResult` per pair (views into the flat arrays)."""
        b = self.bounds.tolist()
        return [PairResult(distance=d, path=self.path[e0:e1], step_cost=self.step_cost[e0:e1])
                for d, e0, e1 in zip(self.distance.tolist(), b[:-1], b[1:], strict=True)]

    def part(self, p0: int, p1: int) -> PairBatch:
        """Pairs p0 .. p1 - 1 (views)."""
        e0, e1 = int(self.bounds[p0]), int(self.bounds[p1])
        return PairBatch(distance=self.distance[p0:p1], bounds=self.bounds[p0:p1 + 1] - e0,
                         path=self.path[e0:e1], step_cost=self.step_cost[e0:e1])

    @classmethod
    def of(cls, results: Sequence[PairResult]) -> PairBatch:
        """The batch of ``results`` (copied into flat arrays)."""
        lengths = [len(r.path) for r in results]
        bounds = np.zeros(len(results) + 1, dtype=np.intp)
        np.cumsum(lengths, out=bounds[1:])
        return cls(distance=np.array([r.distance for r in results], dtype=np.float64),
                   bounds=bounds,
                   path=(np.concatenate([r.path for r in results]).astype(np.int64)
                         if results else np.zeros((0, 2), dtype=np.int64)),
                   step_cost=(np.concatenate([r.step_cost for r in results])
                              if results else np.zeros(0)))


@dataclass
class _Stacked:
    """Series of one D in one contiguous float64 (rows, D) array; series q is the rows
    ``start[q]:start[q] + length[q]``."""

    values: NDArray[np.float64]
    start: NDArray[np.intp]
    length: NDArray[np.intp]

    @classmethod
    def of(cls, series: Sequence[Series]) -> _Stacked:
        arrays = [np.asarray(x, dtype=np.float64) for x in series]
        if any(x.ndim != 2 for x in arrays) or len({x.shape[1] for x in arrays}) > 1:
            raise ValueError(f'DTW needs (n, D) series of one D, got shapes '
                             f'{sorted({x.shape for x in arrays})}')
        length = np.array([len(x) for x in arrays], dtype=np.intp)
        if np.any(length == 0):
            raise ValueError('DTW of an empty series')
        start = np.zeros(len(arrays), dtype=np.intp)
        np.cumsum(length[:-1], out=start[1:])
        return cls(values=np.ascontiguousarray(np.concatenate(arrays)), start=start,
                   length=length)


def _index_pairs(pairs: Sequence[tuple[Series, Series]],
                 ) -> tuple[_Stacked, NDArray[np.intp], NDArray[np.intp]]:
    """Every distinct series of ``pairs`` once (by identity) and each pair's two indices."""
    index: dict[int, int] = {}
    series: list[Series] = []
    ab = np.empty((2, len(pairs)), dtype=np.intp)
    for p, pair in enumerate(pairs):
        for side, x in enumerate(pair):
            q = index.get(id(x))
            if q is None:
                q = index[id(x)] = len(series)
                series.append(x)
            ab[side, p] = q
    return _Stacked.of(series), ab[0], ab[1]


def _c_batch(st: _Stacked, ia: NDArray[np.intp], ib: NDArray[np.intp], api: _CApi,
             ) -> PairBatch:
    """DTW of the pairs (series ia[p], series ib[p]) of ``st`` through the C API."""
    P = len(ia)
    if P == 0:
        return PairBatch.of([])
    values, dims = st.values, st.values.shape[1]
    sa, na, sb, nb = st.start[ia], st.length[ia], st.start[ib], st.length[ib]
    # The C function writes a path from its end. The pairs are computed last to first, each
    # path right after the previous one in ij, so that ij read backwards holds every path
    # forwards, in pair order: no copy.
    capacity = int(np.sum(na + nb))
    ij = np.empty((2, capacity), dtype=np.intp)
    isz = ij.itemsize
    from_at, to_at = ij.ctypes.data, ij.ctypes.data + capacity * isz
    out_length = ctypes.c_ssize_t()
    length_at = ctypes.addressof(out_length)
    dist = np.empty(P)
    length = [0] * P
    row = dims * values.itemsize
    a_at = (values.ctypes.data + sa * row).tolist()
    b_at = (values.ctypes.data + sb * row).tolist()
    n_a, n_b = na.tolist(), nb.tolist()
    fn, settings = api.path, api.settings_ref
    used = 0
    for p in range(P - 1, -1, -1):
        dist[p] = fn(a_at[p], n_a[p], b_at[p], n_b[p], from_at + used, to_at + used, length_at,
                     dims, settings)
        length[p] = out_length.value
        used += out_length.value * isz
    bounds = np.zeros(P + 1, dtype=np.intp)
    np.cumsum(length, out=bounds[1:])
    path = ij[:, int(bounds[-1]) - 1::-1].T.astype(np.int64, copy=False)
    # the squared distance of every step
    diff = np.take(values, np.repeat(sa, length) + path[:, 0], axis=0)
    diff -= np.take(values, np.repeat(sb, length) + path[:, 1], axis=0)
    return PairBatch(distance=dist, bounds=bounds, path=path,
                     step_cost=np.einsum('ld,ld->l', diff, diff))


def _c_distances(st: _Stacked, ia: NDArray[np.intp], ib: NDArray[np.intp], api: _CApi,
                 ) -> NDArray[np.float64]:
    """DTW distances of the pairs (series ia[p], series ib[p]) of ``st`` through the C API."""
    values, dims = st.values, st.values.shape[1]
    row = dims * values.itemsize
    fn, settings = api.distance, api.settings_ref
    return np.array([fn(pa, la, pb, lb, dims, settings) for pa, la, pb, lb in zip(
        (values.ctypes.data + st.start[ia] * row).tolist(), st.length[ia].tolist(),
        (values.ctypes.data + st.start[ib] * row).tolist(), st.length[ib].tolist(),
        strict=True)], dtype=np.float64)


def _by_dims(pairs: Sequence[tuple[Series, Series]]) -> dict[int, list[int]]:
    """Pair indices by the dimensionality D of their series."""
    groups: dict[int, list[int]] = {}
    for p, (a, b) in enumerate(pairs):
        sa, sb = np.shape(a), np.shape(b)
        if len(sa) != 2 or len(sb) != 2 or sa[1] != sb[1]:
            raise ValueError(f'DTW pair {p}: series must be (n, D) with the same D, got '
                             f'{sa} and {sb}')
        groups.setdefault(sa[1], []).append(p)
    return groups


def _wrapper_dtw(pairs: Sequence[tuple[Series, Series]]) -> list[PairResult]:
    """:func:`reference_dtw` through dtaidistance's Python wrapper, one call per pair."""
    out = []
    for a, b in pairs:
        a = np.ascontiguousarray(a, dtype=np.double)
        b = np.ascontiguousarray(b, dtype=np.double)
        path, dist = dtw_cc.warping_path_ndim(a, b, ndim=a.shape[1], include_distance=True)
        path = np.asarray(path, dtype=np.int64)
        diff = a[path[:, 0]] - b[path[:, 1]]
        out.append(PairResult(distance=float(dist), path=path,
                              step_cost=np.einsum('ld,ld->l', diff, diff)))
    return out


def reference_dtw(pairs: Sequence[tuple[Series, Series]]) -> list[PairResult]:
    """The same results as :func:`batch_dtw` from dtaidistance's C core (module doc): its
    distance and optimal path, the per-step costs evaluated along the path."""
    api = _c_api()
    if api is None:
        return _wrapper_dtw(pairs)
    out: list[PairResult] = [None] * len(pairs)  # type: ignore[list-item]
    for idx in _by_dims(pairs).values():
        st, ia, ib = _index_pairs([pairs[p] for p in idx])
        for p, r in zip(idx, _c_batch(st, ia, ib, api).results(), strict=True):
            out[p] = r
    return out


BACKENDS = {'dtaidistance': reference_dtw, 'numpy': batch_dtw}


def _check_backend(backend: str) -> None:
    if backend not in BACKENDS:
        raise ValueError(f'unknown DTW backend {backend!r}; use one of {sorted(BACKENDS)}')


def run(pairs: Sequence[tuple[Series, Series]], backend: str = 'dtaidistance',
        ) -> list[PairResult]:
    """DTW of ``pairs`` with ``backend`` ('dtaidistance': the C core, default; 'numpy': this
    package's batched implementation). Both give the same distances and paths."""
    _check_backend(backend)
    return BACKENDS[backend](pairs)


def all_pairs(groups: Sequence[Sequence[Series]], backend: str = 'dtaidistance') -> PairBatch:
    """DTW of every pair j < k within every group of series (all of one D), in the order
    group 0: (0,1), (0,2), ..., (J-2,J-1), then group 1, ... (``len(groups) * J (J-1) / 2``
    pairs when every group holds J series)."""
    _check_backend(backend)
    triu: dict[int, NDArray[np.intp]] = {}
    ab, first = [], 0
    for g in groups:
        if len(g) not in triu:
            triu[len(g)] = np.array(np.triu_indices(len(g), 1), dtype=np.intp)
        ab.append(first + triu[len(g)])
        first += len(g)
    ia, ib = np.concatenate(ab, axis=1) if ab else np.zeros((2, 0), dtype=np.intp)
    flat = [x for g in groups for x in g]
    api = _c_api() if backend == 'dtaidistance' else None
    if api is None:
        return PairBatch.of(run([(flat[a], flat[b]) for a, b in zip(ia, ib, strict=True)],
                                backend))
    if len(ia) == 0:
        return PairBatch.of([])
    return _c_batch(_Stacked.of(flat), ia, ib, api)


def distances(pairs: Sequence[tuple[Series, Series]], backend: str = 'dtaidistance',
              ) -> NDArray[np.float64]:
    """DTW distances of ``pairs`` only (no paths): the C core's distance function for
    'dtaidistance', :func:`batch_dtw` for 'numpy'."""
    _check_backend(backend)
    api = _c_api() if backend == 'dtaidistance' else None
    if api is None:
        return np.array([r.distance for r in run(pairs, backend)], dtype=np.float64)
    out = np.empty(len(pairs))
    for idx in _by_dims(pairs).values():
        out[idx] = _c_distances(*_index_pairs([pairs[p] for p in idx]), api)
    return out


def pairwise(series: Sequence[Series], backend: str = 'dtaidistance',
             ) -> dict[tuple[int, int], PairResult]:
    """DTW of all pairs j < k of ``series`` (each (n_j, D))."""
    keys = [(j, k) for j in range(len(series)) for k in range(j + 1, len(series))]
    results = run([(series[j], series[k]) for j, k in keys], backend)
    return dict(zip(keys, results, strict=True))


def distance_matrix(series: Sequence[Series], backend: str = 'dtaidistance',
                    ) -> NDArray[np.float64]:
    """Symmetric (J, J) matrix of DTW distances between all pairs of ``series``."""
    J = len(series)
    rows, cols = np.triu_indices(J, 1)
    out = np.zeros((J, J))
    if len(rows):
        out[rows, cols] = distances([(series[j], series[k]) for j, k in zip(rows, cols,
                                                                            strict=True)],
                                    backend)
        out[cols, rows] = out[rows, cols]
    return out


def medoid_paths(series: Sequence[Series], backend: str = 'dtaidistance',
                 ) -> tuple[int, list[NDArray[np.int64] | None]]:
    """The medoid of ``series`` (least summed DTW distance to the others, first on ties) and
    the warping path of every series to it (None for the medoid itself): distances for all
    pairs, paths for the J - 1 pairs the alignment needs."""
    m = distance_matrix(series, backend)
    ref = int(np.argmin(m.sum(axis=1)))
    others = [j for j in range(len(series)) if j != ref]
    paths: list[NDArray[np.int64] | None] = [None] * len(series)
    for j, r in zip(others, run([(series[j], series[ref]) for j in others], backend),
                    strict=True):
        paths[j] = r.path
    return ref, paths


def warping_path(a: Series, b: Series, backend: str = 'dtaidistance') -> NDArray[np.int64]:
    """Optimal warping path between a and b, (L, 2) index pairs."""
    return run([(a, b)], backend)[0].path
