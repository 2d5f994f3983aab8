"""URDF export of the 49-DOF body, so RViz and robot_state_publisher can show it.

Each multi-DOF joint becomes a chain of revolute joints through massless links named
``<segment>_<dof>_link``; capsules are written as a cylinder plus two spheres (URDF has no
capsule) for both visual and collision geometry. The root link is ``pelvis``; its pose in
``world`` comes from the configuration's free-flyer part (Pinocchio:
``buildModelFromXML(text, JointModelFreeFlyer())``).
"""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

import numpy as np

from .model import HumanBody, build_body


def _v(values: tuple[float, ...] | np.ndarray) -> str:
    return ' '.join(f'{float(x):.6g}' for x in values)


def _capsule_geometry(p0: np.ndarray, p1: np.ndarray, radius: float) -> list[tuple[str, str]]:
    """(origin xyz rpy, geometry xml) for the cylinder and the two end spheres of a capsule."""
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    out = []
    if length > 1e-9:
        d = axis / length
        pitch = float(np.arccos(np.clip(d[2], -1.0, 1.0)))
        yaw = float(np.arctan2(d[1], d[0]))
        centre = (p0 + p1) / 2
        out.append((f'xyz="{_v(centre)}" rpy="0 {pitch:.6g} {yaw:.6g}"',
                    f'<cylinder radius="{radius:.6g}" length="{length:.6g}"/>'))
    for p in (p0, p1):
        out.append((f'xyz="{_v(p)}" rpy="0 0 0"', f'<sphere radius="{radius:.6g}"/>'))
    return out


def body_to_urdf(body: HumanBody, name: str = 'human49') -> str:
    """The URDF text of ``body``."""
    caps: dict[str, list] = {}
    for c in body.capsules:
        caps.setdefault(c.segment, []).append(c)
    lines = ['<?xml version="1.0"?>', f'<robot name={quoteattr(name)}>',
             '  <material name="skin"><color rgba="0.85 0.7 0.6 1"/></material>']

    def link(segment: str) -> None:
        lines.append(f'  <link name={quoteattr(segment)}>')
        inertia = body.inertias.get(segment)
        if inertia is not None:
            ixx, iyy, izz = inertia.inertia_diag
            lines.extend(['    <inertial>', f'      <origin xyz="{_v(inertia.com)}" rpy="0 0 0"/>',
                      f'      <mass value="{inertia.mass:.6g}"/>',
                      f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" '
                      f'izz="{izz:.6g}"/>', '    </inertial>'])
        for c in caps.get(segment, []):
            for origin, geometry in _capsule_geometry(np.array(c.p0, float), np.array(c.p1, float),
                                                      c.radius):
                for tag in ('visual', 'collision'):
                    extra = '<material name="skin"/>' if tag == 'visual' else ''
                    lines.append(f'    <{tag}><origin {origin}/><geometry>{geometry}</geometry>'
                                 f'{extra}</{tag}>')
        lines.append('  </link>')

    link('pelvis')
    for group in body.joints:
        parent = group.parent
        origin = group.origin
        for k, dof in enumerate(group.dofs):
            last = k == len(group.dofs) - 1
            child = group.child if last else f'{group.child}_{dof.name}_link'
            if last:
                link(child)
            else:
                lines.append(f'  <link name={quoteattr(child)}/>')
            lo, hi = np.radians(dof.lower_deg), np.radians(dof.upper_deg)
            lines += [f'  <joint name={quoteattr(dof.name)} type="revolute">',
                      f'    <parent link={quoteattr(parent)}/>',
                      f'    <child link={quoteattr(child)}/>',
                      f'    <origin xyz="{_v(origin)}" rpy="0 0 0"/>',
                      f'    <axis xyz="{_v(dof.axis)}"/>',
                      f'    <limit lower="{lo:.6g}" upper="{hi:.6g}" effort="300" velocity="10"/>',
                      '  </joint>']
            parent, origin = child, (0.0, 0.0, 0.0)
    lines.append('</robot>')
    return '\n'.join(lines) + '\n'


def human_urdf(height_m: float = 1.8, mass_kg: float = 81.4) -> str:
    """URDF text of the default (or a scaled) teacher."""
    return body_to_urdf(build_body(height_m, mass_kg))
