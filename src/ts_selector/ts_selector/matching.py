"""Matching a selection against a scenario's ``expected_task_spaces`` (kind and objects).

A selected task space matches an entry ``{kind, objects}`` when the kinds are equal and the
objects are equal (for A.4 as a set: the relative position of a pair does not depend on the
order for similarity). ``equivalent_task_spaces`` (ts_sim scenarios) lists, entry by entry,
an alternative name of each expected space (e.g. A.5[salient,other] for A.4[red,blue] when the
same object is salient in every demonstration). A selection is correct when it has exactly one
task space per expected entry, each matching the entry or its equivalent.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ts_pool.pool import TaskSpacePool


def _key(kind: str, objects: Sequence[str]) -> tuple[str, Any]:
    return (kind, frozenset(objects)) if kind == 'A.4' else (kind, tuple(objects))


def matches_expected(
    selected: Sequence[str],
    pool: TaskSpacePool,
    expected: Sequence[Mapping[str, Any]],
    equivalents: Sequence[Mapping[str, Any]] = (),
) -> bool:
    """True iff ``selected`` is exactly the expected set (module doc)."""
    if len(selected) != len(expected):
        return False
    slots = []
    for i, e in enumerate(expected):
        alts = [e]
        if len(equivalents) == len(expected):
            alts.append(equivalents[i])
        else:
            alts.extend(equivalents)
        slots.append({_key(str(a['kind']), [str(o) for o in a['objects']]) for a in alts})
    free = list(range(len(slots)))
    for name in selected:
        space = pool.space(name)
        key = _key(space.kind, space.objects)
        hit = next((i for i in free if key in slots[i]), None)
        if hit is None:
            return False
        free.remove(hit)
    return not free


def signature(selected: Sequence[str], pool: TaskSpacePool) -> str:
    """Sorted kinds of the selected spaces joined by '+', e.g. 'A.2+A.4' ('none' if empty)."""
    return '+'.join(sorted(pool.space(n).kind for n in selected)) or 'none'
