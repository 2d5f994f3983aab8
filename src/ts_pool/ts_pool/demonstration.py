"""Raw demonstrations R_j (eq. 2) and their segmentation by ``/demonstration/index``.

A raw demonstration holds, per object, positions (world, metres) and orientations (quaternion
x, y, z, w whose local z axis is the principal axis) at the observation times; NaN marks a
sample in which the object was not seen. Segmentation is by arrival order: every observation
belongs to the demonstration whose index was the latest one announced before it; index -1 (or any
negative number) means "between demonstrations". The same :class:`Segmenter` is fed by the pool
node (message callbacks) and by the offline path (bag messages in log-time order), so both cut the
same segments.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .errors import PoolError

Observation = tuple[NDArray[np.float64], NDArray[np.float64]]


@dataclass
class RawDemonstration:
    """One segment R_j of raw object observations (eq. 2).

    ``times`` (N,) seconds (increasing), ``positions[name]`` (N, 3) metres,
    ``orientations[name]`` (N, 4) quaternions x, y, z, w; NaN rows = not seen.
    ``salient`` is the salient object of this demonstration (None if none was announced).
    """

    index: int
    times: NDArray[np.float64]
    positions: dict[str, NDArray[np.float64]]
    orientations: dict[str, NDArray[np.float64]]
    salient: str | None = None

    @property
    def objects(self) -> list[str]:
        """Names of the objects seen at least once in this demonstration (sorted)."""
        return sorted(
            name for name, p in self.positions.items() if np.any(np.all(np.isfinite(p), axis=1))
        )


@dataclass
class _OpenSegment:
    index: int
    times: list[float] = field(default_factory=list)
    frames: list[dict[str, Observation]] = field(default_factory=list)
    salient_per_frame: list[str | None] = field(default_factory=list)


class Segmenter:
    """Cuts a stream of observations into raw demonstrations by ``/demonstration/index``.

    Feed :meth:`index`, :meth:`salient` and :meth:`observe` in arrival order; :meth:`index`
    returns the demonstration closed by the change (or None), :meth:`finish` closes the open one.
    The salient object of a demonstration is the one announced as salient when its first frame
    arrives: the teacher shakes the object before demonstrating (paper V-A), and during the
    movement the saliency of another object may rise. If none was announced by then, the one
    current in most frames of the demonstration (ties: the first).
    """

    def __init__(self) -> None:
        self._open: _OpenSegment | None = None
        self._salient: str | None = None

    @property
    def current_index(self) -> int | None:
        """Index of the demonstration being recorded, None between demonstrations."""
        return None if self._open is None else self._open.index

    @property
    def current_length(self) -> int:
        """Number of observation frames in the open demonstration."""
        return 0 if self._open is None else len(self._open.times)

    def salient(self, name: str) -> None:
        """A ``/attention/salient_object`` value ('' = none)."""
        self._salient = name.strip() or None

    def index(self, index: int) -> RawDemonstration | None:
        """A ``/demonstration/index`` value; returns the demonstration it closes, if any."""
        if self._open is not None and self._open.index == index:
            return None
        closed = self.finish()
        if index >= 0:
            self._open = _OpenSegment(index=index)
        return closed

    def observe(self, stamp_s: float, observations: Mapping[str, Observation]) -> None:
        """One ``/tracker/objects`` frame; ignored between demonstrations and if not newer."""
        seg = self._open
        if seg is None or not np.isfinite(stamp_s):
            return
        if seg.times and stamp_s <= seg.times[-1]:
            return
        seg.times.append(float(stamp_s))
        seg.frames.append(dict(observations))
        seg.salient_per_frame.append(self._salient)

    def finish(self) -> RawDemonstration | None:
        """Close the open demonstration (end of stream); None if there is none or it is empty."""
        seg = self._open
        self._open = None
        if seg is None or not seg.times:
            return None
        salient = seg.salient_per_frame[0]
        if salient is None:
            votes = Counter(v for v in seg.salient_per_frame if v is not None)
            if votes:
                best = max(votes.values())
                salient = next(v for v in seg.salient_per_frame
                               if v is not None and votes[v] == best)
        return frames_to_demonstration(seg.index, seg.times, seg.frames, salient)


def frames_to_demonstration(
    index: int,
    times: list[float],
    frames: list[dict[str, Observation]],
    salient: str | None,
) -> RawDemonstration:
    """Per-frame observation dicts -> arrays with NaN where an object was not seen."""
    names = sorted({name for frame in frames for name in frame})
    n = len(times)
    positions = {name: np.full((n, 3), np.nan) for name in names}
    orientations = {name: np.full((n, 4), np.nan) for name in names}
    for k, frame in enumerate(frames):
        for name, (p, q) in frame.items():
            positions[name][k] = p
            orientations[name][k] = q
    return RawDemonstration(
        index=index,
        times=np.asarray(times, dtype=float),
        positions=positions,
        orientations=orientations,
        salient=salient,
    )


def check_demonstrations(demos: list[RawDemonstration]) -> list[str]:
    """The common object set of all demonstrations; raises PoolError naming what differs."""
    if not demos:
        raise PoolError('no demonstrations: the input holds no /demonstration/index segment')
    ref = demos[0].objects
    if not ref:
        raise PoolError(f'demonstration {demos[0].index}: no object was ever seen')
    for demo in demos[1:]:
        objs = demo.objects
        if objs != ref:
            missing = sorted(set(ref) - set(objs))
            extra = sorted(set(objs) - set(ref))
            raise PoolError(
                f'demonstrations have different object sets: demonstration {demos[0].index} '
                f'has {ref}, demonstration {demo.index} has {objs} '
                f'(missing {missing}, extra {extra})'
            )
    for demo in demos:
        if demo.salient is not None and demo.salient not in ref:
            raise PoolError(
                f'demonstration {demo.index}: salient object {demo.salient!r} is not among '
                f'the objects {ref}'
            )
    return ref
