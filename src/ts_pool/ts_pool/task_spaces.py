"""The task-space maps tau_i of Table I (eq. 1, A.1-A.5), named and role-based.

Task space names are ``<kind>[<obj>,...]``: ``A.1[red]`` absolute position, ``A.2[red]``
absolute orientation, ``A.3[red]`` position relative to the beginning, ``A.4[blue,red]`` relative
position of a pair (first minus second, names sorted), ``A.5[salient,green]`` position of the
salient object relative to ``green``. Role-based spaces use the roles ``salient`` (the salient
object of each demonstration) and ``other`` (the non-salient object nearest to the salient one
on average over the demonstration; in a two-object scene the object that is not salient), so
that demonstrations in which different objects move can agree (paper, leapfrog).

Dimensions are ``<task space>/<axis>``: positions have axes ``x, y, z`` (metres, world).
Orientations (A.2) have axes ``rx, ry`` (radians): the tilt vector, i.e. the rotation vector of the
minimal rotation taking world z onto the object's principal axis a,
``(rx, ry) = (-a_y, a_x) / |(a_x, a_y)| * acos(a_z)``; rotation about the principal axis is not
observable by the tracker and is not part of the pool.

Each task space also has a task Jacobian with respect to the raw object state: per object (in
sorted order) 3 position columns and 2 orientation columns (the tilt vector coordinates).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np
from numpy.typing import NDArray

from .errors import PoolError
from .resampling import ResampledDemonstration

KINDS = ('A.1', 'A.2', 'A.3', 'A.4', 'A.5')
ROLES = ('salient', 'other')
POSITION_AXES = ('x', 'y', 'z')
ORIENTATION_AXES = ('rx', 'ry')
RAW_COLUMNS_PER_OBJECT = 5


@dataclass(frozen=True)
class TaskSpace:
    """Definition of one task space of the pool.

    ``kind`` A.1..A.5 (Table I); ``objects`` object names or roles; ``dims`` axis names;
    ``unit`` 'm' or 'rad'; ``conflict_group`` the controlled quantity (spaces of the same group,
    after resolving roles, drive the same degrees of freedom); ``alias_of`` the named space a
    role-based space equals in every demonstration (roles resolve to the same objects), else ''.
    """

    name: str
    kind: str
    objects: tuple[str, ...]
    dims: tuple[str, ...]
    unit: str
    conflict_group: str
    alias_of: str = ''

    @property
    def role_based(self) -> bool:
        """True if any of the objects is a role (salient / other)."""
        return any(o in ROLES for o in self.objects)

    @property
    def dimension_names(self) -> list[str]:
        """``<task space>/<axis>`` for every dimension."""
        return [f'{self.name}/{axis}' for axis in self.dims]


def space_name(kind: str, objects: tuple[str, ...]) -> str:
    """``<kind>[<obj>,...]``."""
    return f'{kind}[{",".join(objects)}]'


def _group(kind: str, objects: tuple[str, ...]) -> str:
    if kind in ('A.1', 'A.3'):
        return f'position:{objects[0]}'
    if kind == 'A.2':
        return f'orientation:{objects[0]}'
    return f'relative:{",".join(objects)}'


def make_space(kind: str, objects: tuple[str, ...], alias_of: str = '') -> TaskSpace:
    """A TaskSpace of ``kind`` on ``objects`` with its dims, unit and conflict group."""
    if kind not in KINDS:
        raise PoolError(f'unknown task space kind {kind!r}; use one of {list(KINDS)}')
    n_obj = 2 if kind in ('A.4', 'A.5') else 1
    if len(objects) != n_obj:
        raise PoolError(f'{kind} needs {n_obj} object(s), got {list(objects)}')
    dims = ORIENTATION_AXES if kind == 'A.2' else POSITION_AXES
    unit = 'rad' if kind == 'A.2' else 'm'
    return TaskSpace(
        name=space_name(kind, objects),
        kind=kind,
        objects=tuple(objects),
        dims=dims,
        unit=unit,
        conflict_group=_group(kind, tuple(objects)),
        alias_of=alias_of,
    )


Roles = str | None | tuple[str | None, str | None]
"""Role assignment of one demonstration: the salient object, or (salient, other)."""


def split_roles(roles: Roles) -> tuple[str | None, str | None]:
    """(salient, other) of a role assignment."""
    if isinstance(roles, tuple):
        return roles
    return roles, None


def resolve(space: TaskSpace, roles: Roles, objects: list[str]) -> tuple[str, ...]:
    """The concrete objects of ``space`` in a demonstration with these roles.

    ``other`` is the given other object or, without one, the single non-salient object of a
    two-object scene.
    """
    salient, other = split_roles(roles)
    out = []
    for o in space.objects:
        if o == 'salient':
            if salient is None:
                raise PoolError(f'{space.name} needs a salient object, none was announced')
            out.append(salient)
        elif o == 'other':
            if other is None:
                rest = [n for n in objects if n != salient]
                if len(rest) != 1:
                    raise PoolError(f'{space.name} needs the other object of each demonstration '
                                    f'(scene has {objects})')
                other = rest[0]
            out.append(other)
        else:
            out.append(o)
    return tuple(out)


def nearest_other(salient: str, positions: dict[str, NDArray[np.float64]]) -> str | None:
    """The ``other`` role: the non-salient object closest to the salient one on average over
    the demonstration (in a two-object scene simply the other object)."""
    rest = sorted(n for n in positions if n != salient)
    if not rest or salient not in positions:
        return None
    p = positions[salient]
    dist = [float(np.mean(np.linalg.norm(positions[n] - p, axis=1))) for n in rest]
    return rest[int(np.argmin(dist))]


def build_task_spaces(
    objects: list[str],
    salients: list[str | None],
    kinds: tuple[str, ...] = KINDS,
    role_spaces: bool = True,
    others: list[str | None] | None = None,
) -> list[TaskSpace]:
    """Table I for all ``objects`` and all pairs, plus role-based spaces (see module doc).

    Role-based spaces need a salient object in every demonstration (``salients``): A.1, A.2,
    A.3 of ``salient`` and, when the ``other`` object is known in every demonstration (``others``;
    two-object scenes always), of ``other`` and A.5[salient,other]; with more than two objects
    also A.5[salient,o] for every object o that is never the salient one. A role space whose roles
    resolve to the same objects in every demonstration gets ``alias_of`` = the equal named space.
    """
    objs = sorted(objects)
    spaces: list[TaskSpace] = []
    for kind in ('A.1', 'A.2', 'A.3'):
        if kind in kinds:
            spaces += [make_space(kind, (o,)) for o in objs]
    if 'A.4' in kinds:
        spaces += [make_space('A.4', pair) for pair in combinations(objs, 2)]
    have_roles = role_spaces and bool(salients) and all(s is not None for s in salients)
    if not have_roles:
        return spaces
    if others is None or len(others) != len(salients) or any(o is None for o in others):
        # without positions: in a two-object scene the other object, else unknown
        others = [next((o for o in objs if o != s), None) if len(objs) == 2 else None
                  for s in salients]
    have_other = all(o is not None for o in others)
    constant = salients[0] if len(set(salients)) == 1 else None
    pairs = list(zip(salients, others, strict=True))
    constant_other = others[0] if have_other and len(set(pairs)) == 1 else None
    roles = ('salient', 'other') if have_other else ('salient',)
    for kind in ('A.1', 'A.2', 'A.3'):
        if kind in kinds:
            for role in roles:
                concrete = constant if role == 'salient' else constant_other
                alias = space_name(kind, (concrete,)) if concrete else ''
                spaces.append(make_space(kind, (role,), alias_of=alias))
    if 'A.5' in kinds:
        if have_other:
            alias = ''
            if constant and constant_other:
                alias = space_name('A.4', tuple(sorted((constant, constant_other))))
            spaces.append(make_space('A.5', ('salient', 'other'), alias_of=alias))
        if len(objs) > 2:
            for o in objs:
                if o in salients:
                    continue
                alias = space_name('A.4', tuple(sorted((constant, o)))) if constant else ''
                spaces.append(make_space('A.5', ('salient', o), alias_of=alias))
    return spaces


def tilt_vector(axes: NDArray[np.float64]) -> NDArray[np.float64]:
    """Principal axes (N, 3) -> tilt vectors (N, 2) radians (module doc)."""
    ax, ay, az = axes[:, 0], axes[:, 1], axes[:, 2]
    horizontal = np.hypot(ax, ay)
    angle = np.arccos(np.clip(az, -1.0, 1.0))
    scale = np.where(horizontal > 1e-12, angle / np.where(horizontal > 1e-12, horizontal, 1.0),
                     1.0)
    return np.stack([-ay * scale, ax * scale], axis=1)


def map_demonstration(space: TaskSpace, demo: ResampledDemonstration,
                      objects: list[str]) -> NDArray[np.float64]:
    """T_ij (eq. 3-4): the demonstration mapped into ``space``, shape (N, len(dims))."""
    conc = resolve(space, (demo.salient, demo.other), objects)
    pos = demo.positions
    if space.kind == 'A.1':  # A.1 absolute position
        return pos[conc[0]].copy()
    if space.kind == 'A.2':  # A.2 absolute orientation
        return tilt_vector(demo.axes[conc[0]])
    if space.kind == 'A.3':  # A.3 position relative to the beginning
        p = pos[conc[0]]
        return p - p[0]
    # A.4 relative positions, A.5 relative to the salient object
    return pos[conc[0]] - pos[conc[1]]


def task_jacobian(space: TaskSpace, roles: Roles, objects: list[str]) -> NDArray[np.float64]:
    """d tau / d raw state (len(dims), 5 * len(objects)) in a demonstration (module doc)."""
    objs = sorted(objects)
    conc = resolve(space, roles, objs)
    J = np.zeros((len(space.dims), RAW_COLUMNS_PER_OBJECT * len(objs)))

    def col(name: str, orientation: bool) -> int:
        return RAW_COLUMNS_PER_OBJECT * objs.index(name) + (3 if orientation else 0)

    if space.kind == 'A.2':
        c = col(conc[0], True)
        J[:, c:c + 2] = np.eye(2)
    elif space.kind in ('A.1', 'A.3'):
        c = col(conc[0], False)
        J[:, c:c + 3] = np.eye(3)
    else:
        c1, c2 = col(conc[0], False), col(conc[1], False)
        J[:, c1:c1 + 3] += np.eye(3)
        J[:, c2:c2 + 3] -= np.eye(3)
    return J
