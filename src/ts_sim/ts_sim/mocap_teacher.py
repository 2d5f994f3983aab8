"""Simulated VICON teacher: the 49-DOF human model drives markers (the Fig. 5 experiment).

The right hand draws the symbol "8" in the air in front of the right shoulder for the whole
demonstration; the left arm is held still in a sequence of postures (default: comfortable rest
I, then the tiring or awkward postures II-IV), with minimum-jerk transitions between them. The
right arm follows its figure-eight by damped-least-squares IK on the right-arm joints; markers
are the marker map's body points on the model, optionally with Gaussian noise, labelled with an
optional ``Subject:`` prefix as Vicon Nexus writes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from ts_human_model.kinematics import PointSet
from ts_human_model.markers import MarkerMap, load_marker_map
from ts_human_model.model import HumanModel

# Left-arm postures (joint angles in degrees; joints not named stay at rest).
LEFT_ARM_POSTURES: dict[str, dict[str, float]] = {
    'I': {},  # hanging relaxed at the side: the rest posture
    'II': {'l_shoulder_abduction': 90.0, 'l_elbow_flexion': 0.0},  # straight out sideways
    'III': {'l_shoulder_flexion': 90.0, 'l_elbow_flexion': 5.0,  # straight forward, palm down
            'l_forearm_pronation': 60.0},
    'IV': {'l_shoulder_flexion': 150.0, 'l_shoulder_abduction': 20.0,  # hand behind the head
           'l_shoulder_rotation': -60.0, 'l_elbow_flexion': 120.0, 'l_wrist_flexion': 50.0},
}
COMFORTABLE = ('I',)


@dataclass(frozen=True)
class Figure8Config:
    """Timing and geometry of one figure-eight demonstration (s, m, Hz)."""

    phases: tuple[str, ...] = ('I', 'II', 'III', 'IV')
    phase_s: float = 4.0  # still time per left-arm posture
    transition_s: float = 1.0  # minimum-jerk move between postures
    eight_period_s: float = 2.0  # one full "8"
    eight_width_m: float = 0.20
    eight_height_m: float = 0.30
    eight_centre: tuple[float, float, float] = (0.40, -0.22, 0.10)  # in the pelvis frame,
    # relative to the rest position of the right shoulder joint (forward, left, up)
    rate_hz: float = 100.0
    noise_m: float = 0.0
    position: tuple[float, float] = (1.0, 0.0)  # pelvis x, y in world (m)
    yaw: float = float(np.pi)  # facing -x, towards the robot
    subject: str = 'Teacher'
    postures: dict[str, dict[str, float]] = field(default_factory=lambda: dict(LEFT_ARM_POSTURES))


@dataclass
class MocapDemonstration:
    """Generated markers: times (N,), labels (M,), positions (N, M, 3) m, ground truth q (N, nq),
    phase name per frame ('' during a transition), demonstration index."""

    index: int
    times: NDArray[np.float64]
    labels: list[str]
    positions: NDArray[np.float64]
    q: NDArray[np.float64]
    phase: list[str]


def _minimum_jerk(s: NDArray[np.float64]) -> NDArray[np.float64]:
    s = np.clip(s, 0.0, 1.0)
    return 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5


def left_arm_schedule(model: HumanModel, config: Figure8Config,
                      times: NDArray[np.float64]) -> tuple[NDArray[np.float64], list[str]]:
    """(N, 49) joint angles with the left arm's postures and transitions; phase per frame."""
    angles = np.tile(model.rest, (len(times), 1))
    targets = []
    for name in config.phases:
        a = model.rest.copy()
        for joint, deg in config.postures[name].items():
            a[model.v_index[joint] - 6] = np.radians(deg)
        targets.append(np.clip(a, model.lower, model.upper))
    phase = []
    span = config.phase_s + config.transition_s
    for k, t in enumerate(times):
        i = min(int(t // span), len(targets) - 1)
        local = t - i * span
        if local <= config.phase_s or i == len(targets) - 1:
            angles[k] = targets[i]
            phase.append(config.phases[i])
        else:
            nxt = min(i + 1, len(targets) - 1)
            s = _minimum_jerk(np.array((local - config.phase_s) / config.transition_s))
            angles[k] = targets[i] + s * (targets[nxt] - targets[i])
            phase.append('')
    return angles, phase


def figure8_demonstration(config: Figure8Config | None = None,
                          rng: np.random.Generator | None = None, index: int = 0,
                          model: HumanModel | None = None,
                          marker_map: MarkerMap | None = None) -> MocapDemonstration:
    """One demonstration of the Fig. 5 movement (see module doc)."""
    config = config or Figure8Config()
    rng = rng or np.random.default_rng(0)
    model = model or HumanModel()
    marker_map = marker_map or load_marker_map()
    duration = len(config.phases) * config.phase_s + (len(config.phases) - 1) * config.transition_s
    times = np.arange(round(duration * config.rate_hz) + 1) / config.rate_hz
    angles, phase = left_arm_schedule(model, config, times)
    base = model.configuration(position=(*config.position, model.body.pelvis_height_m),
                               yaw=config.yaw)
    data = model.model.createData()
    # figure-eight target of the right hand in world
    pin.forwardKinematics(model.model, data, base)
    shoulder = data.oMi[model.segment_joint['r_upper_arm']].translation.copy()
    R = data.oMi[model.segment_joint['pelvis']].rotation.copy()
    w = 2 * np.pi / config.eight_period_s
    local = np.stack([np.zeros_like(times),
                      0.5 * config.eight_width_m * np.sin(2 * w * times),
                      0.5 * config.eight_height_m * np.sin(w * times)], axis=1)
    targets = shoulder + (np.array(config.eight_centre) + local) @ R.T
    hand = PointSet(model, ['r_hand'], np.array([[0.0, 0.0, -0.5 *
                                                  model.body.lengths['hand_to_tip']]]))
    arm_v = np.array([model.v_index[n] for n in ('r_shoulder_flexion', 'r_shoulder_abduction',
                                                 'r_shoulder_rotation', 'r_elbow_flexion')])
    # start the right arm roughly forward so the IK lands in the natural elbow-down branch
    right = model.set_angles(base, {'r_shoulder_flexion': 0.9, 'r_elbow_flexion': 0.9})[7:]
    right = right[arm_v - 6]
    points = PointSet(model, [m.segment for m in marker_map.markers],
                      marker_map.scaled_offsets(model.height_m))
    q_all = np.zeros((len(times), model.nq))
    xyz = np.zeros((len(times), len(marker_map.markers), 3))
    for k in range(len(times)):
        q = base.copy()
        q[7:] = angles[k]
        q[arm_v + 1] = right
        for _ in range(30 if k == 0 else 5):  # DLS on four right-arm joints
            pin.computeJointJacobians(model.model, data, q)
            p = hand.positions(data)
            J = hand.jacobians(data, p)[0][:, arm_v]
            e = targets[k] - p[0]
            dq = J.T @ np.linalg.solve(J @ J.T + 1e-4 * np.eye(3), e)
            q[arm_v + 1] = np.clip(q[arm_v + 1] + dq, model.lower[arm_v - 6],
                                   model.upper[arm_v - 6])
        right = q[arm_v + 1].copy()
        q_all[k] = q
        pin.forwardKinematics(model.model, data, q)
        xyz[k] = points.positions(data)
    if config.noise_m > 0:
        xyz = xyz + rng.normal(0.0, config.noise_m, xyz.shape)
    prefix = f'{config.subject}:' if config.subject else ''
    labels = [prefix + m.label for m in marker_map.markers]
    return MocapDemonstration(index, times, labels, xyz, q_all, phase)


def held_arm_demonstrations(posture: str, n_demonstrations: int = 3,
                            rng: np.random.Generator | None = None, noise_m: float = 0.002,
                            model: HumanModel | None = None) -> list[MocapDemonstration]:
    """Demonstrations in which the right hand draws the 8 and the left arm stays in one posture
    the whole time (for the kinetic criterion): placements and speeds vary a little."""
    rng = rng or np.random.default_rng(0)
    model = model or HumanModel()
    out = []
    for j in range(n_demonstrations):
        cfg = Figure8Config(phases=(posture,), phase_s=4.0 + rng.uniform(-0.5, 0.5),
                            eight_period_s=2.0 * rng.uniform(0.85, 1.15), noise_m=noise_m,
                            position=(1.0 + rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)),
                            yaw=float(np.pi + rng.uniform(-0.2, 0.2)))
        out.append(figure8_demonstration(cfg, rng, j, model))
    return out


def write_figure8_bag(out: str, n_demonstrations: int = 2, seed: int = 5, noise_m: float = 0.002,
                      rate_hz: float = 100.0, gap_s: float = 1.0) -> int:
    """Write ``n_demonstrations`` Fig. 5 movements (placement and speed varied from the second
    on) as ``/mocap/markers`` with ``/demonstration/index`` to a new bag; returns frame count."""
    from ts_human_model.c3d_to_bag import write_recording_bag
    from ts_human_model.mocap_io import MocapRecording

    rng = np.random.default_rng(seed)
    model = HumanModel()
    chunks, spans, labels, start = [], [], None, 0
    gap = round(gap_s * rate_hz)
    for j in range(n_demonstrations):
        if j == 0:
            cfg = Figure8Config(noise_m=noise_m, rate_hz=rate_hz)
        else:
            cfg = Figure8Config(noise_m=noise_m, rate_hz=rate_hz,
                                eight_period_s=2.0 * rng.uniform(0.85, 1.15),
                                position=(1.0 + rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1)),
                                yaw=float(np.pi + rng.uniform(-0.2, 0.2)))
        demo = figure8_demonstration(cfg, rng, j, model)
        labels = demo.labels
        chunks.append(demo.positions)
        spans.append((j, start, start + len(demo.times)))
        start += len(demo.times)
        if j < n_demonstrations - 1:  # the teacher stands still between demonstrations
            chunks.append(np.repeat(demo.positions[-1:], gap, axis=0))
            start += gap
    recording = MocapRecording(list(labels or []), rate_hz, np.concatenate(chunks), 'm',
                               'ts_sim.mocap_teacher')
    return write_recording_bag(recording, out, demonstration_spans=spans)


def main(argv: list[str] | None = None) -> int:
    """``make_mocap_bag OUT``: the bundled ``bags/figure8`` bag (deterministic for a seed)."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(prog='make_mocap_bag', description=main.__doc__)
    parser.add_argument('out', help='bag folder to create (must not exist)')
    parser.add_argument('--demonstrations', type=int, default=2)
    parser.add_argument('--seed', type=int, default=5)
    parser.add_argument('--noise', type=float, default=0.002, help='marker noise (m)')
    parser.add_argument('--rate', type=float, default=100.0, help='frame rate (Hz)')
    args = parser.parse_args(argv)
    from ts_human_model.errors import HumanModelError
    from ts_rosbag import BagError

    if args.demonstrations < 1 or not args.rate > 0 or args.noise < 0:
        sys.stderr.write('make_mocap_bag: need --demonstrations >= 1, --rate > 0, --noise >= 0\n')
        return 2
    try:
        n = write_figure8_bag(args.out, args.demonstrations, args.seed, args.noise, args.rate)
    except (HumanModelError, BagError) as err:
        sys.stderr.write(f'make_mocap_bag: {err}\n')
        return 2
    print(f'make_mocap_bag: {n} frames, {args.demonstrations} demonstrations -> {args.out}')
    return 0
