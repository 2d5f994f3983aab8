"""Reading rosbag2 folders (MCAP or sqlite3 storage) as raw CDR or as rclpy messages."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from rosbags.rosbag2 import Reader
from rosbags.rosbag2.errors import ReaderError

from .errors import BagError, UnknownMessageTypeError
from .qos import QosSpec, from_rosbags
from .types import deserialize, message_class


@dataclass(frozen=True)
class TopicInfo:
    """What a bag holds for one topic."""

    name: str
    msgtype: str
    count: int
    qos: QosSpec | None


def _check_folder(path: Path) -> None:
    if not path.exists():
        raise BagError(f'bag {path} does not exist')
    if not path.is_dir():
        raise BagError(f'bag {path} is not a rosbag2 folder (expected a folder with metadata.yaml)')
    meta = path / 'metadata.yaml'
    if not meta.exists():
        mcaps = sorted(path.glob('*.mcap'))
        hint = (f'; if it was being recorded when the recorder died, run: bag_reindex {path}'
                if mcaps else '')
        raise BagError(f'bag {path} has no metadata.yaml{hint}')
    try:
        info = yaml.safe_load(meta.read_text()) or {}
    except yaml.YAMLError as err:
        raise BagError(f'bag {path}: metadata.yaml is not valid YAML ({err})') from None
    custom = (info.get('rosbag2_bagfile_information') or {}).get('custom_data') or {}
    if custom.get('ts_rosbag.state') == 'recording':
        raise BagError(
            f'bag {path} was not closed by its recorder (killed?); recover it with: '
            f'bag_reindex {path}'
        )


class BagReader:
    """An open rosbag2 folder. Use :func:`open_bag`."""

    def __init__(self, path: Path) -> None:
        self.path = path
        _check_folder(path)
        self._reader = Reader(path)
        try:
            self._reader.open()
        except (ReaderError, FileNotFoundError, ValueError, KeyError, OSError) as err:
            raise BagError(
                f'bag {path} cannot be opened: {err}'.rstrip('.')
                + ('; a truncated recording can be recovered with: bag_reindex ' + str(path)
                   if 'magic' in str(err).lower() or 'truncat' in str(err).lower() else '')
            ) from None
        self.topics: dict[str, TopicInfo] = {}
        for conn in self._reader.connections:
            profiles = getattr(conn.ext, 'offered_qos_profiles', [])
            prev = self.topics.get(conn.topic)
            self.topics[conn.topic] = TopicInfo(
                conn.topic, conn.msgtype, conn.msgcount + (prev.count if prev else 0),
                from_rosbags(profiles) if profiles else (prev.qos if prev else None),
            )

    @property
    def start_ns(self) -> int:
        return int(self._reader.start_time) if self._reader.message_count else 0

    @property
    def end_ns(self) -> int:
        return int(self._reader.end_time) if self._reader.message_count else 0

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) / 1e9 if self._reader.message_count else 0.0

    @property
    def message_count(self) -> int:
        return int(self._reader.message_count)

    def _connections(self, topics: Iterable[str] | None) -> list[Any]:
        if topics is None:
            return list(self._reader.connections)
        wanted = set(topics)
        missing = wanted - set(self.topics)
        if missing:
            raise BagError(
                f'bag {self.path} has no topic {", ".join(sorted(missing))} '
                f'(it has: {", ".join(sorted(self.topics)) or "none"})'
            )
        return [c for c in self._reader.connections if c.topic in wanted]

    def raw_messages(
        self, topics: Iterable[str] | None = None, start_ns: int | None = None
    ) -> Iterator[tuple[str, int, memoryview | bytes, str]]:
        """``(topic, log time ns, CDR bytes, msgtype)`` in log-time order, streamed."""
        conns = self._connections(topics)
        if not conns:
            return
        try:
            for conn, t_ns, data in self._reader.messages(connections=conns, start=start_ns):
                yield conn.topic, int(t_ns), data, conn.msgtype
        except (ReaderError, OSError, ValueError, KeyError) as err:
            raise BagError(f'bag {self.path} is truncated or corrupt: {err}') from None

    def messages(
        self,
        topics: Iterable[str] | None = None,
        on_unknown_type: Callable[[str, str], None] | None = None,
    ) -> Iterator[tuple[str, int, Any]]:
        """``(topic, log time ns, rclpy message)`` in log-time order.

        Topics whose type is not installed are skipped; ``on_unknown_type(topic, msgtype)`` is
        called once for each of them (default: raise :class:`UnknownMessageTypeError`).
        """
        unknown: set[str] = set()
        for topic, t_ns, data, msgtype in self.raw_messages(topics):
            if topic in unknown:
                continue
            try:
                message_class(msgtype)
            except UnknownMessageTypeError:
                if on_unknown_type is None:
                    raise
                unknown.add(topic)
                on_unknown_type(topic, msgtype)
                continue
            yield topic, t_ns, deserialize(data, msgtype)

    def close(self) -> None:
        self._reader.close()

    def __enter__(self) -> BagReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_bag(path: str | Path) -> BagReader:
    """Open a rosbag2 folder; every failure is a :class:`BagError` naming the bag."""
    return BagReader(Path(path))
