"""``bag_record``: record topics as raw CDR into a rosbag2 MCAP folder, like ``ros2 bag record``.

Topics are discovered while recording; each is subscribed with the QoS its publishers offer
(best effort if any publisher is, transient local if all are) and a queue of ``--queue-depth``
messages, so a recorder stalled for seconds by a loaded machine takes its backlog late instead of
losing it (the publisher must keep as many for retransmission: ``bag_play --history``). SIGINT
and SIGTERM finish the bag; after SIGKILL the data up to the last flush (at most
``--flush-interval`` seconds old) is on disk and ``bag_reindex OUT`` completes the folder. An
existing OUT is never overwritten.
"""

from __future__ import annotations

import re
import sys
import time
from dataclasses import dataclass

from .cli_args import OneLineArgumentParser, strip_ros_args

# Topics a recorder of everything leaves out unless asked: the graph's own plumbing.
_HIDDEN = re.compile(r'^/(rosout|parameter_events)$|/_')


@dataclass(frozen=True)
class RecordOptions:
    output: str
    topics: list[str]
    all_topics: bool
    exclude: str | None
    compression: str
    flush_interval: float
    max_duration: float | None
    discovery_interval: float
    log_time: str
    queue_depth: int = 1000


def parse_args(argv: list[str]) -> RecordOptions:
    parser = OneLineArgumentParser(
        prog='bag_record', description='Record topics into a rosbag2 MCAP folder.')
    parser.add_argument('-o', '--output', required=True, metavar='OUT',
                        help='bag folder to create (must not exist)')
    parser.add_argument('topics_positional', nargs='*', metavar='TOPIC', help='topics to record')
    parser.add_argument('--topics', nargs='+', default=[], metavar='T', help='topics to record')
    parser.add_argument('-a', '--all', action='store_true', help='record every topic')
    parser.add_argument('-x', '--exclude', metavar='REGEX', help='with --all: topics to leave out')
    parser.add_argument('--compression', choices=['zstd', 'lz4', 'none'], default='zstd',
                        help='MCAP chunk compression')
    parser.add_argument('--flush-interval', type=float, default=1.0, metavar='S',
                        help='flush data and metadata to disk at least every S seconds')
    parser.add_argument('--max-duration', type=float, default=None, metavar='S',
                        help='stop by itself after S seconds')
    parser.add_argument('--discovery-interval', type=float, default=0.2, metavar='S',
                        help='look for new topics every S seconds')
    parser.add_argument('--log-time', choices=['publish', 'receive'], default='publish',
                        help='log time of a message: when it was published (DDS source '
                             'timestamp, default) or when it was received')
    parser.add_argument('--queue-depth', type=int, default=1000, metavar='N',
                        help='subscription queue depth per topic (at least what the publishers '
                             'offer; default 1000, 10 s of 100 Hz)')
    args = parser.parse_args(strip_ros_args(argv))
    if args.queue_depth < 1:
        parser.error(f'--queue-depth must be >= 1, got {args.queue_depth}')
    topics = [*args.topics_positional, *args.topics]
    if not topics and not args.all:
        parser.error('give --topics T ... or --all')
    if topics and args.all:
        parser.error('give either --topics or --all, not both')
    bad = [t for t in topics if not t.startswith('/')]
    if bad:
        parser.error(f'topic names must be absolute (start with /): {", ".join(bad)}')
    if args.exclude:
        try:
            re.compile(args.exclude)
        except re.error as err:
            parser.error(f'--exclude is not a valid regular expression: {err}')
    return RecordOptions(args.output, topics, args.all, args.exclude, args.compression,
                         args.flush_interval, args.max_duration, args.discovery_interval,
                         args.log_time, args.queue_depth)


def _writer_callback(writer: object, topic: str, log_time: str) -> object:
    """A raw-subscription callback writing CDR with the chosen log time.

    'publish' takes the DDS source timestamp (when the publisher sent the message), so transport
    and recorder scheduling delays do not enter the bag's timing; 'receive' is the arrival time.
    """
    key = 'source_timestamp' if log_time == 'publish' else 'received_timestamp'

    def on_message(data: bytes, info: dict) -> None:
        t_ns = int(info.get(key) or 0) or time.time_ns()
        writer.write_raw(topic, t_ns, data)  # type: ignore[attr-defined]

    return on_message


def record(options: RecordOptions, ros_args: list[str]) -> int:
    from ts_rosbag import BagError, BagWriter, UnknownMessageTypeError, message_class
    from ts_rosbag.qos import QosSpec, from_rclpy

    try:
        writer = BagWriter(options.output, compression=options.compression,
                           flush_interval_s=options.flush_interval)
    except BagError as err:
        sys.stderr.write(f'bag_record: {err}\n')
        return 2

    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.node import Node

    rclpy.init(args=['bag_record', '--ros-args', *ros_args])
    node = Node('bag_record')
    log = node.get_logger()
    subscriptions: dict[str, object] = {}
    refused: set[str] = set()
    exclude = re.compile(options.exclude) if options.exclude else None
    wanted = set(options.topics)

    def subscribe(topic: str, msgtype: str) -> None:
        infos = node.get_publishers_info_by_topic(topic)
        specs = [from_rclpy(i.qos_profile) for i in infos]
        spec = QosSpec(
            reliability='best_effort' if any(s.reliability == 'best_effort' for s in specs)
            else 'reliable',
            durability='transient_local' if specs and all(
                s.durability == 'transient_local' for s in specs) else 'volatile',
            depth=max([options.queue_depth, *(s.depth for s in specs)]),
        )

        try:
            cls = message_class(msgtype)
            # The bag stores what the publishers offered, so a replay offers the same.
            writer.add_topic(topic, msgtype, specs[0] if specs else QosSpec())
        except (UnknownMessageTypeError, BagError) as err:
            log.warning(f'not recording {topic}: {err}')
            refused.add(topic)
            return

        subscriptions[topic] = node.create_subscription(
            cls, topic, _writer_callback(writer, topic, options.log_time), spec.to_rclpy(),
            raw=True)
        print(f'bag_record: subscribed to {topic} [{msgtype}]', flush=True)

    def discover() -> None:
        for topic, types in node.get_topic_names_and_types():
            if topic in subscriptions or topic in refused or not types:
                continue
            if options.all_topics:
                if _HIDDEN.search(topic) or (exclude and exclude.search(topic)):
                    continue
            elif topic not in wanted:
                continue
            if not node.get_publishers_info_by_topic(topic):
                continue
            subscribe(topic, types[0])

    node.create_timer(options.discovery_interval, discover)
    node.create_timer(max(0.05, options.flush_interval), writer.flush)
    started = time.monotonic()
    if options.max_duration is not None:
        node.create_timer(0.05, lambda: (time.monotonic() - started >= options.max_duration)
                          and rclpy.try_shutdown())
    print(f'bag_record: recording to {options.output}', flush=True)
    discover()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:
        # a take that SIGINT/SIGTERM interrupts under load fails in rclpy itself
        # (ros/joint_state_publisher#117): the same shutdown, unless the context is up
        if rclpy.ok():
            raise
    finally:
        writer.close()
        counts = writer.counts()
        total = sum(counts.values())
        per_topic = ', '.join(f'{t}: {n}' for t, n in sorted(counts.items()))
        print(f'bag_record: wrote {total} messages to {options.output} [{per_topic}]', flush=True)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = argv[argv.index('--ros-args') + 1:] if '--ros-args' in argv else []
    return record(parse_args(argv), ros_args)


if __name__ == '__main__':
    sys.exit(main())
