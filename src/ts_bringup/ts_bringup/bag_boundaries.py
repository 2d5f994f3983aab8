"""``bag_add_boundaries IN OUT``: copy a bag and add the stamped ``/demonstration/boundary``.

Older recordings (and other tools' bags) mark demonstrations with the unstamped
``/demonstration/index`` only. Offline that is enough (its log time places it), but a live graph
fed by ``bag_play`` receives the index on another topic than the frames, in whatever order DDS
delivers them, and cuts by arrival. The copy gets one ``/demonstration/boundary``
(``std_msgs/Header``, docs/topics.md) per index change, stamped at the index message's log time,
so pool, selector and human model cut by the frames' own stamps, live as offline. Every other
message is copied byte for byte with its log time, type and recorded QoS.

    bag_add_boundaries IN OUT
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ts_pool.conversions import BOUNDARY_DEPTH, BOUNDARY_TOPIC, BOUNDARY_TYPE, boundary_message
from ts_rosbag import BagError, BagWriter, QosSpec, open_bag

INDEX_TOPIC = '/demonstration/index'


def add_boundaries(source: str | Path, out: str | Path) -> int:
    """Write a copy of ``source`` at ``out`` (which must not exist) with a boundary per index
    change; returns the number of boundaries. BagError on unusable input."""
    from rosbags.typesys import Stores, get_typestore

    source, out = Path(source), Path(out)
    if out.exists():
        raise BagError(f'output {out} exists already: not overwritten')
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with open_bag(source) as bag:
        if BOUNDARY_TOPIC in bag.topics:
            raise BagError(f'bag {source} has {BOUNDARY_TOPIC} already')
        if INDEX_TOPIC not in bag.topics:
            raise BagError(f'bag {source} has no {INDEX_TOPIC}: nothing to stamp')
        written = 0
        last: int | None = None
        with BagWriter(out, flush_interval_s=math.inf) as writer:
            for info in bag.topics.values():
                writer.add_topic(info.name, info.msgtype, info.qos)
            writer.add_topic(BOUNDARY_TOPIC, BOUNDARY_TYPE,
                             QosSpec(durability='transient_local', depth=BOUNDARY_DEPTH))
            for topic, t_ns, data, msgtype in bag.raw_messages():
                if topic == INDEX_TOPIC:
                    index = int(typestore.deserialize_cdr(bytes(data), msgtype).data)
                    index = index if index >= 0 else -1
                    if index != last:
                        writer.write(BOUNDARY_TOPIC, t_ns, boundary_message(t_ns, index))
                        written += 1
                        last = index
                writer.write_raw(topic, t_ns, data)
    for extra in source.iterdir():  # scenario.yaml, README.md: what travels with the bag
        if extra.is_file() and extra.suffix in ('.yaml', '.md') and extra.name != 'metadata.yaml':
            (out / extra.name).write_bytes(extra.read_bytes())
    return written


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog='bag_add_boundaries',
        description='copy a bag, adding a stamped /demonstration/boundary per index change')
    parser.add_argument('bag', help='input rosbag2 folder with /demonstration/index')
    parser.add_argument('out', help='output rosbag2 folder (must not exist)')
    args = parser.parse_args(argv)
    try:
        n = add_boundaries(args.bag, args.out)
    except BagError as err:
        sys.stderr.write(f'bag_add_boundaries: {err}\n')
        raise SystemExit(2) from None
    print(f'{args.out}: {n} demonstration boundaries added')


if __name__ == '__main__':
    main()
