"""Fig. 4: the 49-DOF skeleton, its capsule collision model and the markers, in the rest posture.

    .venv/bin/python bench/figure4.py [--out docs/figures/figure4.png]
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin

from ts_human_model.kinematics import CapsuleModel, PointSet
from ts_human_model.markers import load_marker_map
from ts_human_model.model import HumanModel


def _capsule_outline(p0: np.ndarray, p1: np.ndarray, r: float, axes: tuple[int, int]
                     ) -> np.ndarray:
    """2-D outline (projected on ``axes``) of a capsule: two half circles joined by lines."""
    a, b = p0[list(axes)], p1[list(axes)]
    d = b - a
    length = np.linalg.norm(d)
    u = d / length if length > 1e-9 else np.array([0.0, 1.0])
    n = np.array([-u[1], u[0]])
    ang = np.linspace(0, np.pi, 20)
    cap_b = b + r * (np.outer(np.cos(ang), n) + np.outer(np.sin(ang), u))
    cap_a = a + r * (np.outer(np.cos(ang + np.pi), n) - np.outer(np.sin(ang), u))
    return np.vstack([cap_b, cap_a, cap_b[:1]])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--out', default='docs/figures/figure4.png')
    args = parser.parse_args()
    model = HumanModel()
    data = model.model.createData()
    q = model.configuration(position=(0.0, 0.0, model.body.pelvis_height_m))
    pin.forwardKinematics(model.model, data, q)
    caps = CapsuleModel(model)
    ends = caps.ends.positions(data)
    mm = load_marker_map()
    markers = PointSet(model, [m.segment for m in mm.markers],
                       mm.scaled_offsets(model.height_m)).positions(data)
    joints = {n: data.oMi[j].translation.copy() for n, j in model.segment_joint.items()}
    fig, axes = plt.subplots(1, 2, figsize=(9, 8))
    for ax, view, title in ((axes[0], (1, 2), 'front (y-z)'), (axes[1], (0, 2), 'side (x-z)')):
        for k in range(caps.n):
            outline = _capsule_outline(ends[k], ends[caps.n + k], caps.radii[k], view)
            ax.fill(outline[:, 0], outline[:, 1], color='0.85', ec='0.6', lw=0.8, zorder=1)
        for group in model.body.joints:
            a, b = joints[group.parent], joints[group.child]
            ax.plot([a[view[0]], b[view[0]]], [a[view[1]], b[view[1]]], 'k-', lw=1.5, zorder=2)
            ax.plot(b[view[0]], b[view[1]], 'ko', ms=3, zorder=3)
        ax.plot(markers[:, view[0]], markers[:, view[1]], 'o', color='red', ms=4, zorder=4,
                label='Plug-in-Gait upper-body markers')
        ax.set_aspect('equal')
        ax.set_title(title)
        ax.set_xlabel('y [m]' if view[0] == 1 else 'x [m]')
        ax.set_ylabel('z [m]')
    axes[0].invert_xaxis()  # seen from the front: the teacher's left on the right
    axes[1].legend(loc='lower right', fontsize=8)
    fig.suptitle(f'Human model (1.8 m, 81.4 kg, de Leva 1996) in its rest posture: '
                 f'{len(model.joint_names)} DOFs in {len(model.body.joints)} joints, '
                 f'{caps.n} capsules, {len(mm.markers)} markers',
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
