import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest

from ts_human_model import anthropometry as anth
from ts_human_model.errors import ModelError
from ts_human_model.kinematics import CapsuleModel
from ts_human_model.model import HumanModel
from ts_human_model.urdf import body_to_urdf


def test_core_modules_do_not_import_rclpy():
    code = ('import sys\nimport ts_human_model.model, ts_human_model.ik, ts_human_model.costs, '
            'ts_human_model.pipeline, ts_human_model.mocap_io, ts_human_model.markers, '
            'ts_human_model.kinetic_criterion\nassert "rclpy" not in sys.modules')
    subprocess.run([sys.executable, '-c', code], check=True)


def test_49_revolute_dofs_and_default_teacher(model):
    assert len(model.joint_names) == 49
    assert model.nq == 7 + 49 and model.nv == 6 + 49
    assert model.total_mass() == pytest.approx(81.4, abs=1e-9)
    assert anth.total_mass_fraction() == pytest.approx(1.0, abs=1e-3)
    # vertex at the stature in the rest posture
    q = model.configuration()
    pin.forwardKinematics(model.model, model.data, q)
    head = model.data.oMi[model.segment_joint['head']].translation
    assert head[2] + 0.7 * model.body.lengths['head'] == pytest.approx(1.8, abs=1e-6)
    assert np.all(model.lower <= model.rest) and np.all(model.rest <= model.upper)


def test_scaling_by_height_and_mass():
    small = HumanModel(1.6, 60.0)
    ref = HumanModel()
    assert small.total_mass() == pytest.approx(60.0)
    assert small.body.lengths['upper_arm'] / ref.body.lengths['upper_arm'] == pytest.approx(
        1.6 / 1.8)
    assert small.segment_mass('l_upper_arm') / ref.segment_mass('l_upper_arm') == pytest.approx(
        60.0 / 81.4)
    with pytest.raises(ModelError, match='height'):
        HumanModel(180.0, 81.4)
    with pytest.raises(ModelError, match='mass'):
        HumanModel(1.8, -3.0)


def test_rest_posture_is_free_of_self_collision(model):
    caps = CapsuleModel(model)
    data = model.model.createData()
    pin.forwardKinematics(model.model, data, model.configuration())
    d, _, _ = caps.distances(data)
    assert d.min() > 0.0
    # the right hand pushed into the belly does collide
    q = model.set_angles(model.configuration(), {'r_shoulder_flexion': 0.3,
                                                 'r_elbow_flexion': 1.9,
                                                 'r_shoulder_rotation': 1.2})
    pin.forwardKinematics(model.model, data, q)
    assert caps.distances(data)[0].min() < 0.0


def test_urdf_export_has_the_same_dynamics(model):
    urdf = pin.buildModelFromXML(body_to_urdf(model.body), pin.JointModelFreeFlyer())
    assert urdf.nv == model.nv
    rng = np.random.default_rng(3)
    q = model.configuration()
    q[7:] = np.clip(model.rest + rng.normal(0, 0.4, 49), model.lower, model.upper)
    q2 = pin.neutral(urdf)
    q2[:7] = q[:7]
    for name, value in zip(model.joint_names, q[7:], strict=True):
        q2[urdf.joints[urdf.getJointId(name)].idx_q] = value
    g = pin.computeGeneralizedGravity(model.model, model.data, q)
    g2 = pin.computeGeneralizedGravity(urdf, urdf.createData(), q2)
    for i, name in enumerate(model.joint_names):
        assert g2[urdf.joints[urdf.getJointId(name)].idx_v] == pytest.approx(g[6 + i], abs=1e-3)


def test_shipped_urdf_is_the_current_export():
    from pathlib import Path

    shipped = Path(__file__).resolve().parents[1] / 'urdf' / 'human49.urdf'
    assert shipped.read_text() == body_to_urdf(HumanModel().body)  # regenerate: human_model_urdf
