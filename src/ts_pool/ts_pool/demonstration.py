"""Raw demonstrations R_j (eq. 2) and their segmentation into demonstrations.

A raw demonstration holds, per object, positions (world, metres) and orientations (quaternion
x, y, z, w whose local z axis is the principal axis) at the observation times; NaN marks a
sample in which the object was not seen. Segmentation is by time stamps where the boundaries are
stamped (``/demonstration/boundary``, or a bag's ``/demonstration/index`` at its log time): every
observation belongs to the demonstration whose boundary is the latest at or before its stamp.
Only a live, unstamped ``/demonstration/index`` cuts by arrival order. Index -1 (or any negative
number) means "between demonstrations". The same :class:`Segmenter` is fed by the pool node
(message callbacks) and by the offline path (bag messages in log-time order); with stamped
boundaries both cut the same segments whatever the arrival order.
"""

from __future__ import annotations

import bisect
import math
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from .errors import PoolError

Observation = tuple[NDArray[np.float64], NDArray[np.float64]]


@dataclass
class RawDemonstration:
    """One segment R_j of raw object observations (eq. 2).

    ``times`` (N,) seconds (increasing), ``positions[name]`` (N, 3) metres,
    ``orientations[name]`` (N, 4) quaternions x, y, z, w; NaN rows = not seen.
    ``salient`` is the salient object of this demonstration (None if none was announced);
    ``start_s`` the stamp of its start boundary where it was stamped (None otherwise), so that a
    demonstration recorded from its middle on is recognised (``resampling.resample``).
    """

    index: int
    times: NDArray[np.float64]
    positions: dict[str, NDArray[np.float64]]
    orientations: dict[str, NDArray[np.float64]]
    salient: str | None = None
    start_s: float | None = None

    @property
    def objects(self) -> list[str]:
        """Names of the objects seen at least once in this demonstration (sorted)."""
        return sorted(
            name for name, p in self.positions.items() if np.any(np.all(np.isfinite(p), axis=1))
        )


T = TypeVar('T')
# Stamp time a frame between demonstrations is kept for a start boundary that may still claim
# it. Boundaries can come seconds of stamp time after the frames they cut: a pool that discovers
# the boundary publisher late gets its latched boundaries 1.3 s wall after the first frames on a
# loaded machine, 6.5 s of stamp time at 5x replay (a clean-clone CI run lost demonstration 0
# that way with a 2 s window). Memory is the only cost: 30 s of 30 Hz frames from 2 sources.
REORDER_WINDOW_S = 30.0


@dataclass
class Segment(Generic[T]):
    """One demonstration's items as :class:`BoundaryCutter` hands them out."""

    index: int
    start_s: float | None  # its start boundary's stamp; None if unstamped
    items: list[tuple[float, str, T]]  # (stamp, source, item) in stamp order


@dataclass
class _Boundary:
    stamp: float
    index: int  # >= 0 starts demonstration ``index``, < 0 ends the running one
    complete: bool = False  # unstamped: every item before ``stamp`` has arrived already


class BoundaryCutter(Generic[T]):
    """Assigns stamped items to demonstrations by stamped boundaries.

    A boundary ``(stamp, n)`` says: from ``stamp`` on (same clock as the items' stamps),
    demonstration ``n`` runs (``n < 0``: none). Item ``(t, x)`` belongs to demonstration ``n`` if
    the latest boundary at or before ``t`` started ``n``, whatever the order in which items and
    boundaries arrive: DDS keeps the order within one topic only, so a frame may arrive before
    the boundary that precedes it or after the one that follows it. A demonstration is handed out
    by :meth:`ready` once its end boundary is known and every source has delivered an item
    stamped at or after that end (its items are then complete), or when forced (a grace time, the
    end of a bag). Items between demonstrations are kept for ``reorder_window_s`` of stamp time
    in case a late start boundary claims them; items older than the last handed-out end are
    late and counted in :attr:`late`.
    """

    def __init__(self, reorder_window_s: float = REORDER_WINDOW_S) -> None:
        self._window = float(reorder_window_s)
        self._bounds: list[_Boundary] = []
        self._items: list[tuple[float, str, T]] = []
        self._newest: dict[str, float] = {}
        self._closed_until = -math.inf
        self._skip: set[int] = set()
        self.late = 0
        self.stamped = False

    @property
    def newest(self) -> float:
        """The newest item stamp of any source (-inf before the first item)."""
        return max(self._newest.values(), default=-math.inf)

    @property
    def open_index(self) -> int | None:
        """Demonstration of the latest boundary, None between demonstrations."""
        if not self._bounds or self._bounds[-1].index < 0:
            return None
        return self._bounds[-1].index

    @property
    def pending_ends(self) -> int:
        """Demonstrations whose end boundary is known but which are not handed out yet."""
        return sum(1 for a, _ in zip(self._bounds, self._bounds[1:], strict=False)
                   if a.index >= 0)

    @property
    def pending_end(self) -> float | None:
        """Stamp of the first pending demonstration's end boundary (None if none is pending)."""
        for a, b in zip(self._bounds, self._bounds[1:], strict=False):
            if a.index >= 0:
                return b.stamp
        return None

    def open_length(self) -> int:
        """Items of the open demonstration (stamped at or after its start)."""
        index = self.open_index
        if index is None:
            return 0
        start = self._bounds[-1].stamp
        return len(self._items) - bisect.bisect_left(self._items, start, key=lambda e: e[0])

    def expect(self, source: str) -> None:
        """A source that will deliver but may not have yet (a transient-local history reader
        not yet served): demonstrations are not complete before it delivered an item at or after
        their end, as for a source that has delivered already."""
        self._newest.setdefault(source, -math.inf)

    def behind(self, source: str, reference: str) -> bool:
        """Whether ``source`` (a topic's transient-local history reader) is still catching up
        with ``reference`` (the same topic's live reader): it has delivered nothing yet, or
        nothing as new as ``reference``'s newest item. A history served to a late joiner comes
        seconds after the live samples, in bursts, on a loaded machine."""
        newest = self._newest.get(source, -math.inf)
        return newest == -math.inf or newest < self._newest.get(reference, -math.inf)

    def skip(self, indices: set[int]) -> None:
        """Never hand out these demonstrations (a restarted pool has them from its restart
        state; a publisher's history may deliver their frames again)."""
        self._skip |= {int(i) for i in indices}

    def skip_ended_by(self, stamp_s: float) -> None:
        """Never hand out the demonstrations that end at or before ``stamp_s``."""
        for start, end in zip(self._bounds, self._bounds[1:], strict=False):
            if start.index >= 0 and end.stamp <= stamp_s:
                self._skip.add(start.index)

    def boundary(self, stamp_s: float, index: int) -> None:
        """A stamped boundary: demonstration ``index`` (< 0: none) from ``stamp_s`` on. The
        first one makes the cutter ignore unstamped changes (a source that publishes both)."""
        if not self.stamped:
            self._bounds = [b for b in self._bounds if not b.complete]
            self.stamped = True
        self._insert(float(stamp_s), index, complete=False)

    def index(self, index: int) -> None:
        """An unstamped index change (a live ``/demonstration/index``): a boundary just after the
        newest item so far, so later arrivals belong to ``index``; ignored once stamped
        boundaries came."""
        if not self.stamped:
            self._insert(math.nextafter(self.newest, math.inf), index, complete=True)

    def _insert(self, stamp_s: float, index: int, complete: bool) -> None:
        if math.isnan(stamp_s) or stamp_s < self._closed_until:
            return  # inside a demonstration already handed out (a late joiner's history)
        index = int(index) if index >= 0 else -1
        k = bisect.bisect_left(self._bounds, stamp_s, key=lambda b: b.stamp)
        if k < len(self._bounds) and self._bounds[k].stamp == stamp_s:
            self._bounds[k] = _Boundary(stamp_s, index, complete)
        else:
            self._bounds.insert(k, _Boundary(stamp_s, index, complete))
        # a repeated announcement of the running state is no boundary
        merged = [self._bounds[0]]
        for b in self._bounds[1:]:
            if b.index == merged[-1].index:
                merged[-1].complete |= b.complete
                continue
            merged.append(b)
        self._bounds = merged

    def add(self, stamp_s: float, item: T, source: str = '') -> bool:
        """One stamped item; False if it is dropped (not finite, late, or not newer than the
        last item of the same source)."""
        stamp_s = float(stamp_s)
        if not math.isfinite(stamp_s):
            return False
        if stamp_s <= self._newest.get(source, -math.inf):
            return False
        self._newest[source] = stamp_s
        if stamp_s < self._closed_until:
            self.late += 1
            return False
        bisect.insort(self._items, (stamp_s, source, item), key=lambda e: e[0])
        return True

    def ready(self, force: bool = False) -> list[Segment[T]]:
        """The demonstrations that are complete (all ended ones if ``force``), in stamp order;
        empty ones are left out."""
        out: list[Segment[T]] = []
        while len(self._bounds) >= 2:
            start, end = self._bounds[0], self._bounds[1]
            if start.index >= 0:
                # no source yet: its frames may still come (a history after the boundaries)
                complete = (force or end.complete
                            or (bool(self._newest)
                                and all(t >= end.stamp for t in self._newest.values())))
                if not complete:
                    break
                lo = bisect.bisect_left(self._items, start.stamp, key=lambda e: e[0])
                hi = bisect.bisect_left(self._items, end.stamp, key=lambda e: e[0])
                if hi > lo and start.index not in self._skip:
                    out.append(Segment(start.index, None if start.complete else start.stamp,
                                       self._items[lo:hi]))
                del self._items[:hi]
                self._closed_until = end.stamp
            self._bounds.pop(0)
        self._prune()
        return out

    def finish(self) -> list[Segment[T]]:
        """Everything, including the open demonstration (end of the stream)."""
        out = self.ready(force=True)
        if self._bounds and self._bounds[0].index >= 0:
            start = self._bounds[0]
            lo = bisect.bisect_left(self._items, start.stamp, key=lambda e: e[0])
            if lo < len(self._items) and start.index not in self._skip:
                out.append(Segment(start.index, None if start.complete else start.stamp,
                                   self._items[lo:]))
        self._items = []
        self._bounds = self._bounds[-1:] if self._bounds and self._bounds[-1].index < 0 else []
        self._closed_until = max(self._closed_until, self.newest)
        return out

    def _prune(self) -> None:
        """Forget items no start boundary can still claim: before the first pending start, and
        older than the reorder window."""
        keep_from = self.newest - self._window
        for b in self._bounds:
            if b.index >= 0:
                keep_from = min(keep_from, b.stamp)
                break
        k = bisect.bisect_left(self._items, keep_from, key=lambda e: e[0])
        if k:
            del self._items[:k]


class Segmenter:
    """Cuts a stream of object observations into raw demonstrations.

    Two kinds of boundary, fed in arrival order: stamped ones (:meth:`boundary`, from
    ``/demonstration/boundary`` or, offline, a bag's ``/demonstration/index`` at its log time),
    which cut by the frames' own stamps whatever the arrival order (:class:`BoundaryCutter`), and
    unstamped ones (:meth:`index`, a live ``/demonstration/index``), which cut by arrival order:
    a frame belongs to the index announced latest before it arrived. Once a stamped boundary has
    been seen, unstamped ones are ignored (a source that publishes both). Every event returns the
    demonstrations it completes.

    The salient object of a demonstration is the one announced as salient (arrival order) when
    its first frame arrived: the teacher shakes the object before demonstrating (paper V-A), and
    during the movement the saliency of another object may rise. If none was announced by then,
    the one current in most frames of the demonstration (ties: the first).
    """

    def __init__(self, reorder_window_s: float = REORDER_WINDOW_S) -> None:
        self._cutter: BoundaryCutter[tuple[dict[str, Observation], str | None]] = (
            BoundaryCutter(reorder_window_s))
        self._salient: str | None = None
        self._salient_of: dict[int, str] = {}  # set from outside, e.g. for recovered ones

    @property
    def current_index(self) -> int | None:
        """Index of the demonstration being recorded, None between demonstrations."""
        return self._cutter.open_index

    @property
    def current_length(self) -> int:
        """Number of observation frames in the open demonstration."""
        return self._cutter.open_length()

    @property
    def pending_ends(self) -> int:
        """Ended demonstrations still waiting for their last frames."""
        return self._cutter.pending_ends

    @property
    def pending_end(self) -> float | None:
        """Stamp at which the first ended-but-waiting demonstration ended (None: none waits);
        a frame stamped before it is one of that demonstration's last frames, still coming."""
        return self._cutter.pending_end

    @property
    def late_frames(self) -> int:
        """Frames dropped because their demonstration had been handed out already."""
        return self._cutter.late

    def expect(self, source: str) -> None:
        """A source that will deliver but may not have yet (see :meth:`BoundaryCutter.expect`).
        """
        self._cutter.expect(source)

    def behind(self, source: str, reference: str) -> bool:
        """See :meth:`BoundaryCutter.behind`."""
        return self._cutter.behind(source, reference)

    def skip(self, indices: set[int]) -> None:
        """Never hand out these demonstrations again (reloaded from the restart state)."""
        self._cutter.skip(indices)

    def historical_boundary(self, stamp_s: float, index: int) -> list[RawDemonstration]:
        """A boundary sent before this segmenter's node existed (a latched history): the
        demonstrations that had ended by then are not recovered from frames that a publisher's
        history may deliver, because their salient object (unstamped) is not known any more;
        the one still running is."""
        demos = self.boundary(stamp_s, index)
        self._cutter.skip_ended_by(stamp_s)
        return demos

    def set_salient(self, index: int, name: str | None) -> None:
        """The salient object of demonstration ``index``, known otherwise (a node that joined
        while it ran gets its frames from a history, long after they were sent)."""
        if name:
            self._salient_of[int(index)] = name
        else:
            self._salient_of.pop(int(index), None)

    def salient(self, name: str) -> None:
        """A ``/attention/salient_object`` value ('' = none)."""
        self._salient = name.strip() or None

    def boundary(self, stamp_s: float, index: int) -> list[RawDemonstration]:
        """A stamped boundary: demonstration ``index`` (< 0: none) from ``stamp_s`` on."""
        self._cutter.boundary(stamp_s, index)
        return self._take(self._cutter.ready())

    def index(self, index: int) -> list[RawDemonstration]:
        """An unstamped ``/demonstration/index`` value (ignored once stamped boundaries came)."""
        self._cutter.index(index)
        return self._take(self._cutter.ready())

    def observe(self, stamp_s: float, observations: Mapping[str, Observation],
                source: str = '') -> list[RawDemonstration]:
        """One ``/tracker/objects``-layout frame from topic ``source``."""
        self._cutter.add(stamp_s, (dict(observations), self._salient), source)
        return self._take(self._cutter.ready()) if self._cutter.stamped else []

    def close_ended(self) -> list[RawDemonstration]:
        """Hand out every ended demonstration now (its last frames did not come in time)."""
        return self._take(self._cutter.ready(force=True))

    def finish(self) -> list[RawDemonstration]:
        """Close everything, the open demonstration too (end of the stream)."""
        return self._take(self._cutter.finish())

    def _take(self, segments: list[Segment[tuple[dict[str, Observation], str | None]]],
              ) -> list[RawDemonstration]:
        demos = []
        for segment in segments:
            times: list[float] = []
            frames: list[dict[str, Observation]] = []
            salients: list[str | None] = []
            for t, _source, (observations, salient) in segment.items:
                if times and t == times[-1]:  # two sources at one instant: one frame
                    frames[-1].update(observations)
                    continue
                times.append(t)
                frames.append(dict(observations))
                salients.append(salient)
            salient = self._salient_of.get(segment.index) or _salient_of(salients)
            demos.append(frames_to_demonstration(segment.index, times, frames, salient,
                                                 segment.start_s))
        return demos


def _salient_of(per_frame: list[str | None]) -> str | None:
    if not per_frame or per_frame[0] is not None:
        return per_frame[0] if per_frame else None
    votes = Counter(v for v in per_frame if v is not None)
    if not votes:
        return None
    best = max(votes.values())
    return next(v for v in per_frame if v is not None and votes[v] == best)


def frames_to_demonstration(
    index: int,
    times: list[float],
    frames: list[dict[str, Observation]],
    salient: str | None,
    start_s: float | None = None,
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
        start_s=start_s,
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
