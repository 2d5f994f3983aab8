"""``c3d_to_bag FILE OUT``: convert a C3D file or a Qualisys TSV export into a rosbag2 MCAP bag.

Every labelled point is kept (``ns`` = label as recorded, e.g. ``Derrick:LSHO``), positions in
metres whatever the file's unit, one ``/mocap/markers`` MarkerArray per frame stamped at the
file's frame rate; a missing sample is left out of its frame. With ``--demonstration N`` the bag
also holds ``/demonstration/index`` (N at the first frame, -1 after the last).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from .errors import HumanModelError
from .mocap_io import MocapRecording, read_recording

MARKERS_TOPIC = '/mocap/markers'
INDEX_TOPIC = '/demonstration/index'


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:
        sys.stderr.write(f'{self.prog}: {message}\n')
        raise SystemExit(2)


def write_recording_bag(recording: MocapRecording, out: str, start_s: float = 1.0,
                        frame_id: str = 'world', demonstration: int | None = None,
                        demonstration_spans: list[tuple[int, int, int]] | None = None) -> int:
    """Write ``recording`` as a bag at ``out``; returns the number of marker messages.

    ``demonstration_spans`` is a list of (index, first frame, end frame) written to
    ``/demonstration/boundary`` (stamped) and ``/demonstration/index`` (index at the first frame,
    -1 at the end frame).
    """
    from std_msgs.msg import Int32

    from ts_pool.conversions import (
        BOUNDARY_DEPTH,
        BOUNDARY_TOPIC,
        BOUNDARY_TYPE,
        boundary_message,
    )
    from ts_rosbag import BagWriter, QosSpec

    from .conversions import frame_to_markers

    spans = list(demonstration_spans or [])
    if demonstration is not None:
        spans.append((demonstration, 0, recording.n_frames))
    events: dict[int, int] = {}
    for index, first, end in spans:
        events[first] = index
        events.setdefault(end, -1)
    count = 0
    with BagWriter(out) as writer:
        writer.add_topic(MARKERS_TOPIC, 'visualization_msgs/msg/MarkerArray', 'reliable')
        if spans:
            writer.add_topic(INDEX_TOPIC, 'std_msgs/msg/Int32', 'latched')
            writer.add_topic(BOUNDARY_TOPIC, BOUNDARY_TYPE,
                             QosSpec(durability='transient_local', depth=BOUNDARY_DEPTH))
        for k in range(recording.n_frames + 1):
            t = start_s + k / recording.rate_hz
            t_ns = round(t * 1e9)
            if k in events:
                writer.write(BOUNDARY_TOPIC, t_ns, boundary_message(t_ns, events[k]))
                writer.write(INDEX_TOPIC, t_ns, Int32(data=int(events[k])))
            if k == recording.n_frames:
                break
            msg = frame_to_markers(t, recording.labels, recording.positions[k], frame_id)
            writer.write(MARKERS_TOPIC, t_ns, msg)
            count += 1
    return count


def main(argv: Sequence[str] | None = None) -> int:
    parser = _Parser(prog='c3d_to_bag', description=__doc__.split('\n\n')[0])
    parser.add_argument('file', help='a .c3d file or a Qualisys .tsv export')
    parser.add_argument('out', help='bag folder to create (must not exist)')
    parser.add_argument('--start', type=float, default=1.0, help='time of the first frame (s)')
    parser.add_argument('--frame-id', default='world', help='header.frame_id of the markers')
    parser.add_argument('--demonstration', type=int, default=None,
                        help='also write /demonstration/index with this number')
    args = parser.parse_args(argv)
    try:
        from ts_rosbag import BagError
    except ImportError:  # pragma: no cover - ts_rosbag is a dependency
        BagError = HumanModelError
    try:
        recording = read_recording(args.file)
        n = write_recording_bag(recording, args.out, args.start, args.frame_id, args.demonstration)
    except (HumanModelError, BagError) as err:
        sys.stderr.write(f'c3d_to_bag: {err}\n')
        return 2
    print(f'c3d_to_bag: {n} frames of {len(recording.labels)} markers at {recording.rate_hz:g} Hz '
          f'({recording.source_unit} -> m) written to {args.out}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
