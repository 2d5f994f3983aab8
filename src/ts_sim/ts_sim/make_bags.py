"""``make_bags``: write the bundled scenario bags (rosbag2 MCAP folders) from the simulated world.

Each bag ``<out>/<scenario>/`` holds JPEG stereo images, camera info, head joint states,
``/demonstration/boundary``, ``/demonstration/index`` and ``/sim/ground_truth``, plus a copy of
the scenario file as ``scenario.yaml``. The head follows the in-sim gaze (``ts_sim.sim_gaze``)
through the velocity limited neck, so the cameras move while the teacher demonstrates.
Everything is seeded: the same arguments give byte-identical bags.

    make_bags [--out bags] [--scenario NAME ...] [--seed 7] [--rate 15] [--quality 75]
              [--chroma 420|444] [--force]
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
import time
import zlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ts_pool.conversions import BOUNDARY_DEPTH, BOUNDARY_TOPIC, BOUNDARY_TYPE, boundary_message
from ts_rosbag import BagError, BagWriter, QosSpec
from ts_sim.errors import SimError
from ts_sim.scenario import Scenario, load_scenario, scenario_names
from ts_sim.sim_gaze import SimGaze
from ts_sim.teacher import generate_demonstrations
from ts_sim.world import SimWorld, Timeline, frame_times

# Bag time starts at 2026-01-01T00:00:00Z so that stamps look like real recordings.
BAG_EPOCH_NS = 1_767_225_600 * 1_000_000_000
LEFT_FRAME = 'camera_left'
RIGHT_FRAME = 'camera_right'

TOPICS = {
    '/stereo/left/image_raw/compressed': ('sensor_msgs/msg/CompressedImage', 'sensor'),
    '/stereo/right/image_raw/compressed': ('sensor_msgs/msg/CompressedImage', 'sensor'),
    '/stereo/left/camera_info': ('sensor_msgs/msg/CameraInfo', 'latched'),
    '/stereo/right/camera_info': ('sensor_msgs/msg/CameraInfo', 'latched'),
    '/head/joint_states': ('sensor_msgs/msg/JointState', 'sensor'),
    BOUNDARY_TOPIC: (BOUNDARY_TYPE, QosSpec(durability='transient_local', depth=BOUNDARY_DEPTH)),
    '/demonstration/index': ('std_msgs/msg/Int32', 'latched'),
    '/sim/ground_truth': ('visualization_msgs/msg/MarkerArray', 'reliable'),
}


@dataclass(frozen=True)
class BagSummary:
    """What one ``write_scenario_bag`` call produced."""

    scenario: str
    path: Path
    frames: int
    duration_s: float
    size_bytes: int
    seconds: float


def scenario_seed(seed: int, name: str) -> list[int]:
    """The generator seed of one scenario: the run seed and a stable hash of the name."""
    return [int(seed), zlib.crc32(name.encode())]


def write_scenario_bag(
    scenario: Scenario,
    path: Path,
    seed: int = 7,
    rate_hz: float | None = None,
    jpeg_quality: int = 75,
    jpeg_chroma: str = '420',
    n_demonstrations: int | None = None,
    noise_sigma: float = 1.5,
) -> BagSummary:
    """Simulate ``scenario`` and write its bag folder at ``path`` (which must not exist)."""
    from ts_sim import conversions as conv

    started = time.perf_counter()
    rate = scenario.rate_hz if rate_hz is None else float(rate_hz)
    rng = np.random.default_rng(scenario_seed(seed, scenario.name))
    demos = generate_demonstrations(scenario, rng, n_demonstrations=n_demonstrations,
                                    rate_hz=rate)
    timeline = Timeline(scenario, demos)
    world = SimWorld(scenario, seed=int(seed), noise_sigma=noise_sigma)  # one room for all
    gaze = SimGaze(world.geometry)
    left_info = conv.camera_to_camera_info(world.rig.left, LEFT_FRAME)
    right_info = conv.camera_to_camera_info(world.rig.right, RIGHT_FRAME)
    frames = frame_times(timeline.duration_s, rate)
    head_dt = 0.5 / rate  # joint states at twice the image rate, one at every image stamp
    last_index = None
    # No time-based flushes: chunk boundaries then depend on the content only (reproducible).
    with BagWriter(path, flush_interval_s=math.inf) as raw_bag:
        for topic, (msgtype, qos) in TOPICS.items():
            raw_bag.add_topic(topic, msgtype, qos)
        bag = _DeterministicWriter(raw_bag)
        for t in frames:
            for sub in (0, 1):
                ts = t + sub * head_dt
                stamp = conv.stamp_from_ns(_ns(ts))
                state = timeline.state_at(ts)
                if state.index != last_index:
                    bag.write(BOUNDARY_TOPIC, _ns(ts), boundary_message(_ns(ts), state.index))
                    bag.write('/demonstration/index', _ns(ts), conv.index_msg(state.index))
                    last_index = state.index
                world.neck.command(*gaze.command(state, head_dt))
                if sub == 0:
                    pan, tilt = world.neck.pan, world.neck.tilt
                    views = world.render(state, pan, tilt)
                    for side, info, frame in (('left', left_info, LEFT_FRAME),
                                              ('right', right_info, RIGHT_FRAME)):
                        info.header.stamp = stamp
                        bag.write(f'/stereo/{side}/camera_info', _ns(ts), info)
                        image = conv.bgr_to_compressed(views[side].image, stamp, frame,
                                                       jpeg_quality, jpeg_chroma)
                        bag.write(f'/stereo/{side}/image_raw/compressed', _ns(ts), image)
                    bag.write('/sim/ground_truth', _ns(ts),
                              conv.ground_truth_markers(stamp, state, scenario))
                bag.write('/head/joint_states', _ns(ts),
                          conv.head_to_joint_state(stamp, world.neck.pan,
                                                   world.neck.tilt, world.neck.velocity))
                world.neck.step(head_dt)
    (path / 'scenario.yaml').write_text(scenario.to_yaml())
    size = sum(p.stat().st_size for p in path.rglob('*') if p.is_file())
    return BagSummary(scenario.name, path, len(frames), float(timeline.duration_s), size,
                      time.perf_counter() - started)


def _ns(t: float) -> int:
    return BAG_EPOCH_NS + round(t * 1e9)


_NUMPY_TYPES = {
    'double': np.float64, 'float': np.float32, 'int8': np.int8, 'uint8': np.uint8,
    'int16': np.int16, 'uint16': np.uint16, 'int32': np.int32, 'uint32': np.uint32,
    'int64': np.int64, 'uint64': np.uint64, 'octet': np.uint8, 'byte': np.uint8,
    'char': np.uint8, 'boolean': np.bool_,
}


class _DeterministicWriter:
    """Writes messages through rosbags' CDR encoder, so equal messages give equal bytes.

    rclpy's serializer leaves padding bytes uninitialised (``shared/ros2-on-pip.md``), which
    would make every generated bag differ; rosbags zeroes them. The rclpy message is copied
    field by field into the rosbags message class of the same type.
    """

    def __init__(self, bag: BagWriter) -> None:
        from rosbags.typesys import Stores, get_typestore

        self.bag = bag
        self.store = get_typestore(Stores.ROS2_JAZZY)
        self.types = {topic: msgtype for topic, (msgtype, _) in TOPICS.items()}

    def write(self, topic: str, t_ns: int, msg: object) -> None:
        msgtype = self.types[topic]
        converted = self._convert(msg, msgtype)
        self.bag.write_raw(topic, t_ns, self.store.serialize_cdr(converted, msgtype).tobytes())

    def _convert(self, msg: object, msgtype: str) -> object:
        cls = self.store.types[msgtype]
        fields = msg.get_fields_and_field_types()  # type: ignore[attr-defined]
        return cls(**{name: self._value(getattr(msg, name), t) for name, t in fields.items()})

    def _value(self, value: object, field_type: str) -> object:
        if field_type.startswith('sequence<'):
            inner = field_type[len('sequence<') : -1].split(',')[0].strip()
            if inner in _NUMPY_TYPES:
                return np.array(value, dtype=_NUMPY_TYPES[inner])
            return [self._value(v, inner) for v in value]  # type: ignore[attr-defined]
        if field_type.endswith(']'):
            inner = field_type[: field_type.index('[')]
            if inner in _NUMPY_TYPES:
                return np.array(value, dtype=_NUMPY_TYPES[inner])
            return [self._value(v, inner) for v in value]  # type: ignore[attr-defined]
        if '/' in field_type:
            pkg, name = field_type.split('/')[0], field_type.split('/')[-1]
            return self._convert(value, f'{pkg}/msg/{name}')
        return value


def main(argv: list[str] | None = None) -> int:
    from ts_sim.conversions import JPEG_CHROMA_SUBSAMPLING

    parser = argparse.ArgumentParser(
        prog='make_bags', description='Write the simulated scenario bags (rosbag2 MCAP).'
    )
    parser.add_argument('--out', default='bags', help='folder that receives <scenario>/ bags')
    parser.add_argument('--scenario', action='append', default=None,
                        help=f'scenario name or YAML path (default: all of '
                             f'{", ".join(scenario_names())})')
    parser.add_argument('--seed', type=int, default=7, help='run seed (default 7)')
    parser.add_argument('--rate', type=float, default=None, help='image rate in Hz')
    parser.add_argument('--quality', type=int, default=75, help='JPEG quality 1-100')
    parser.add_argument('--chroma', default='420', choices=JPEG_CHROMA_SUBSAMPLING,
                        help="JPEG chroma subsampling: 420 (default, as camera drivers and "
                             "compressed_image_transport write) or 444 (full-resolution chroma)")
    parser.add_argument('--demos', type=int, default=None, help='number of demonstrations')
    parser.add_argument('--force', action='store_true', help='replace existing bag folders')
    args = parser.parse_args(argv)
    try:
        if not 1 <= args.quality <= 100:
            raise SimError(f'--quality must be in 1..100, got {args.quality}')
        if args.rate is not None and not (math.isfinite(args.rate) and args.rate > 0):
            raise SimError(f'--rate must be a positive number, got {args.rate}')
        out = Path(args.out)
        if not out.is_dir():
            raise SimError(f'output folder {out} does not exist')
        scenarios = [load_scenario(s) for s in (args.scenario or scenario_names())]
        for scenario in scenarios:
            target = out / scenario.name
            if target.exists():
                if not args.force:
                    raise SimError(f'{target} exists; pass --force to replace it')
                shutil.rmtree(target)
            summary = write_scenario_bag(scenario, target, seed=args.seed, rate_hz=args.rate,
                                         jpeg_quality=args.quality, jpeg_chroma=args.chroma,
                                         n_demonstrations=args.demos)
            print(f'{summary.scenario}: {summary.path} {summary.frames} frames, '
                  f'{summary.duration_s:.1f} s, {summary.size_bytes / 1e6:.2f} MB, '
                  f'written in {summary.seconds:.1f} s', flush=True)
    except (SimError, BagError, OSError) as err:
        print(f'make_bags: {err}', file=sys.stderr)
        return 2
    return 0


if __name__ == '__main__':
    sys.exit(main())
