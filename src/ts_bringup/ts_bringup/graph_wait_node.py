"""``ts_graph_wait``: wait until a topic has a publisher or a node is in the graph.

Used by the shell launch library (``ts_wait_topic``, ``ts_wait_node``). Exit 0 when it is there,
1 on time-out (with one line saying what was missing).
"""

from __future__ import annotations

import sys
import time

from .cli_args import OneLineArgumentParser


def main(argv: list[str] | None = None) -> int:
    parser = OneLineArgumentParser(prog='ts_graph_wait',
                                   description='Wait for a topic publisher or a node.')
    parser.add_argument('--topic', action='append', default=[], help='topic that must be published')
    parser.add_argument('--node', action='append', default=[], help='node name that must be up')
    parser.add_argument('--timeout', type=float, default=15.0)
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    if not args.topic and not args.node:
        parser.error('give --topic and/or --node')

    import rclpy
    from rclpy.node import Node

    rclpy.init(args=['ts_graph_wait'])
    node = Node('ts_graph_wait')
    deadline = time.monotonic() + args.timeout
    missing: list[str] = []
    try:
        while True:
            names = {n.lstrip('/') for n, _ in node.get_node_names_and_namespaces()}
            missing = [f'node {n}' for n in args.node if n.lstrip('/') not in names]
            missing += [f'topic {t}' for t in args.topic if node.count_publishers(t) == 0]
            if not missing or time.monotonic() > deadline:
                break
            time.sleep(0.05)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    if missing:
        sys.stderr.write(f'ts_graph_wait: after {args.timeout} s still missing: '
                         f'{", ".join(missing)}\n')
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
