"""``ts_graph_wait``: wait for something in the ROS graph, for launch scripts.

- ``--topic T``: until T has a publisher; ``--node N``: until node N is up;
- ``--settle T ...``: until every T has delivered at least one message and none of them has
  delivered anything for ``--quiet`` seconds (the graph has finished reacting). With
  ``--after FILE`` the quiet period only starts once FILE exists (a launch script touches it when
  its input has been played), so the watcher can listen from the start and miss nothing that is
  not latched; ``--within S`` gives up S seconds after that if a topic has stayed silent.

Exit 0 when the condition holds, 1 on time-out, with one line saying what was missing.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .cli_args import OneLineArgumentParser


def main(argv: list[str] | None = None) -> int:
    parser = OneLineArgumentParser(prog='ts_graph_wait',
                                   description='Wait for a topic, a node, or a settled graph.')
    parser.add_argument('--topic', action='append', default=[], help='topic that must be published')
    parser.add_argument('--node', action='append', default=[], help='node name that must be up')
    parser.add_argument('--settle', nargs='+', default=[], metavar='T',
                        help='topics that must each deliver a message and then fall quiet')
    parser.add_argument('--quiet', type=float, default=1.5, metavar='S',
                        help='with --settle: seconds without any message')
    parser.add_argument('--after', type=Path, default=None, metavar='FILE',
                        help='with --settle: count quiet time only once FILE exists')
    parser.add_argument('--within', type=float, default=None, metavar='S',
                        help='with --settle: fail when a topic is still silent S seconds after '
                             'FILE appeared (or after the start)')
    parser.add_argument('--timeout', type=float, default=15.0)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if not (args.topic or args.node or args.settle):
        parser.error('give --topic, --node and/or --settle')

    import rclpy
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

    from ts_rosbag import UnknownMessageTypeError, message_class

    rclpy.init(args=['ts_graph_wait'])
    node = Node('ts_graph_wait')
    deadline = time.monotonic() + args.timeout
    last_message = {t: 0.0 for t in args.settle}
    subscriptions = {}

    def subscribe_settle_topics() -> None:
        for topic in args.settle:
            if topic in subscriptions:
                continue
            types = dict(node.get_topic_names_and_types()).get(topic)
            if not types:
                continue
            try:
                cls = message_class(types[0])
            except UnknownMessageTypeError:
                continue
            infos = node.get_publishers_info_by_topic(topic)
            if not infos:
                # Known only through a subscriber so far: the publisher's QoS decides whether
                # a latched (transient local) subscription is possible, so wait for it.
                continue
            latched = all(
                i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
            best_effort = any(
                i.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT for i in infos)
            qos = QoSProfile(depth=10,
                             reliability=(ReliabilityPolicy.BEST_EFFORT if best_effort
                                          else ReliabilityPolicy.RELIABLE),
                             durability=(DurabilityPolicy.TRANSIENT_LOCAL if latched
                                         else DurabilityPolicy.VOLATILE))

            def on_message(_: bytes, topic: str = topic) -> None:
                last_message[topic] = time.monotonic()

            subscriptions[topic] = node.create_subscription(cls, topic, on_message, qos, raw=True)

    missing: list[str] = []
    started: float | None = None
    try:
        while True:
            names = {n.lstrip('/') for n, _ in node.get_node_names_and_namespaces()}
            missing = [f'node {n}' for n in args.node if n.lstrip('/') not in names]
            missing += [f'topic {t}' for t in args.topic if node.count_publishers(t) == 0]
            if args.settle:
                subscribe_settle_topics()
                rclpy.spin_once(node, timeout_sec=0.05)
                now = time.monotonic()
                if started is None and (args.after is None or args.after.exists()):
                    started = now
                silent = [t for t, at in last_message.items() if at == 0.0]
                missing += [f'a message on {t}' for t in silent]
                if started is None:
                    missing.append(f'{args.after} to appear')
                elif now - max(started, *last_message.values()) < args.quiet:
                    missing.append(f'{args.quiet} s of quiet on {", ".join(args.settle)}')
                if (silent and started is not None and args.within is not None
                        and now - started > args.within):
                    break
            if not missing or time.monotonic() > deadline:
                break
            if not args.settle:
                time.sleep(0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    if missing:
        waited = time.monotonic() - (deadline - args.timeout)
        sys.stderr.write(f'ts_graph_wait: after {waited:.1f} s still missing: '
                         f'{", ".join(missing)}\n')
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
