"""Conflict detection between task spaces, both ways of paper section III.

1. Predefined conflict groups. Every task space belongs to a ``conflict_group`` naming the
   quantity it controls (``position:<o>`` for A.1/A.3, ``orientation:<o>`` for A.2,
   ``relative:<a>,<b>`` for A.4/A.5). Known beforehand from the definitions alone: spaces of the
   same group conflict, and position-type groups that close a loop in the graph whose nodes are
   the world and the objects (A.1/A.3 = edge world-o, A.4/A.5 = edge a-b) conflict, e.g. A.1[a],
   A.1[b] and A.4[a,b] (the paper's example). Roles are resolved per demonstration (the
   ``salients`` arguments take, per demonstration, the salient object or (salient, other)).
2. Row rank of the stacked task Jacobian of the candidate set (per demonstration, since roles
   may resolve differently): conflicting iff ``rank < rows``, with
   ``rank = #{singular values s > RANK_TOLERANCE * max(s)}``; RANK_TOLERANCE = 1e-9 (the
   Jacobians are integer matrices, so any rank drop gives exact zeros up to round-off).
The two are equal by construction; ``test_conflicts.py`` checks it on the paper's example and
on random candidate sets.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .task_spaces import Roles, TaskSpace, resolve, task_jacobian

RANK_TOLERANCE = 1e-9


def _assignments(salients: Iterable[Roles]) -> list[Roles]:
    out: list[Roles] = []
    for s in salients:
        if s not in out:
            out.append(s)
    return out or [None]


def _needs_roles(spaces: Sequence[TaskSpace]) -> bool:
    return any(s.role_based for s in spaces)


def jacobian_full_row_rank(
    spaces: Sequence[TaskSpace], objects: list[str], salients: Iterable[Roles]
) -> bool:
    """True iff the stacked task Jacobian has full row rank in every demonstration."""
    if not spaces:
        return True
    assignments: list[Roles] = _assignments(salients) if _needs_roles(spaces) else [None]
    for salient in assignments:
        J = np.vstack([task_jacobian(s, salient, objects) for s in spaces])
        sv = np.linalg.svd(J, compute_uv=False)
        rank = int(np.sum(sv > RANK_TOLERANCE * sv.max())) if sv.size and sv.max() > 0 else 0
        if rank < J.shape[0]:
            return False
    return True


def _find(parent: dict[str, str], node: str) -> str:
    while parent.setdefault(node, node) != node:
        parent[node] = parent[parent[node]]
        node = parent[node]
    return node


def predefined_conflict(
    spaces: Sequence[TaskSpace], objects: list[str], salients: Iterable[Roles]
) -> bool:
    """True iff the candidate set conflicts by the predefined group rules (module doc)."""
    assignments: list[Roles] = _assignments(salients) if _needs_roles(spaces) else [None]
    for salient in assignments:
        parents: dict[str, dict[str, str]] = {'position': {}, 'orientation': {}}
        for space in spaces:
            conc = resolve(space, salient, objects)
            if space.kind == 'A.2':
                graph, a, b = parents['orientation'], 'world', conc[0]
            elif space.kind in ('A.1', 'A.3'):
                graph, a, b = parents['position'], 'world', conc[0]
            else:
                graph, a, b = parents['position'], conc[0], conc[1]
            ra, rb = _find(graph, a), _find(graph, b)
            if ra == rb:
                return True
            graph[ra] = rb
    return False


def conflict_groups(spaces: Sequence[TaskSpace]) -> dict[str, list[str]]:
    """Group name -> names of the task spaces in it (as written in the pool description)."""
    groups: dict[str, list[str]] = {}
    for s in spaces:
        groups.setdefault(s.conflict_group, []).append(s.name)
    return groups


def _rank(J: np.ndarray) -> int:
    if J.size == 0:
        return 0
    sv = np.linalg.svd(J, compute_uv=False)
    return int(np.sum(sv > RANK_TOLERANCE * sv.max())) if sv.max() > 0 else 0


def redundant(
    candidate: TaskSpace,
    basis: Sequence[TaskSpace],
    objects: list[str],
    salients: Iterable[Roles],
) -> bool:
    """True iff the rows of ``candidate``'s Jacobian lie in the span of the ``basis`` rows in
    every demonstration, i.e. the basis spaces (for example the selected spaces plus the task
    spaces that stay constant) already determine the candidate's trajectory."""
    if not basis:
        return False
    spaces = [*basis, candidate]
    assignments: list[Roles] = _assignments(salients) if _needs_roles(spaces) else [None]
    for salient in assignments:
        B = np.vstack([task_jacobian(s, salient, objects) for s in basis])
        C = task_jacobian(candidate, salient, objects)
        if _rank(np.vstack([B, C])) > _rank(B):
            return False
    return True
