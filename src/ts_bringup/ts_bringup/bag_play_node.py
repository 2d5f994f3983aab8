"""``bag_play``: replay a rosbag2 folder through rclpy, shaped like ``ros2 bag play``.

Stored CDR bytes are published as they are (no re-encoding), each topic with its recorded type
and QoS. ``--rate 1.0`` keeps the recorded timing; ``--max-speed`` publishes as fast as the
subscribers acknowledge (reliable topics wait for all acknowledgements every ``--ack-window``
messages, so a subscriber whose queue is at least that deep loses nothing). A reliable, volatile
topic keeps ``--history`` seconds of its messages for retransmission: the recorded depth (10 for
most publishers) covers 0.1 s of 100 Hz mocap, and a subscriber stalled longer on a loaded
machine lost the frames that overflowed the transport's buffers for good.
"""

from __future__ import annotations

import itertools
import math
import os
import sys
import threading
import time
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, replace
from queue import Empty, Queue

from ts_rosbag.qos import QosSpec

from .cli_args import OneLineArgumentParser, parse_remaps, strip_ros_args


@dataclass(frozen=True)
class PlayOptions:
    bag: str
    rate: float
    start_offset: float
    topics: list[str] | None
    remap: dict[str, str]
    loop: bool
    clock_hz: float | None
    max_speed: bool
    ack_window: int
    history_s: float
    wait_for_subscribers: dict[str, int]
    wait_timeout: float
    delay: float
    realtime: bool


def parse_args(argv: list[str]) -> PlayOptions:
    parser = OneLineArgumentParser(
        prog='bag_play', description='Replay a rosbag2 folder (MCAP or sqlite3) through rclpy.')
    parser.add_argument('bag', help='rosbag2 folder (with metadata.yaml)')
    parser.add_argument('-r', '--rate', type=float, default=1.0,
                        help='playback rate: 1.0 keeps the recorded timing, 2.0 is twice as fast')
    parser.add_argument('--start-offset', type=float, default=0.0, metavar='S',
                        help='start S seconds into the bag')
    parser.add_argument('--topics', nargs='+', metavar='T', help='play only these topics')
    parser.add_argument('-m', '--remap', nargs='+', default=[], metavar='FROM:=TO',
                        help='publish topic FROM under the name TO')
    parser.add_argument('-l', '--loop', action='store_true', help='play again from the start')
    parser.add_argument('--clock', nargs='?', type=float, const=40.0, default=None, metavar='HZ',
                        help='publish /clock at HZ (default 40) for nodes with use_sim_time')
    parser.add_argument('--max-speed', action='store_true',
                        help='ignore timing: publish as fast as subscribers acknowledge')
    parser.add_argument('--ack-window', type=int, default=20, metavar='N',
                        help='with --max-speed: wait for acknowledgements every N messages')
    parser.add_argument('--history', type=float, default=5.0, metavar='S',
                        help='reliable, volatile topics keep S seconds of messages (at the '
                             'replay rate, at least the recorded depth) for subscribers that '
                             'stall (default 5)')
    parser.add_argument('--wait-for-subscribers', nargs='+', default=[], metavar='TOPIC[:N]',
                        help='before playing, wait until TOPIC has N (default 1) subscribers')
    parser.add_argument('--wait-timeout', type=float, default=30.0, metavar='S',
                        help='give up waiting for subscribers after S seconds')
    parser.add_argument('-d', '--delay', type=float, default=0.0, metavar='S',
                        help='sleep S seconds before playing (after publishers are created)')
    parser.add_argument('--no-realtime', action='store_true',
                        help='do not ask for a real-time scheduling priority for timed playback')
    args = parser.parse_args(strip_ros_args(argv))
    if not args.max_speed and args.rate <= 0:
        parser.error(f'--rate must be > 0, got {args.rate}')
    if args.start_offset < 0:
        parser.error(f'--start-offset must be >= 0, got {args.start_offset}')
    if args.ack_window < 1:
        parser.error(f'--ack-window must be >= 1, got {args.ack_window}')
    if not args.history >= 0:
        parser.error(f'--history must be >= 0 seconds, got {args.history}')
    waits: dict[str, int] = {}
    for item in args.wait_for_subscribers:
        topic, _, count = item.partition(':')
        try:
            waits[topic] = int(count) if count else 1
        except ValueError:
            parser.error(f'--wait-for-subscribers expects TOPIC[:N], got {item!r}')
    return PlayOptions(
        bag=args.bag, rate=args.rate, start_offset=args.start_offset, topics=args.topics,
        remap=parse_remaps(args.remap, 'bag_play'), loop=args.loop, clock_hz=args.clock,
        max_speed=args.max_speed, ack_window=args.ack_window, history_s=args.history,
        wait_for_subscribers=waits,
        wait_timeout=args.wait_timeout, delay=args.delay,
        realtime=not args.no_realtime and not args.max_speed)


def retransmit_depth(spec: QosSpec, count: int, duration_s: float,
                     options: PlayOptions) -> QosSpec:
    """The publisher QoS of a recorded topic: a reliable, volatile one keeps ``history_s`` of
    wall time of its messages (``count`` over ``duration_s`` at the replay rate), at least its
    recorded depth; at max speed two ack windows (no more are ever unacknowledged).
    Transient-local topics keep the recorded depth: it is what a late joiner gets."""
    if spec.reliability != 'reliable' or spec.history == 'keep_all':
        return spec
    depth = spec.depth
    if options.max_speed:
        depth = max(depth, options.ack_window * 2)
    elif spec.durability == 'volatile' and count > 1 and duration_s > 0:
        depth = max(depth, math.ceil(count / duration_s * options.rate * options.history_s))
    return replace(spec, depth=depth)


def _sleep_until(deadline: float) -> None:
    # Coarse sleep, then a short spin: keeps replay timing within a fraction of a millisecond.
    while True:
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return
        time.sleep(remaining - 0.0015 if remaining > 0.002 else 0)


def play(options: PlayOptions, ros_args: list[str] | None = None) -> int:
    from ts_rosbag import BagError, UnknownMessageTypeError, message_class, open_bag

    try:
        bag = open_bag(options.bag)
    except BagError as err:
        sys.stderr.write(f'bag_play: {err}\n')
        return 2
    wanted = options.topics or sorted(bag.topics)
    missing = [t for t in wanted if t not in bag.topics]
    if missing:
        sys.stderr.write(f'bag_play: bag {options.bag} has no topic {", ".join(missing)}\n')
        return 2

    playable, unknown = [], []
    for topic in wanted:
        try:
            message_class(bag.topics[topic].msgtype)
            playable.append(topic)
        except UnknownMessageTypeError as err:
            unknown.append(f'{topic}: {err}')
    if not playable:
        sys.stderr.write(f'bag_play: nothing to play in {options.bag}: {"; ".join(unknown)}\n')
        bag.close()
        return 2
    for line in unknown:
        sys.stderr.write(f'bag_play: warning: not playing {line}\n')

    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.node import Node
    from rosgraph_msgs.msg import Clock

    from ts_rosbag import qos_spec

    rclpy.init(args=['bag_play', '--ros-args', *(ros_args or [])])
    node = Node('bag_play')
    publishers = {}
    reliable: list[object] = []
    for topic in playable:
        info = bag.topics[topic]
        cls = message_class(info.msgtype)
        spec = retransmit_depth(info.qos or qos_spec('reliable'), info.count,
                                bag.duration_s, options)
        pub = node.create_publisher(cls, options.remap.get(topic, topic), spec.to_rclpy())
        publishers[topic] = pub
        if spec.reliability == 'reliable':
            reliable.append(pub)
    clock_pub = node.create_publisher(Clock, '/clock', 10) if options.clock_hz else None

    counts: Counter[str] = Counter()
    first_ns = bag.start_ns
    start_ns = first_ns + int(options.start_offset * 1e9)
    rc = 0
    wall_start = time.monotonic()
    played_span_ns = 0
    lateness = 0.0
    realtime = False
    try:
        if not _wait_for_subscribers(node, options):
            rc = 1
            return rc
        if options.delay > 0:
            time.sleep(options.delay)
        realtime = options.realtime and _ask_realtime_priority()
        wall_start = time.monotonic()
        while True:
            messages = _read_ahead(bag, list(publishers), start_ns)
            first = next(messages, None)
            if first is None:
                break
            # The clock starts when the first message is in hand, so reading the first chunk
            # does not make the whole replay late.
            t0_wall = time.monotonic() - (first[1] - start_ns) / 1e9 / max(options.rate, 1e-9)
            next_clock = t0_wall
            since_ack = 0
            for topic, t_ns, data in itertools.chain([first], messages):
                if not options.max_speed:
                    due = t0_wall + (t_ns - start_ns) / 1e9 / options.rate
                    while clock_pub is not None and next_clock < due:
                        _sleep_until(next_clock)
                        _publish_clock(clock_pub, start_ns + int(
                            (time.monotonic() - t0_wall) * options.rate * 1e9))
                        next_clock += 1.0 / options.clock_hz
                    _sleep_until(due)
                    lateness = max(lateness, time.monotonic() - due)
                elif clock_pub is not None:
                    _publish_clock(clock_pub, t_ns)
                publishers[topic].publish(data)
                counts[topic] += 1
                played_span_ns = max(played_span_ns, t_ns - start_ns)
                if options.max_speed:
                    since_ack += 1
                    if since_ack >= options.ack_window:
                        for pub in reliable:
                            pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5.0))
                        since_ack = 0
            if not options.loop:
                break
        for pub in reliable:
            pub.wait_for_all_acked(rclpy.duration.Duration(seconds=2.0))
    except BagError as err:
        sys.stderr.write(f'bag_play: {err}\n')
        rc = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        rc = 0
    finally:
        wall = time.monotonic() - wall_start
        total = sum(counts.values())
        per_topic = ', '.join(f'{t}: {n}' for t, n in sorted(counts.items()))
        achieved = (played_span_ns / 1e9) / wall if wall > 0 else 0.0
        print(f'bag_play: played {total} messages in {wall:.3f} s '
              f'({total / wall if wall > 0 else 0.0:.1f} msg/s, {achieved:.2f}x recorded time, '
              f'max lateness {lateness * 1000:.1f} ms{", real-time priority" if realtime else ""}) '
              f'[{per_topic}]', flush=True)
        bag.close()
        node.destroy_node()
        rclpy.try_shutdown()
    return rc


def _ask_realtime_priority() -> bool:
    """Round-robin priority 1 for this thread (and the read-ahead thread it starts), if allowed.

    Replay timing is what a recorder downstream stores; on a busy machine a normal-priority
    player wakes up late by several milliseconds. Without the privilege this is a no-op.
    """
    try:
        os.sched_setscheduler(0, os.SCHED_RR, os.sched_param(1))
        return True
    except (AttributeError, OSError, PermissionError):
        return False


def _read_ahead(bag: object, topics: list[str], start_ns: int,
                depth: int = 512) -> Iterator[tuple[str, int, bytes]]:
    """The bag's messages from ``start_ns`` on, read and decompressed by a background thread.

    Reading a chunk takes milliseconds; doing it between two due times would make the replay
    late. The bounded queue keeps memory flat whatever the bag's size.
    """
    queue: Queue[tuple[str, int, bytes] | BaseException | None] = Queue(maxsize=depth)
    stop = threading.Event()

    def produce() -> None:
        try:
            for topic, t_ns, data, _ in bag.raw_messages(topics, start_ns=start_ns):  # type: ignore[attr-defined]
                if stop.is_set():
                    return
                if t_ns >= start_ns:
                    queue.put((topic, t_ns, bytes(data)))
            queue.put(None)
        except BaseException as err:  # handed to the consumer, which re-raises it
            queue.put(err)

    thread = threading.Thread(target=produce, name='bag_read_ahead', daemon=True)
    thread.start()
    try:
        while (item := queue.get()) is not None:
            if isinstance(item, BaseException):
                raise item
            yield item
    finally:
        stop.set()
        while thread.is_alive():
            try:
                queue.get_nowait()
            except Empty:
                thread.join(timeout=0.05)


def _publish_clock(pub: object, t_ns: int) -> None:
    from rosgraph_msgs.msg import Clock

    msg = Clock()
    msg.clock.sec, msg.clock.nanosec = divmod(int(t_ns), 1_000_000_000)
    pub.publish(msg)  # type: ignore[attr-defined]


def _wait_for_subscribers(node: object, options: PlayOptions) -> bool:
    if not options.wait_for_subscribers:
        return True
    deadline = time.monotonic() + options.wait_timeout
    while time.monotonic() < deadline:
        counts = {t: node.count_subscribers(t) for t in options.wait_for_subscribers}  # type: ignore[attr-defined]
        if all(counts[t] >= n for t, n in options.wait_for_subscribers.items()):
            return True
        time.sleep(0.05)
    missing = [f'{t} ({node.count_subscribers(t)}/{n})'  # type: ignore[attr-defined]
               for t, n in options.wait_for_subscribers.items()]
    sys.stderr.write(f'bag_play: timed out after {options.wait_timeout} s waiting for '
                     f'subscribers on {", ".join(missing)}\n')
    return False


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    ros_args = argv[argv.index('--ros-args') + 1:] if '--ros-args' in argv else []
    return play(parse_args(argv), ros_args)


if __name__ == '__main__':
    sys.exit(main())
