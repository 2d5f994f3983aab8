"""Writing rosbag2 MCAP folders that ``ros2 bag``, rosbags and Foxglove open.

The writer streams: messages go into MCAP chunks that are flushed to disk at least every
``flush_interval_s`` (and whenever a chunk is full), and ``metadata.yaml`` is rewritten
atomically at each flush. A recorder killed with SIGKILL therefore leaves a folder whose data is
on disk up to the last flush and whose metadata says ``ts_rosbag.state: recording``;
``bag_reindex`` (:func:`reindex_bag`) turns it into a complete bag.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from .errors import BagError
from .qos import QosSpec, dump_profiles, qos_spec
from .types import message_definition, normalise_type_name, serialize

LIBRARY = 'ts_rosbag'


@dataclass
class _Topic:
    name: str
    msgtype: str
    channel_id: int
    qos: QosSpec
    type_hash: str
    count: int = 0


@dataclass
class _Stats:
    start_ns: int = 2**63 - 1
    end_ns: int = 0
    topics: dict[str, _Topic] = field(default_factory=dict)

    def add(self, topic: _Topic, t_ns: int) -> None:
        topic.count += 1
        self.start_ns = min(self.start_ns, t_ns)
        self.end_ns = max(self.end_ns, t_ns)


def _metadata(file_name: str, stats: _Stats, state: str) -> dict[str, Any]:
    count = sum(t.count for t in stats.topics.values())
    start = stats.start_ns if count else 0
    duration = max(0, stats.end_ns - stats.start_ns) if count else 0
    return {
        'rosbag2_bagfile_information': {
            'version': 9,
            'storage_identifier': 'mcap',
            'relative_file_paths': [file_name],
            'duration': {'nanoseconds': duration},
            'starting_time': {'nanoseconds_since_epoch': start},
            'message_count': count,
            'topics_with_message_count': [
                {
                    'topic_metadata': {
                        'name': t.name,
                        'type': t.msgtype,
                        'serialization_format': 'cdr',
                        'offered_qos_profiles': [t.qos.to_metadata()],
                        'type_description_hash': t.type_hash,
                    },
                    'message_count': t.count,
                }
                for t in stats.topics.values()
            ],
            'compression_format': '',
            'compression_mode': '',
            'files': [
                {
                    'path': file_name,
                    'starting_time': {'nanoseconds_since_epoch': start},
                    'duration': {'nanoseconds': duration},
                    'message_count': count,
                }
            ],
            'custom_data': {'ts_rosbag.state': state},
            'ros_distro': 'jazzy',
        }
    }


def _write_metadata(folder: Path, meta: dict[str, Any]) -> None:
    tmp = folder / 'metadata.yaml.tmp'
    tmp.write_text(yaml.safe_dump(meta, sort_keys=False))
    os.replace(tmp, folder / 'metadata.yaml')


class BagWriter:
    """A new rosbag2 MCAP folder, written as a stream.

    ``path`` must not exist: an earlier bag is never overwritten.
    """

    def __init__(
        self,
        path: str | Path,
        *,
        compression: str = 'zstd',
        chunk_size: int = 1 << 20,
        flush_interval_s: float = 1.0,
    ) -> None:
        self.path = Path(path)
        if self.path.exists():
            raise BagError(f'output {self.path} exists already; not overwriting it')
        if not self.path.parent.exists():
            raise BagError(f'output folder {self.path.parent} does not exist')
        try:
            compression_type = {'zstd': CompressionType.ZSTD, 'lz4': CompressionType.LZ4,
                                'none': CompressionType.NONE}[compression]
        except KeyError:
            raise BagError(f'unknown compression {compression!r}; use zstd, lz4 or none') from None
        self.path.mkdir()
        self.file_name = f'{self.path.name}_0.mcap'
        self._file = (self.path / self.file_name).open('wb')
        self._mcap = Writer(self._file, chunk_size=chunk_size, compression=compression_type)
        self._mcap.start(profile='ros2', library=LIBRARY)
        self._schemas: dict[str, int] = {}
        self._stats = _Stats()
        self._flush_interval_s = flush_interval_s
        self._last_flush = time.monotonic()
        self._closed = False
        _write_metadata(self.path, _metadata(self.file_name, self._stats, 'recording'))

    @property
    def topics(self) -> dict[str, str]:
        """Topic name -> message type of the topics added so far."""
        return {name: t.msgtype for name, t in self._stats.topics.items()}

    def counts(self) -> dict[str, int]:
        return {name: t.count for name, t in self._stats.topics.items()}

    def add_topic(self, name: str, msgtype: str, qos: QosSpec | str | None = None) -> None:
        """Register a topic; ``qos`` is a QosSpec or 'reliable', 'latched', 'sensor'."""
        msgtype = normalise_type_name(msgtype)
        if name in self._stats.topics:
            if self._stats.topics[name].msgtype != msgtype:
                raise BagError(f'topic {name} was added as {self._stats.topics[name].msgtype}, '
                               f'not {msgtype}')
            return
        definition, type_hash = message_definition(msgtype)
        if msgtype not in self._schemas:
            self._schemas[msgtype] = self._mcap.register_schema(
                name=msgtype, encoding='ros2msg', data=definition.encode())
        spec = qos_spec(qos)
        channel_id = self._mcap.register_channel(
            topic=name,
            message_encoding='cdr',
            schema_id=self._schemas[msgtype],
            metadata={'offered_qos_profiles': dump_profiles([spec]),
                      'topic_type_hash': type_hash},
        )
        self._stats.topics[name] = _Topic(name, msgtype, channel_id, spec, type_hash)

    def write_raw(self, topic: str, t_ns: int, data: bytes | memoryview) -> None:
        """Write stored CDR bytes of ``topic`` at log time ``t_ns``."""
        try:
            entry = self._stats.topics[topic]
        except KeyError:
            raise BagError(f'topic {topic} was not added to bag {self.path}') from None
        self._mcap.add_message(channel_id=entry.channel_id, log_time=int(t_ns),
                               data=bytes(data), publish_time=int(t_ns), sequence=entry.count)
        self._stats.add(entry, int(t_ns))
        if time.monotonic() - self._last_flush >= self._flush_interval_s:
            self.flush()

    def write(self, topic: str, t_ns: int, msg: Any) -> None:
        """Serialize an rclpy message and write it."""
        self.write_raw(topic, t_ns, serialize(msg))

    def flush(self) -> None:
        """Put everything written so far on disk, and the metadata with it."""
        # Into the OS page cache, not fsync: a killed process loses nothing that reached the
        # kernel, and fsync of a busy image stream would stall the recorder for seconds.
        self._mcap.flush()
        self._file.flush()
        _write_metadata(self.path, _metadata(self.file_name, self._stats, 'recording'))
        self._last_flush = time.monotonic()

    def close(self) -> None:
        """Finish the MCAP file (summary, footer) and write the final metadata."""
        if self._closed:
            return
        self._closed = True
        meta = _metadata(self.file_name, self._stats, 'complete')
        info = meta['rosbag2_bagfile_information']
        self._mcap.add_metadata('rosbag2', {'serialized_metadata': yaml.safe_dump(info)})
        self._mcap.finish()
        self._file.close()
        _write_metadata(self.path, meta)

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@dataclass(frozen=True)
class ReindexResult:
    messages: int
    topics: dict[str, int]
    truncated: bool


def reindex_bag(path: str | Path) -> ReindexResult:
    """Rebuild a complete bag from an MCAP file cut short (recorder killed, disk full).

    Every whole message up to the cut is kept; the MCAP file is rewritten with its summary and
    footer, and ``metadata.yaml`` is regenerated.
    """
    folder = Path(path)
    if not folder.is_dir():
        raise BagError(f'bag {folder} does not exist or is not a folder')
    mcaps = sorted(folder.glob('*.mcap'))
    if len(mcaps) != 1:
        raise BagError(f'bag {folder}: expected one .mcap file, found {len(mcaps)}')
    source = mcaps[0]
    target = source.with_name(source.name + '.reindex')
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    truncated = False
    with source.open('rb') as src, target.open('wb') as dst:
        out = Writer(dst, compression=CompressionType.ZSTD)
        out.start(profile='ros2', library=LIBRARY)
        new_schema: dict[int, int] = {}
        new_channel: dict[int, int] = {}
        stats = _Stats()
        try:
            for record in StreamReader(src, skip_magic=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                    new_schema[record.id] = out.register_schema(
                        record.name, record.encoding, record.data)
                elif isinstance(record, Channel):
                    channels[record.id] = record
                    new_channel[record.id] = out.register_channel(
                        record.topic, record.message_encoding,
                        new_schema.get(record.schema_id, 0), dict(record.metadata))
                    schema = schemas.get(record.schema_id)
                    profiles = yaml.safe_load(record.metadata.get('offered_qos_profiles', '')
                                              or '[]') or []
                    first = profiles[0] if profiles else {}
                    stats.topics[record.topic] = _Topic(
                        record.topic, schema.name if schema else '', new_channel[record.id],
                        QosSpec(reliability=first.get('reliability', 'reliable'),
                                durability=first.get('durability', 'volatile'),
                                depth=int(first.get('depth', 10) or 10)),
                        record.metadata.get('topic_type_hash', ''))
                elif isinstance(record, Message):
                    channel = channels[record.channel_id]
                    out.add_message(new_channel[record.channel_id], record.log_time,
                                    record.data, record.publish_time, record.sequence)
                    stats.add(stats.topics[channel.topic], record.log_time)
        except (McapError, EOFError, ValueError, KeyError, OSError):
            truncated = True
        meta = _metadata(source.name, stats, 'complete')
        out.add_metadata('rosbag2', {'serialized_metadata': yaml.safe_dump(
            meta['rosbag2_bagfile_information'])})
        out.finish()
    os.replace(target, source)
    _write_metadata(folder, meta)
    return ReindexResult(sum(t.count for t in stats.topics.values()),
                         {name: t.count for name, t in stats.topics.items()}, truncated)
