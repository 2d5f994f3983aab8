"""Learning a movement in the selected task spaces: time-indexed GMM, BIC order, GMR.

Input: the DTW-aligned demonstrations (J, T, D) in the selected dimensions on a common time grid
(T,) and the Task Blending Matrix diagonal (T, D) from the selector (eq. 7/8). If no blending
is given, eq. 7 is applied to the GMR variance.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ts_reproduction.errors import InputError, NoSelectionError
from ts_reproduction.gmm import (
    DEFAULT_K_MAX,
    DEFAULT_MODEL_REG_COVAR,
    DEFAULT_REG_COVAR,
    GaussianMixtureModel,
    ModelOrderResult,
    fit_gmm,
    gmr,
    refine_gmm,
    select_order_exhaustive,
    select_order_fast,
    time_indexed_data,
)

POSITION_KINDS = ('A.1', 'A.3', 'A.4', 'A.5')
_NAME = re.compile(r'^(A\.[1-5])\[([^\]]+)\]$')


@dataclass(frozen=True)
class TaskSpaceSpec:
    """A task space as reproduction needs it: name, kind (Table I), objects (or roles), axes."""

    name: str
    kind: str
    objects: tuple[str, ...]
    dims: tuple[str, ...]

    @classmethod
    def parse(cls, name: str, dims: tuple[str, ...] = ('x', 'y', 'z')) -> TaskSpaceSpec:
        """Build from a pool name such as ``A.5[salient,other]``."""
        m = _NAME.match(name.strip())
        if not m:
            raise InputError(f'task space name {name!r} is not of the form A.<n>[obj,...]')
        return cls(name=name.strip(), kind=m.group(1),
                   objects=tuple(o.strip() for o in m.group(2).split(',')), dims=tuple(dims))

    @property
    def dimension_names(self) -> list[str]:
        return [f'{self.name}/{a}' for a in self.dims]


@dataclass
class LearningInput:
    """Aligned demonstrations (J, T, D) on ``times`` (T,) with their dimension names."""

    times: NDArray[np.float64]
    aligned: NDArray[np.float64]
    dimension_names: list[str]
    task_spaces: list[TaskSpaceSpec]
    blending: NDArray[np.float64] | None = None

    def validate(self) -> None:
        if not self.task_spaces or not self.dimension_names:
            raise NoSelectionError('no task space was selected; there is nothing to learn '
                                   '(check the selector scores)')
        Y = np.asarray(self.aligned, dtype=float)
        T = np.asarray(self.times).shape[0]
        if Y.ndim != 3 or Y.shape[1] != T or Y.shape[2] != len(self.dimension_names):
            raise InputError(f'aligned demonstrations have shape {Y.shape}, expected '
                             f'(J, {T}, {len(self.dimension_names)})')
        if Y.shape[0] < 1:
            raise InputError('no demonstration to learn from')
        if not np.all(np.isfinite(Y)):
            raise InputError('aligned demonstrations contain NaN; fill gaps before learning')
        if self.blending is not None:
            B = np.asarray(self.blending, dtype=float)
            if B.shape != (T, len(self.dimension_names)) or not np.all(np.isfinite(B)):
                raise InputError(f'blending has shape {B.shape} or NaN, expected '
                                 f'({T}, {len(self.dimension_names)}) finite values')
        known = {d for s in self.task_spaces for d in s.dimension_names}
        unknown = [d for d in self.dimension_names if d not in known]
        if unknown:
            raise InputError(f'dimensions {unknown[:3]} belong to no given task space')


@dataclass
class LearnedMovement:
    """GMM of [t, x] and its GMR: mean (T, D), covariance (T, D, D), blending (T, D)."""

    times: NDArray[np.float64]
    dimension_names: list[str]
    task_spaces: list[TaskSpaceSpec]
    model: GaussianMixtureModel
    order: ModelOrderResult
    mean: NDArray[np.float64]
    covariance: NDArray[np.float64]
    blending: NDArray[np.float64]

    def columns(self, space: TaskSpaceSpec) -> list[int]:
        return [self.dimension_names.index(d) for d in space.dimension_names]


def variance_blending(std: NDArray[np.float64], w_max: float = 1.0,
                      sigma_max: NDArray[np.float64] | float | None = None
                      ) -> NDArray[np.float64]:
    """Eq. 7: B_ii = w_max - w_max / sigma_max * sigma_t below sigma_max, else 0.

    std: (T, D) inter-trial standard deviation. ``sigma_max`` defaults per dimension to twice
    the largest standard deviation over time, so that every dimension keeps a positive weight
    and the weights rank the phases by their variance.
    """
    s = np.asarray(std, dtype=float)
    if sigma_max is None:
        smax = 2.0 * np.max(s, axis=0, keepdims=True)
        smax[smax <= 0] = 1.0
    else:
        smax = np.broadcast_to(np.asarray(sigma_max, dtype=float), s.shape)
    return np.where(s < smax, w_max - w_max / smax * s, 0.0)


def learn_movement(inp: LearningInput, k_max: int = DEFAULT_K_MAX,
                   reg_covar: float = DEFAULT_REG_COVAR, seed: int = 0,
                   exhaustive: bool = False, n_components: int | None = None,
                   n_init: int = 1,
                   model_reg_covar: float = DEFAULT_MODEL_REG_COVAR) -> LearnedMovement:
    """Fit the time-indexed GMM (BIC order unless ``n_components``) and regress over time.

    The order is chosen on fits with ``reg_covar``; the reproduced model continues EM from the
    chosen fit with the larger floor ``model_reg_covar`` (``gmm.DEFAULT_MODEL_REG_COVAR``);
    ``order.model`` keeps the fit the order was chosen on.
    """
    inp.validate()
    X = time_indexed_data(inp.times, inp.aligned)
    if n_components is not None:
        chosen = fit_gmm(X, n_components, reg_covar, seed, n_init)
        order = ModelOrderResult(n_components, {n_components: chosen.bic}, 0.0, chosen)
    else:
        search = select_order_exhaustive if exhaustive else select_order_fast
        order = search(X, k_max=k_max, reg_covar=reg_covar, seed=seed, n_init=n_init)
    model = order.model
    if model_reg_covar > reg_covar:
        model = refine_gmm(X, model, model_reg_covar)
    mean, cov = gmr(model, np.asarray(inp.times, dtype=float))
    if inp.blending is not None:
        blending = np.asarray(inp.blending, dtype=float)
    else:
        std = np.sqrt(np.maximum(np.diagonal(cov, axis1=1, axis2=2), 0.0))
        blending = variance_blending(std)
    return LearnedMovement(times=np.asarray(inp.times, dtype=float),
                           dimension_names=list(inp.dimension_names),
                           task_spaces=list(inp.task_spaces), model=model, order=order,
                           mean=mean, covariance=cov, blending=blending)
