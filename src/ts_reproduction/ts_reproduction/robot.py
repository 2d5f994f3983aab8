"""The robot: a humanoid URDF loaded with Pinocchio, its hands, joint limits and body capsules.

Default robot: PAL Robotics' TALOS (``talos_data/robots/talos_reduced.urdf`` of
example-robot-data), an adult-sized humanoid (1.75 m) with two 7-DOF arms, a 2-DOF torso and a
2-DOF neck. It is chosen over iCub (child-sized, about 0.3 m arm reach) and Romeo because its
workspace has the size of the human teacher's, so object paths demonstrated by an adult can be
reproduced without rescaling (the correspondence problem stays in task space, paper section I).
Any URDF can be passed instead, with its own hand frames and joint list (``RobotConfig``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ts_reproduction.errors import RobotModelError

ROBOTS_DIR = 'cmeel.prefix/share/example-robot-data/robots'
DEFAULT_URDF = 'talos_data/robots/talos_reduced.urdf'

TALOS_ACTIVE = ('torso_1_joint', 'torso_2_joint',
                'arm_left_1_joint', 'arm_left_2_joint', 'arm_left_3_joint', 'arm_left_4_joint',
                'arm_left_5_joint', 'arm_left_6_joint', 'arm_left_7_joint',
                'arm_right_1_joint', 'arm_right_2_joint', 'arm_right_3_joint',
                'arm_right_4_joint', 'arm_right_5_joint', 'arm_right_6_joint',
                'arm_right_7_joint')
# home posture: hands 0.42 m in front of the pelvis, 0.43 m apart, elbows bent
TALOS_HOME = {'arm_left_1_joint': -0.3, 'arm_left_2_joint': 0.15, 'arm_left_4_joint': -1.6,
              'arm_right_1_joint': 0.3, 'arm_right_2_joint': -0.15, 'arm_right_4_joint': -1.6}
# Capsules (frame a, frame b, radius in m) of the body; hands are spheres at the hand frames.
TALOS_CAPSULES = (('base_link', 'torso_2_link', 0.17), ('torso_2_link', 'head_2_link', 0.14),
                  ('arm_left_1_link', 'arm_left_4_link', 0.07),
                  ('arm_left_4_link', 'arm_left_7_link', 0.06),
                  ('arm_right_1_link', 'arm_right_4_link', 0.07),
                  ('arm_right_4_link', 'arm_right_7_link', 0.06))


def example_robot_data_dir() -> str:
    """Folder of example-robot-data's robots inside the installed ``cmeel.prefix``."""
    import pinocchio

    site = os.path.dirname(os.path.dirname(os.path.abspath(pinocchio.__file__)))
    for base in (site, os.path.dirname(site), os.path.dirname(os.path.dirname(site))):
        cand = os.path.join(base, ROBOTS_DIR)
        if os.path.isdir(cand):
            return cand
    import sysconfig

    cand = os.path.join(sysconfig.get_paths()['purelib'], ROBOTS_DIR)
    if os.path.isdir(cand):
        return cand
    raise RobotModelError('example-robot-data is not installed (no cmeel.prefix robots folder); '
                          'pip install example-robot-data or pass urdf=<path>')


@dataclass(frozen=True)
class RobotConfig:
    """Which URDF, which joints move, which frames are the hands, where the robot stands.

    ``hands`` maps a hand name to its frame; ``active_joints`` are the joints the whole-body
    controller moves (others stay at ``home``); ``capsules`` (frame, frame, radius) approximate
    the body for collision checks; ``base_position``/``base_yaw`` place the URDF root in world.
    """

    urdf: str = ''
    hands: tuple[tuple[str, str], ...] = (('left', 'gripper_left_base_link'),
                                          ('right', 'gripper_right_base_link'))
    hand_arm_prefix: tuple[tuple[str, str], ...] = (('left', 'arm_left'),
                                                    ('right', 'arm_right'))
    active_joints: tuple[str, ...] = TALOS_ACTIVE
    home: tuple[tuple[str, float], ...] = tuple(TALOS_HOME.items())
    capsules: tuple[tuple[str, str, float], ...] = TALOS_CAPSULES
    hand_radius: float = 0.05
    base_position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_yaw: float = 0.0
    limit_margin: float = 1e-3


@dataclass
class RobotModel:
    """Pinocchio model and data plus the active-joint view used by the controller."""

    config: RobotConfig
    urdf_path: str
    model: object = field(repr=False)
    data: object = field(repr=False)
    name: str
    joint_names: list[str]
    active_idx_q: NDArray[np.int64]
    active_idx_v: NDArray[np.int64]
    lower: NDArray[np.float64]
    upper: NDArray[np.float64]
    velocity_limit: NDArray[np.float64]
    hand_names: list[str]
    hand_frames: list[int]
    capsule_frames: list[tuple[int, int, float, str]]
    q_home: NDArray[np.float64]
    base_rotation: NDArray[np.float64]
    base_translation: NDArray[np.float64]

    @property
    def n_active(self) -> int:
        return int(self.active_idx_q.size)

    def full_q(self, q_active: NDArray[np.float64]) -> NDArray[np.float64]:
        q = self.q_home.copy()
        q[self.active_idx_q] = q_active
        return q

    def home_active(self) -> NDArray[np.float64]:
        return self.q_home[self.active_idx_q].copy()

    def clip(self, q_active: NDArray[np.float64]) -> NDArray[np.float64]:
        """Clamp into the URDF limits shrunk by ``limit_margin`` (never beyond a limit)."""
        m = self.config.limit_margin
        return np.minimum(np.maximum(q_active, self.lower + m), self.upper - m)

    def to_world(self, p: NDArray[np.float64]) -> NDArray[np.float64]:
        return p @ self.base_rotation.T + self.base_translation

    def kinematics(self, q_active: NDArray[np.float64], hands: list[int] | None = None,
                   jacobians: bool = True) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World positions (H, 3) of the hands and their Jacobians (H, 3, n_active)."""
        import pinocchio as pin

        model, data = self.model, self.data
        q = self.full_q(q_active)
        sel = list(range(len(self.hand_frames))) if hands is None else hands
        if jacobians:
            pin.computeJointJacobians(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        pos = np.empty((len(sel), 3))
        jac = np.empty((len(sel), 3, self.n_active))
        R = self.base_rotation
        for i, h in enumerate(sel):
            fid = self.hand_frames[h]
            pos[i] = R @ data.oMf[fid].translation + self.base_translation
            if jacobians:
                J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
                jac[i] = R @ J[:, self.active_idx_v]
        return pos, jac

    def capsule_points(self) -> NDArray[np.float64]:
        """End points (C, 2, 3) in world of the body capsules for the last kinematics call."""
        out = np.empty((len(self.capsule_frames), 2, 3))
        for c, (fa, fb, _r, _tag) in enumerate(self.capsule_frames):
            out[c, 0] = self.data.oMf[fa].translation
            out[c, 1] = self.data.oMf[fb].translation
        return out @ self.base_rotation.T + self.base_translation


def load_robot(config: RobotConfig | None = None) -> RobotModel:
    """Load the URDF with Pinocchio (fixed base) and resolve joints, hands and capsules."""
    import pinocchio as pin

    config = config or RobotConfig()
    path = config.urdf or os.path.join(example_robot_data_dir(), DEFAULT_URDF)
    if not os.path.isfile(path):
        raise RobotModelError(f'URDF {path!r} does not exist; pass an existing file as urdf')
    try:
        model = pin.buildModelFromUrdf(path)
    except (RuntimeError, ValueError) as err:
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise RobotModelError(f'URDF {path!r} does not load: {first}') from err
    data = model.createData()
    names = list(model.names)
    missing = [j for j in config.active_joints if j not in names]
    if missing:
        raise RobotModelError(f'URDF {path!r} has no joints {missing}; set active_joints to '
                              f'joints of this robot (it has {names[1:8]}...)')
    idx_q, idx_v = [], []
    for j in config.active_joints:
        jm = model.joints[model.getJointId(j)]
        if jm.nq != 1:
            raise RobotModelError(f'active joint {j!r} is not a 1-DOF joint')
        idx_q.append(jm.idx_q)
        idx_v.append(jm.idx_v)
    idx_q_a = np.array(idx_q, dtype=np.int64)
    idx_v_a = np.array(idx_v, dtype=np.int64)
    lower = np.asarray(model.lowerPositionLimit, dtype=float)[idx_q_a]
    upper = np.asarray(model.upperPositionLimit, dtype=float)[idx_q_a]
    if np.any(~np.isfinite(lower)) or np.any(~np.isfinite(upper)) or np.any(upper <= lower):
        raise RobotModelError(f'URDF {path!r} lacks finite joint limits on the active joints')
    vel = np.asarray(model.velocityLimit, dtype=float)[idx_v_a]
    vel = np.where(np.isfinite(vel) & (vel > 0), vel, 2.0)

    def frame(name: str) -> int:
        if not model.existFrame(name):
            raise RobotModelError(f'URDF {path!r} has no frame {name!r}; set hands/capsules')
        return int(model.getFrameId(name))

    hand_names = [h for h, _ in config.hands]
    hand_frames = [frame(f) for _, f in config.hands]
    prefixes = dict(config.hand_arm_prefix)
    caps = []
    for fa, fb, r in config.capsules:
        tag = next((p for p in prefixes.values() if fa.startswith(p) or fb.startswith(p)), '')
        caps.append((frame(fa), frame(fb), float(r), tag))
    q_home = np.asarray(pin.neutral(model), dtype=float)
    for j, v in config.home:
        if j in names:
            q_home[model.joints[model.getJointId(j)].idx_q] = v
    m = config.limit_margin
    q_home[idx_q_a] = np.clip(q_home[idx_q_a], lower + m, upper - m)
    c, s = np.cos(config.base_yaw), np.sin(config.base_yaw)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return RobotModel(config=config, urdf_path=path, model=model, data=data,
                      name=str(model.name or os.path.basename(path)),
                      joint_names=list(config.active_joints), active_idx_q=idx_q_a,
                      active_idx_v=idx_v_a, lower=lower, upper=upper, velocity_limit=vel,
                      hand_names=hand_names, hand_frames=hand_frames, capsule_frames=caps,
                      q_home=q_home, base_rotation=rot,
                      base_translation=np.asarray(config.base_position, dtype=float))


def place_robot(robot: RobotModel, hand: int, world_point: NDArray[np.float64]) -> None:
    """Translate the robot so that hand ``hand`` in the home posture is at ``world_point``."""
    robot.base_translation = np.zeros(3)
    pos, _ = robot.kinematics(robot.home_active(), jacobians=False)
    robot.base_translation = np.asarray(world_point, dtype=float) - pos[hand]


def robot_config(urdf: str = '', active_joints: list[str] | tuple[str, ...] = (),
                 hands: list[str] | tuple[str, ...] = (), **kwargs: object) -> RobotConfig:
    """RobotConfig from parameter strings: ``hands`` as ``name=frame`` (``left=l_hand``).

    With a URDF of another robot give its ``active_joints`` and ``hands``; the TALOS body
    capsules and home posture are then dropped (hands still avoid objects and each other), and
    each hand's arm is taken to be the joints whose names share the hand name's first letter
    prefix (``l_``/``left``), which only matters for the capsule exclusion.
    """
    cfg: dict[str, object] = dict(kwargs)
    if urdf:
        cfg['urdf'] = urdf
    if active_joints:
        cfg['active_joints'] = tuple(active_joints)
        cfg['home'] = ()
        cfg['capsules'] = ()
    if hands:
        pairs = []
        for h in hands:
            name, sep, frame = h.partition('=')
            if not sep or not name or not frame:
                raise RobotModelError(f'hand {h!r} must be written name=frame, e.g. left=l_hand')
            pairs.append((name.strip(), frame.strip()))
        cfg['hands'] = tuple(pairs)
        cfg['hand_arm_prefix'] = tuple((n, n) for n, _ in pairs)
    return RobotConfig(**cfg)  # type: ignore[arg-type]
