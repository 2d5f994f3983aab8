"""The 49-DOF human body (Fig. 4) built in code for Pinocchio.

A free-floating pelvis carries a tree of 49 revolute joints (a Santos-like breakdown):

- spine and neck, 5 x 3: lumbar (pelvis-abdomen), lower thoracic (abdomen-lower thorax),
  upper thoracic (lower-upper thorax), lower cervical (thorax-neck), upper cervical (neck-head);
- per arm, 10: sternoclavicular elevation, protraction and axial rotation; shoulder flexion,
  abduction and rotation; elbow flexion; forearm pronation; wrist flexion and deviation;
- per leg, 7: hip flexion, abduction and rotation; knee flexion; ankle dorsiflexion and
  inversion; toe flexion.

Every segment frame is parallel to the pelvis frame in the rest posture (x forward, y left,
z up, REP 103), so the axes below are read in that posture. Right-side axes are the left ones
mirrored in the sagittal plane (x and z components negated). Segment lengths, masses, centres of
mass and inertias come from :mod:`ts_human_model.anthropometry` (de Leva 1996).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from . import anthropometry as anth
from .errors import ModelError

SIDES = ('left', 'right')
_PREFIX = {'left': 'l', 'right': 'r'}


@dataclass(frozen=True)
class Dof:
    """One revolute degree of freedom: name, axis (parent frame, rest posture), limits, rest."""

    name: str
    axis: tuple[float, float, float]
    lower_deg: float
    upper_deg: float
    rest_deg: float = 0.0


@dataclass(frozen=True)
class JointGroup:
    """A joint between two segments made of 1-3 revolute DOFs about a common centre."""

    name: str
    parent: str
    child: str
    origin: tuple[float, float, float]  # joint centre in the parent segment frame (m)
    dofs: tuple[Dof, ...]


@dataclass(frozen=True)
class Capsule:
    """Collision capsule: segment, end points in the segment frame (m), radius (m)."""

    segment: str
    p0: tuple[float, float, float]
    p1: tuple[float, float, float]
    radius: float


@dataclass(frozen=True)
class SegmentInertia:
    """Mass (kg), centre of mass in the segment frame (m), diagonal inertia about the CM."""

    mass: float
    com: tuple[float, float, float]
    inertia_diag: tuple[float, float, float]


def _mirror(axis: tuple[float, float, float]) -> tuple[float, float, float]:
    return (-axis[0], axis[1], -axis[2])


def _side_point(p: tuple[float, float, float], side: str) -> tuple[float, float, float]:
    return p if side == 'left' else (p[0], -p[1], p[2])


X, Y, Z = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)
NX, NY, NZ = (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0)

# Left-side DOFs: (suffix, axis, lower, upper, rest) in degrees.
_ARM_DOFS = {
    'sc': [('sc_elevation', X, -10, 45, 0), ('sc_protraction', NZ, -25, 25, 0),
           ('sc_rotation', Y, -10, 40, 0)],
    'shoulder': [('shoulder_flexion', NY, -60, 170, 0), ('shoulder_abduction', X, -30, 160, 5),
                 ('shoulder_rotation', NZ, -90, 70, 0)],
    'elbow': [('elbow_flexion', NY, -10, 145, 10)],
    'forearm': [('forearm_pronation', NZ, -85, 75, 0)],
    'wrist': [('wrist_flexion', NX, -70, 80, 0), ('wrist_deviation', NY, -20, 30, 0)],
}
_LEG_DOFS = {
    'hip': [('hip_flexion', NY, -20, 120, 0), ('hip_abduction', X, -30, 45, 0),
            ('hip_rotation', NZ, -45, 40, 0)],
    'knee': [('knee_flexion', Y, 0, 140, 0)],
    'ankle': [('ankle_dorsiflexion', NY, -50, 20, 0), ('ankle_inversion', NX, -20, 35, 0)],
    'toe': [('toe_flexion', Y, -40, 60, 0)],
}
_SPINE = [  # (joint, parent, child, flexion, lateral, rotation limits (+/-) in degrees)
    ('lumbar', 'pelvis', 'abdomen', (-30, 60), 25, 15),
    ('thoracic_lower', 'abdomen', 'thorax_lower', (-15, 30), 15, 20),
    ('thoracic_upper', 'thorax_lower', 'thorax_upper', (-15, 30), 15, 20),
    ('cervical_lower', 'thorax_upper', 'neck', (-40, 40), 30, 40),
    ('cervical_upper', 'neck', 'head', (-25, 25), 10, 40),
]


@dataclass
class HumanBody:
    """Geometry and inertia of the body (no Pinocchio objects): the single source for the
    Pinocchio model, the URDF export, the collision model and the marker landmarks."""

    height_m: float
    mass_kg: float
    joints: list[JointGroup] = field(default_factory=list)
    inertias: dict[str, SegmentInertia] = field(default_factory=dict)
    capsules: list[Capsule] = field(default_factory=list)
    lengths: dict[str, float] = field(default_factory=dict)
    segments: list[str] = field(default_factory=list)
    pelvis_height_m: float = 0.0


def build_body(height_m: float = 1.8, mass_kg: float = 81.4) -> HumanBody:
    """Lay out the 49-DOF body for a teacher of ``height_m`` and ``mass_kg``."""
    seg = anth.scaled_segments(height_m, mass_kg)
    H = height_m
    L = {k: v.length_m for k, v in seg.items()}
    body = HumanBody(height_m=height_m, mass_kg=mass_kg)
    ut_half = L['upper_trunk'] / 2.0
    neck_len = anth.NECK_FRACTION * L['head']
    ankle_height = H - (L['thigh'] + L['shank'] + L['lower_trunk'] + L['middle_trunk']
                        + L['upper_trunk'] + L['head'])
    if ankle_height <= 0.01:
        raise ModelError(f'segment lengths exceed the stature {H} m')
    body.pelvis_height_m = ankle_height + L['shank'] + L['thigh']
    foot = L['foot']
    body.lengths = dict(L, neck=neck_len, ankle_height=ankle_height,
                        hand_to_tip=anth.HAND_LENGTH_TO_TIP * H)

    # Spine: origins along the z axis of the parent segment.
    spine_origin = {'lumbar': L['lower_trunk'], 'thoracic_lower': L['middle_trunk'],
                    'thoracic_upper': ut_half, 'cervical_lower': ut_half,
                    'cervical_upper': neck_len}
    for name, parent, child, flex, lat, rot in _SPINE:
        dofs = (Dof(f'{name}_flexion', Y, flex[0], flex[1]),
                Dof(f'{name}_lateral', X, -lat, lat),
                Dof(f'{name}_rotation', Z, -rot, rot))
        body.joints.append(JointGroup(name, parent, child, (0.0, 0.0, spine_origin[name]), dofs))

    sc = tuple(H * c for c in anth.STERNOCLAVICULAR)
    gh = tuple(H * c for c in anth.GLENOHUMERAL_FROM_CERV)
    sc_in_thorax = (sc[0], sc[1], ut_half + sc[2])
    clavicle = tuple(g - s for g, s in zip(gh, sc, strict=True))
    for side in SIDES:
        p = _PREFIX[side]

        def dofs(group: list, side: str = side, p: str = p) -> tuple[Dof, ...]:
            return tuple(Dof(f'{p}_{n}', a if side == 'left' else _mirror(a), lo, hi, r)
                         for n, a, lo, hi, r in group)

        arm = [('sc', 'thorax_upper', 'clavicle', sc_in_thorax, _ARM_DOFS['sc']),
               ('shoulder', 'clavicle', 'upper_arm', clavicle, _ARM_DOFS['shoulder']),
               ('elbow', 'upper_arm', 'forearm', (0, 0, -L['upper_arm']), _ARM_DOFS['elbow']),
               ('forearm', 'forearm', 'forearm_distal', (0, 0, 0), _ARM_DOFS['forearm']),
               ('wrist', 'forearm_distal', 'hand', (0, 0, -L['forearm']), _ARM_DOFS['wrist'])]
        leg = [('hip', 'pelvis', 'thigh', (0, H * anth.HIP_HALF_WIDTH, 0), _LEG_DOFS['hip']),
               ('knee', 'thigh', 'shank', (0, 0, -L['thigh']), _LEG_DOFS['knee']),
               ('ankle', 'shank', 'foot', (0, 0, -L['shank']), _LEG_DOFS['ankle']),
               ('toe', 'foot', 'toes',
                ((anth.TOE_JOINT - anth.HEEL_BEHIND_ANKLE) * foot, 0, -0.8 * ankle_height),
                _LEG_DOFS['toe'])]
        for name, parent, child, origin, group in arm + leg:
            parent_name = parent if parent in ('thorax_upper', 'pelvis') else f'{p}_{parent}'
            body.joints.append(JointGroup(f'{p}_{name}', parent_name, f'{p}_{child}',
                                          _side_point(tuple(map(float, origin)), side),
                                          dofs(group)))

    def inertia(name: str, com: tuple[float, float, float], frac: float = 1.0) -> SegmentInertia:
        s = seg[name]
        return SegmentInertia(s.mass_kg * frac, com, tuple(i * frac for i in s.inertia_diag))

    ut = seg['upper_trunk']
    # The upper trunk is split at mid-length; with each half's CM at its midpoint, the masses
    # 9.98 % (lower) and 90.02 % (upper) keep de Leva's combined CM at 29.99 % from CERV.
    f_lower = (ut.com_fraction - 0.25) / 0.5
    body.inertias['pelvis'] = inertia('lower_trunk', (0, 0, (1 - seg['lower_trunk'].com_fraction)
                                                      * L['lower_trunk']))
    body.inertias['abdomen'] = inertia('middle_trunk', (0, 0, (1 - seg['middle_trunk'].com_fraction)
                                                        * L['middle_trunk']))
    body.inertias['thorax_lower'] = inertia('upper_trunk', (0, 0, ut_half / 2), f_lower)
    body.inertias['thorax_upper'] = inertia('upper_trunk', (0, 0, ut_half / 2), 1 - f_lower)
    head_com_above_cerv = (1 - seg['head'].com_fraction) * L['head']
    body.inertias['head'] = inertia('head', (0, 0, head_com_above_cerv - neck_len))
    for side in SIDES:
        p = _PREFIX[side]
        body.inertias[f'{p}_upper_arm'] = inertia(
            'upper_arm', (0, 0, -seg['upper_arm'].com_fraction * L['upper_arm']))
        body.inertias[f'{p}_forearm_distal'] = inertia(
            'forearm', (0, 0, -seg['forearm'].com_fraction * L['forearm']))
        body.inertias[f'{p}_hand'] = inertia('hand', (0, 0, -seg['hand'].com_fraction * L['hand']))
        body.inertias[f'{p}_thigh'] = inertia('thigh', (0, 0, -seg['thigh'].com_fraction
                                                        * L['thigh']))
        body.inertias[f'{p}_shank'] = inertia('shank', (0, 0, -seg['shank'].com_fraction
                                                        * L['shank']))
        heel_x = -anth.HEEL_BEHIND_ANKLE * foot
        body.inertias[f'{p}_foot'] = inertia(
            'foot', (heel_x + seg['foot'].com_fraction * foot, 0, -0.5 * ankle_height))

    body.segments = ['pelvis'] + [j.child for j in body.joints]
    body.capsules = _capsules(body)
    return body


def _capsules(body: HumanBody) -> list[Capsule]:
    L, H = body.lengths, body.height_m
    ut_half = L['upper_trunk'] / 2
    caps = [Capsule('pelvis', (0, 0.04 * H, 0.02 * H), (0, -0.04 * H, 0.02 * H), 0.055 * H),
            Capsule('abdomen', (0, 0, 0.2 * L['middle_trunk']), (0, 0, 0.9 * L['middle_trunk']),
                    0.06 * H),
            Capsule('thorax_lower', (0, 0.03 * H, 0.5 * ut_half), (0, -0.03 * H, 0.5 * ut_half),
                    0.06 * H),
            Capsule('thorax_upper', (0, 0.035 * H, 0.3 * ut_half), (0, -0.035 * H, 0.3 * ut_half),
                    0.058 * H),
            Capsule('head', (0.01 * H, 0, 0.03 * H), (0.01 * H, 0, 0.07 * H), 0.055 * H)]
    for side in SIDES:
        p = _PREFIX[side]
        caps += [Capsule(f'{p}_upper_arm', (0, 0, -0.15 * L['upper_arm']),
                         (0, 0, -0.9 * L['upper_arm']), 0.024 * H),
                 Capsule(f'{p}_forearm_distal', (0, 0, -0.1 * L['forearm']),
                         (0, 0, -0.9 * L['forearm']), 0.02 * H),
                 Capsule(f'{p}_hand', (0, 0, -0.2 * L['hand']), (0, 0, -0.5 * L['hand_to_tip']),
                         0.018 * H),
                 Capsule(f'{p}_thigh', (0, 0, -0.15 * L['thigh']), (0, 0, -0.9 * L['thigh']),
                         0.035 * H),
                 Capsule(f'{p}_shank', (0, 0, -0.1 * L['shank']), (0, 0, -0.9 * L['shank']),
                         0.026 * H)]
    return caps


# Pairs checked for self-collision: an arm segment against the trunk, head, legs, other arm.
def collision_pairs(body: HumanBody) -> list[tuple[int, int]]:
    """Indices into ``body.capsules`` of the pairs the IK keeps apart (none touch at rest)."""
    names = [c.segment for c in body.capsules]
    pairs = []
    for side in SIDES:
        p = _PREFIX[side]
        o = 'r' if p == 'l' else 'l'
        for distal in (f'{p}_forearm_distal', f'{p}_hand'):
            for other in ('pelvis', 'abdomen', 'thorax_lower', 'thorax_upper', 'head',
                          f'{p}_thigh', f'{o}_forearm_distal', f'{o}_hand', f'{o}_upper_arm'):
                pairs.append((names.index(distal), names.index(other)))
        pairs.append((names.index(f'{p}_upper_arm'), names.index('abdomen')))
        pairs.append((names.index(f'{p}_upper_arm'), names.index('head')))
    unique = sorted({tuple(sorted(pair)) for pair in pairs})
    return [(int(a), int(b)) for a, b in unique]


class HumanModel:
    """The Pinocchio model of a :class:`HumanBody` with a free-flyer pelvis.

    Configuration ``q`` (nq = 7 + 49): pelvis position (3), pelvis quaternion x, y, z, w (4),
    then the 49 joint angles in ``joint_names`` order (radians). Velocity ``v`` (nv = 6 + 49).
    """

    def __init__(self, height_m: float = 1.8, mass_kg: float = 81.4) -> None:
        self.body = build_body(height_m, mass_kg)
        self.height_m = height_m
        self.mass_kg = mass_kg
        self.model = pin.Model()
        self.model.name = 'human49'
        self.model.gravity = pin.Motion(np.array([0, 0, -9.81, 0, 0, 0]))
        self.segment_joint: dict[str, int] = {}
        dofs: list[Dof] = []
        root = self.model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), 'root')
        self.segment_joint['pelvis'] = root
        for group in self.body.joints:
            parent = self.segment_joint[group.parent]
            placement = pin.SE3(np.eye(3), np.array(group.origin, dtype=float))
            for dof in group.dofs:
                axis = np.array(dof.axis, dtype=float)
                parent = self.model.addJoint(parent, pin.JointModelRevoluteUnaligned(axis),
                                             placement, dof.name)
                placement = pin.SE3.Identity()
                dofs.append(dof)
            self.segment_joint[group.child] = parent
        for name, jid in self.segment_joint.items():
            inertia = self.body.inertias.get(name)
            if inertia is not None:
                self.model.appendBodyToJoint(jid, pin.Inertia(
                    inertia.mass, np.array(inertia.com, dtype=float),
                    np.diag(inertia.inertia_diag)), pin.SE3.Identity())
            self.model.addFrame(pin.Frame(name, jid, pin.SE3.Identity(), pin.FrameType.BODY))
        self.dofs = dofs
        self.joint_names = [d.name for d in dofs]
        if len(self.joint_names) != 49:
            raise ModelError(f'expected 49 DOFs, built {len(self.joint_names)}')
        self.lower = np.radians([d.lower_deg for d in dofs])
        self.upper = np.radians([d.upper_deg for d in dofs])
        self.rest = np.radians([d.rest_deg for d in dofs])
        lo = self.model.lowerPositionLimit.copy()
        hi = self.model.upperPositionLimit.copy()
        lo[:7], hi[:7] = -10.0, 10.0
        lo[7:], hi[7:] = self.lower, self.upper
        self.model.lowerPositionLimit, self.model.upperPositionLimit = lo, hi
        self.data = self.model.createData()
        # v index of each named DOF and the arm DOFs per side (selection matrix S, eq. 11)
        self.v_index = {n: 6 + i for i, n in enumerate(self.joint_names)}
        # "Arm joints" of eqs. 11 and 13: shoulder, elbow, forearm and wrist (the shoulder girdle,
        # sternoclavicular DOFs, belongs to the trunk chain and is left out).
        arm_groups = ('shoulder', 'elbow', 'forearm', 'wrist')
        self.arm_dofs = {side: [n for g in arm_groups for n, *_ in _ARM_DOFS[g]]
                         for side in SIDES}
        self.arm_joint_names = {side: [f'{_PREFIX[side]}_{n}' for n in self.arm_dofs[side]]
                                for side in SIDES}
        self.arm_v = {side: np.array([self.v_index[n] for n in names])
                      for side, names in self.arm_joint_names.items()}
        self.arm_segments = {side: [f'{_PREFIX[side]}_{s}' for s in
                                    ('upper_arm', 'forearm_distal', 'hand')] for side in SIDES}
        self.collision_pairs = collision_pairs(self.body)

    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        return int(self.model.nv)

    def configuration(self, angles: NDArray[np.float64] | None = None,
                      position: tuple[float, float, float] | None = None,
                      yaw: float = 0.0) -> NDArray[np.float64]:
        """q from joint angles (default: rest posture), a pelvis position and a heading."""
        q = np.zeros(self.nq)
        q[:3] = (0.0, 0.0, self.body.pelvis_height_m) if position is None else position
        q[3:7] = (0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2))
        q[7:] = self.rest if angles is None else angles
        return q

    def angles(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """The 49 joint angles of q."""
        return np.asarray(q[7:])

    def set_angles(self, q: NDArray[np.float64], values: dict[str, float]) -> NDArray[np.float64]:
        """Copy of q with the named joint angles (radians) replaced."""
        q = np.array(q, dtype=float)
        for name, value in values.items():
            if name not in self.v_index:
                raise ModelError(f'unknown joint {name!r}; joints are {self.joint_names}')
            q[self.v_index[name] + 1] = value
        return q

    def segment_mass(self, segment: str) -> float:
        inertia = self.body.inertias.get(segment)
        return 0.0 if inertia is None else inertia.mass

    def total_mass(self) -> float:
        return float(sum(i.mass for i in self.body.inertias.values()))
