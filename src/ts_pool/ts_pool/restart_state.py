"""Restart state of the pool: the closed raw demonstrations R_j (eq. 2) on disk.

The pool node keeps its demonstrations in memory; a pool that is killed and restarted would
lose them and publish a pool of only the demonstrations that close after the restart. With a
``state_dir`` every closed demonstration is also written to disk as a small rosbag2 MCAP folder
(``ts_rosbag.BagWriter``), and a starting pool reloads them, rebuilds the pool and re-publishes
it, so that the selector ends with the same pool as without the restart.

Layout of ``state_dir``: one closed bag per demonstration, ``<seq>_demonstration_<index>/``
(``seq`` counts up over the life of the folder; a later bag of the same index replaces an earlier
one, as in the node). Each bag holds two messages:

- ``/task_space_pool/restart/demonstration`` (``std_msgs/msg/String``): YAML with ``index``,
  ``salient``, ``objects`` (column order), ``frames`` and ``start_s`` (the start boundary's
  stamp, null if unstamped);
- ``/task_space_pool/restart/samples`` (``std_msgs/msg/Float64MultiArray``): a (frames,
  1 + 7 * objects) row-major table, per row the time (s) and per object x, y, z (m) and the
  quaternion x, y, z, w; NaN = not seen. float64 values are carried exactly.

A bag is written under a hidden temporary name and renamed when closed, so a kill during the
write leaves no half demonstration behind (the temporary folder is removed at the next load).

What a restart loses: the frames of a demonstration that was open when the pool died (it is not
closed, so it is not on disk) and every frame published while no pool was running. The restarted
pool gets the current ``/demonstration/index`` (latched) and records the rest of the open
demonstration, which then starts late. Encoding uses rosbags' pure-Python CDR, so this module
imports neither rclpy nor message classes.
"""

from __future__ import annotations

import re
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from ts_rosbag import BagError, BagWriter, open_bag
from ts_rosbag.types import TYPESTORE

from .demonstration import RawDemonstration
from .errors import PoolError

DESCRIPTION_TOPIC = '/task_space_pool/restart/demonstration'
SAMPLES_TOPIC = '/task_space_pool/restart/samples'
STRING = 'std_msgs/msg/String'
FLOAT64_ARRAY = 'std_msgs/msg/Float64MultiArray'
_BAG_NAME = re.compile(r'^(\d{6})_demonstration_(-?\d+)$')
_TMP_PREFIX = '.writing_'
_COLUMNS = 7  # x, y, z, qx, qy, qz, qw per object


class RestartStateError(PoolError):
    """The restart state folder cannot be used (not a folder, not writable)."""


@dataclass(frozen=True)
class LoadedState:
    """What :meth:`RestartState.load` found: demonstrations in closing order, and problems
    (one line per unreadable bag, which is skipped)."""

    demonstrations: list[RawDemonstration]
    problems: list[str]


def encode_demonstration(demo: RawDemonstration) -> tuple[bytes, bytes]:
    """A raw demonstration -> CDR bytes of (description String, samples Float64MultiArray)."""
    names = sorted(demo.positions)
    times = np.asarray(demo.times, dtype=np.float64).reshape(-1)
    n = times.size
    table = np.empty((n, 1 + _COLUMNS * len(names)), dtype=np.float64)
    table[:, 0] = times
    for k, name in enumerate(names):
        table[:, 1 + _COLUMNS * k:4 + _COLUMNS * k] = demo.positions[name]
        table[:, 4 + _COLUMNS * k:1 + _COLUMNS * (k + 1)] = demo.orientations[name]
    text = yaml.safe_dump({'index': int(demo.index), 'salient': demo.salient,
                           'objects': names, 'frames': int(n),
                           'start_s': None if demo.start_s is None else float(demo.start_s)},
                          sort_keys=False)
    t = TYPESTORE.types
    description = t[STRING](data=text)
    layout = t['std_msgs/msg/MultiArrayLayout'](
        dim=[t['std_msgs/msg/MultiArrayDimension'](label='frames', size=n, stride=table.size),
             t['std_msgs/msg/MultiArrayDimension'](label='time,objects*(x,y,z,qx,qy,qz,qw)',
                                                   size=table.shape[1],
                                                   stride=table.shape[1])],
        data_offset=0)
    samples = t[FLOAT64_ARRAY](layout=layout, data=table.reshape(-1))
    return (bytes(TYPESTORE.serialize_cdr(description, STRING)),
            bytes(TYPESTORE.serialize_cdr(samples, FLOAT64_ARRAY)))


def decode_demonstration(description: bytes, samples: bytes) -> RawDemonstration:
    """The inverse of :func:`encode_demonstration`; PoolError if the two do not fit."""
    text = TYPESTORE.deserialize_cdr(bytes(description), STRING).data
    try:
        meta = yaml.safe_load(text)
        index, salient = int(meta['index']), meta['salient']
        names, n = [str(o) for o in meta['objects']], int(meta['frames'])
        start_s = None if meta.get('start_s') is None else float(meta['start_s'])
    except (yaml.YAMLError, KeyError, TypeError, ValueError) as err:
        raise PoolError(f'restart state description is malformed ({err}): {text!r}') from None
    data = np.asarray(TYPESTORE.deserialize_cdr(bytes(samples), FLOAT64_ARRAY).data,
                      dtype=np.float64)
    width = 1 + _COLUMNS * len(names)
    if data.size != n * width:
        raise PoolError(f'restart state of demonstration {index}: {data.size} values, expected '
                        f'{n} frames x {width} columns')
    table = data.reshape(n, width)
    positions = {name: table[:, 1 + _COLUMNS * k:4 + _COLUMNS * k].copy()
                 for k, name in enumerate(names)}
    orientations = {name: table[:, 4 + _COLUMNS * k:1 + _COLUMNS * (k + 1)].copy()
                    for k, name in enumerate(names)}
    return RawDemonstration(index, table[:, 0].copy(), positions, orientations,
                            None if salient is None else str(salient), start_s)


class RestartState:
    """The closed demonstrations of one pool session in ``state_dir`` (created if missing)."""

    def __init__(self, state_dir: str | Path) -> None:
        self.path = Path(state_dir)
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise RestartStateError(f'state_dir {self.path} cannot be created: {err}') from None
        if not self.path.is_dir():
            raise RestartStateError(f'state_dir {self.path} is not a folder')
        self._seq = 1 + max((int(m.group(1)) for m in self._bags()), default=0)

    def _bags(self) -> list[re.Match[str]]:
        found = (_BAG_NAME.match(p.name) for p in self.path.iterdir() if p.is_dir())
        return sorted((m for m in found if m), key=lambda m: int(m.group(1)))

    def load(self) -> LoadedState:
        """Every stored demonstration in closing order (a later one of an index replaces an
        earlier one); leftovers of an interrupted write are removed."""
        for leftover in self.path.glob(f'{_TMP_PREFIX}*'):
            shutil.rmtree(leftover, ignore_errors=True)
        demos: dict[int, RawDemonstration] = {}
        problems: list[str] = []
        for match in self._bags():
            folder = self.path / match.group(0)
            try:
                with open_bag(folder) as bag:
                    raw = {topic: bytes(data) for topic, _, data, _ in bag.raw_messages()}
                demo = decode_demonstration(raw[DESCRIPTION_TOPIC], raw[SAMPLES_TOPIC])
            except KeyError as err:
                problems.append(f'restart state {folder}: no message on {err}; skipped')
                continue
            except (BagError, PoolError) as err:
                problems.append(f'restart state {folder}: {err}; skipped')
                continue
            demos.pop(demo.index, None)
            demos[demo.index] = demo
        return LoadedState(list(demos.values()), problems)

    def append(self, demo: RawDemonstration) -> Path:
        """Store one closed demonstration; returns its bag folder."""
        description, samples = encode_demonstration(demo)
        name = f'{self._seq:06d}_demonstration_{int(demo.index)}'
        tmp = self.path / f'{_TMP_PREFIX}{name}'
        shutil.rmtree(tmp, ignore_errors=True)
        t_ns = int(self._seq)
        try:
            with BagWriter(tmp, compression='none') as writer:
                writer.add_topic(DESCRIPTION_TOPIC, STRING, 'latched')
                writer.add_topic(SAMPLES_TOPIC, FLOAT64_ARRAY, 'latched')
                writer.write_raw(DESCRIPTION_TOPIC, t_ns, description)
                writer.write_raw(SAMPLES_TOPIC, t_ns, samples)
            final = self.path / name
            tmp.rename(final)
        except (BagError, OSError) as err:
            raise RestartStateError(f'cannot write demonstration {demo.index} to '
                                    f'{self.path}: {err}') from None
        self._seq += 1
        return final
