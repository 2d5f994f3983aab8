"""The task-space pool T (eq. 3): every accepted demonstration mapped into every task space.

:func:`build_pool` checks the demonstrations (common object set, salient object among them),
resamples them (gaps interpolated or the demonstration rejected with its reason), builds the
task spaces of Table I and stacks, per demonstration, all task spaces side by side into one
(N_j, D) array whose columns are :attr:`TaskSpacePool.dimension_names`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .conflicts import conflict_groups
from .demonstration import RawDemonstration, check_demonstrations
from .errors import DemonstrationRejected, PoolError
from .resampling import ResampleConfig, resample
from .task_spaces import (
    KINDS,
    TaskSpace,
    build_task_spaces,
    make_space,
    map_demonstration,
    nearest_other,
)


@dataclass(frozen=True)
class PoolConfig:
    """Pool options: resampling, which kinds of Table I, role-based spaces, expected objects."""

    resample: ResampleConfig = field(default_factory=ResampleConfig)
    kinds: tuple[str, ...] = KINDS
    role_spaces: bool = True
    objects: tuple[str, ...] = ()


@dataclass
class PoolDemonstration:
    """One demonstration of the pool: ``values`` (N, D) on ``times`` (N,) = k * dt; the roles
    ``salient`` and ``other`` (the non-salient object nearest to the salient one)."""

    index: int
    times: NDArray[np.float64]
    values: NDArray[np.float64]
    salient: str | None
    other: str | None = None


@dataclass
class TaskSpacePool:
    """Task space definitions plus per demonstration an (N_j, D) array on a uniform grid."""

    task_spaces: list[TaskSpace]
    demonstrations: list[PoolDemonstration]
    dt: float
    objects: list[str]
    rejected: list[tuple[int, str]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._slices: dict[str, slice] = {}
        start = 0
        for s in self.task_spaces:
            self._slices[s.name] = slice(start, start + len(s.dims))
            start += len(s.dims)
        self._by_name = {s.name: s for s in self.task_spaces}

    @property
    def dimension_names(self) -> list[str]:
        """Every pool dimension as ``<task space>/<axis>``, in column order."""
        return [d for s in self.task_spaces for d in s.dimension_names]

    @property
    def salients(self) -> list[str | None]:
        """Salient object of each demonstration."""
        return [d.salient for d in self.demonstrations]

    @property
    def roles(self) -> list[tuple[str | None, str | None]]:
        """(salient, other) of each demonstration."""
        return [(d.salient, d.other) for d in self.demonstrations]

    def space(self, name: str) -> TaskSpace:
        """The task space called ``name``."""
        try:
            return self._by_name[name]
        except KeyError:
            raise PoolError(f'no task space {name!r} in the pool') from None

    def columns(self, name: str) -> slice:
        """Column slice of task space ``name`` in the demonstration arrays."""
        self.space(name)
        return self._slices[name]

    def trajectories(self, name: str) -> list[NDArray[np.float64]]:
        """T_ij for task space ``name`` and every demonstration j: list of (N_j, D_i)."""
        sl = self.columns(name)
        return [d.values[:, sl] for d in self.demonstrations]

    def description(self) -> dict[str, Any]:
        """The ``/task_space_pool/description`` mapping (docs/topics.md)."""
        return {
            'task_spaces': [
                {
                    'name': s.name,
                    'kind': s.kind,
                    'objects': list(s.objects),
                    'dims': list(s.dims),
                    'unit': s.unit,
                    'conflict_group': s.conflict_group,
                    'alias_of': s.alias_of,
                }
                for s in self.task_spaces
            ],
            'objects': list(self.objects),
            'salient_objects': {int(d.index): d.salient for d in self.demonstrations},
            'other_objects': {int(d.index): d.other for d in self.demonstrations},
            'demonstrations': [int(d.index) for d in self.demonstrations],
            'rejected': {int(i): r for i, r in self.rejected},
            'dt': float(self.dt),
            'conflict_groups': conflict_groups(self.task_spaces),
        }


def task_spaces_from_description(desc: dict[str, Any]) -> list[TaskSpace]:
    """The task space list of a description mapping (inverse of ``description``)."""
    try:
        spaces = [
            make_space(str(e['kind']), tuple(str(o) for o in e['objects']),
                       alias_of=str(e.get('alias_of', '') or ''))
            for e in desc['task_spaces']
        ]
    except (KeyError, TypeError) as err:
        raise PoolError(f'pool description lacks a task space field: {err}') from err
    for s, e in zip(spaces, desc['task_spaces'], strict=True):
        if s.name != e.get('name', s.name) or list(s.dims) != list(e.get('dims', s.dims)):
            raise PoolError(f'pool description entry {e!r} does not match its kind and objects')
    return spaces


def build_pool(raw: Sequence[RawDemonstration], config: PoolConfig | None = None,
               ) -> TaskSpacePool:
    """Check, resample and map ``raw`` into the task-space pool (module doc)."""
    config = config or PoolConfig()
    demos = list(raw)
    if config.objects:
        keep = set(config.objects)
        demos = [
            RawDemonstration(
                index=d.index,
                times=d.times,
                positions={n: p for n, p in d.positions.items() if n in keep},
                orientations={n: q for n, q in d.orientations.items() if n in keep},
                salient=d.salient,
            )
            for d in demos
        ]
        seen = {o for d in demos for o in d.objects}
        for o in config.objects:
            if o not in seen:
                raise PoolError(
                    f'object {o!r} was never seen in demonstrations '
                    f'{[d.index for d in demos]}; check the tracker colours or the objects list'
                )
    objects = check_demonstrations(demos)
    accepted = []
    rejected: list[tuple[int, str]] = []
    for d in demos:
        try:
            accepted.append(resample(d, config.resample))
        except DemonstrationRejected as err:
            rejected.append((err.index, err.reason))
    if not accepted:
        reasons = '; '.join(f'{i}: {r}' for i, r in rejected)
        raise PoolError(f'every demonstration was rejected ({reasons})')
    for d in accepted:
        d.other = nearest_other(d.salient, d.positions) if d.salient else None
    spaces = build_task_spaces(objects, [d.salient for d in accepted], config.kinds,
                               config.role_spaces, [d.other for d in accepted])
    pool_demos = [
        PoolDemonstration(
            index=d.index,
            times=d.times,
            values=np.hstack([map_demonstration(s, d, objects) for s in spaces]),
            salient=d.salient,
            other=d.other,
        )
        for d in accepted
    ]
    return TaskSpacePool(spaces, pool_demos, config.resample.dt, objects, rejected)
