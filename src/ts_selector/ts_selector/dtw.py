"""Multi-dimensional Euclidean Dynamic Time Warping (paper section V-B).

The DTW distance between a (n, D) and b (m, D) is
``DTW(a, b) = sqrt(min over warping paths P of sum_{(k,l) in P} |a_k - b_l|^2)`` (no window,
steps (1,0), (0,1), (1,1), path from (0,0) to (n-1,m-1)), the definition of dtaidistance's
``dtw_ndim`` whose C core is the reference (``reference_distance``; the tests hold both equal).

:func:`batch_dtw` is this package's own implementation: all pairs of one batch at once, the
cumulative cost matrix filled anti-diagonal by anti-diagonal with numpy over (pairs x diagonal
cells), then every optimal path traced back for all pairs together. It returns the distances,
the warping paths and the per-step squared distances along them (needed for alignment and for
the variance criterion's statistic). It is exact (equal distances and paths, tested) but slower
than the C core (bench/bench_dtw.py), so :func:`run` defaults to the ``dtaidistance`` backend,
:func:`reference_dtw`, which returns the same :class:`PairResult` from dtaidistance's C path.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from dtaidistance import dtw_ndim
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


def reference_dtw(pairs: Sequence[tuple[Series, Series]]) -> list[PairResult]:
    """The same results as :func:`batch_dtw` from dtaidistance's C ``warping_path`` (the
    per-step costs are evaluated along its path)."""
    out = []
    for a, b in pairs:
        a = np.ascontiguousarray(a, dtype=np.double)
        b = np.ascontiguousarray(b, dtype=np.double)
        path = np.asarray(dtw_ndim.warping_path(a, b, use_c=True), dtype=np.int64)
        diff = a[path[:, 0]] - b[path[:, 1]]
        cost = np.einsum('ld,ld->l', diff, diff)
        out.append(PairResult(distance=float(np.sqrt(cost.sum())), path=path, step_cost=cost))
    return out


BACKENDS = {'dtaidistance': reference_dtw, 'numpy': batch_dtw}


def run(pairs: Sequence[tuple[Series, Series]], backend: str = 'dtaidistance',
        ) -> list[PairResult]:
    """DTW of ``pairs`` with ``backend`` ('dtaidistance': the C core, default; 'numpy': this
    package's batched implementation). Both give the same distances and paths."""
    try:
        fn = BACKENDS[backend]
    except KeyError:
        raise ValueError(
            f'unknown DTW backend {backend!r}; use one of {sorted(BACKENDS)}') from None
    return fn(pairs)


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
    out = np.zeros((J, J))
    for (j, k), r in pairwise(series, backend).items():
        out[j, k] = out[k, j] = r.distance
    return out


def warping_path(a: Series, b: Series, backend: str = 'dtaidistance') -> NDArray[np.int64]:
    """Optimal warping path between a and b, (L, 2) index pairs."""
    return run([(a, b)], backend)[0].path
