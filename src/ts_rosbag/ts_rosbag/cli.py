"""``bag_info BAG`` (like ``ros2 bag info``) and ``bag_reindex BAG`` (like ``ros2 bag reindex``)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .errors import BagError
from .reader import open_bag
from .writer import reindex_bag


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        sys.stderr.write(f'{self.prog}: {message}\n')
        raise SystemExit(2)


def info_main(argv: Sequence[str] | None = None) -> int:
    parser = _Parser(prog='bag_info', description='Print what a rosbag2 folder holds.')
    parser.add_argument('bag')
    args = parser.parse_args(argv)
    try:
        with open_bag(args.bag) as bag:
            print(f'Bag:      {bag.path}')
            print(f'Duration: {bag.duration_s:.3f} s')
            print(f'Messages: {bag.message_count}')
            print('Topics:')
            for info in sorted(bag.topics.values(), key=lambda t: t.name):
                qos = info.qos
                qos_text = f'{qos.reliability}/{qos.durability}/depth {qos.depth}' if qos else '-'
                print(f'  {info.name:48s} {info.msgtype:40s} {info.count:8d}  {qos_text}')
    except BagError as err:
        sys.stderr.write(f'bag_info: {err}\n')
        return 2
    return 0


def reindex_main(argv: Sequence[str] | None = None) -> int:
    parser = _Parser(prog='bag_reindex',
                     description='Recover a bag whose recorder was killed: keep every whole '
                                 'message, rewrite the MCAP summary and metadata.yaml.')
    parser.add_argument('bag')
    args = parser.parse_args(argv)
    try:
        result = reindex_bag(args.bag)
    except BagError as err:
        sys.stderr.write(f'bag_reindex: {err}\n')
        return 2
    per_topic = ', '.join(f'{k}: {v}' for k, v in sorted(result.topics.items()))
    cut = ' (file was cut short; whole messages kept)' if result.truncated else ''
    print(f'bag_reindex: {args.bag}: {result.messages} messages{cut} [{per_topic}]')
    return 0
