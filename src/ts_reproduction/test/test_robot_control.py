"""Robot model loading, resolved-rate control and attractor dynamics (no DDS)."""

import os

import numpy as np
import pytest

from ts_reproduction.attractor import _simulate, make_attractor_dynamics
from ts_reproduction.control import solve_ik, track
from ts_reproduction.errors import RobotModelError
from ts_reproduction.robot import RobotConfig, example_robot_data_dir, load_robot


@pytest.fixture(scope='module')
def robot():
    return load_robot()


def test_talos_loads_with_limits(robot) -> None:
    assert robot.name == 'talos'
    assert robot.n_active == 16
    assert np.all(robot.upper > robot.lower)
    assert robot.hand_names == ['left', 'right']
    q = robot.home_active()
    assert np.all(q >= robot.lower) and np.all(q <= robot.upper)
    y, J = robot.kinematics(q)
    assert y.shape == (2, 3) and J.shape == (2, 3, 16)
    assert y[0, 1] > 0 > y[1, 1]  # left hand on +y (REP 103)


def test_jacobian_matches_finite_differences(robot) -> None:
    q = robot.home_active() + 0.05
    _y, J = robot.kinematics(q)
    eps = 1e-6
    for i in (0, 3, 9):
        dq = np.zeros_like(q)
        dq[i] = eps
        yp, _ = robot.kinematics(q + dq, jacobians=False)
        ym, _ = robot.kinematics(q - dq, jacobians=False)
        assert np.allclose((yp - ym) / (2 * eps), J[:, :, i], atol=1e-6)


def test_missing_urdf_is_reported() -> None:
    with pytest.raises(RobotModelError, match='does not exist'):
        load_robot(RobotConfig(urdf='/nonexistent/robot.urdf'))


def test_broken_urdf_is_reported(tmp_path) -> None:
    bad = tmp_path / 'bad.urdf'
    bad.write_text('<robot name="x"><link name="a"></robot')
    with pytest.raises(RobotModelError, match='does not load'):
        load_robot(RobotConfig(urdf=str(bad)))


def test_urdf_without_the_joints_is_reported() -> None:
    icub = os.path.join(example_robot_data_dir(), 'icub_description/robots/icub.urdf')
    with pytest.raises(RobotModelError, match='has no joints'):
        load_robot(RobotConfig(urdf=icub))


def test_swap_in_another_humanoid() -> None:
    icub = os.path.join(example_robot_data_dir(), 'icub_description/robots/icub.urdf')
    arms = tuple(f'{s}_{j}' for s in ('l', 'r') for j in (
        'shoulder_pitch', 'shoulder_roll', 'shoulder_yaw', 'elbow', 'wrist_prosup',
        'wrist_pitch', 'wrist_yaw'))
    cfg = RobotConfig(urdf=icub, hands=(('left', 'l_hand'), ('right', 'r_hand')),
                      hand_arm_prefix=(('left', 'l_'), ('right', 'r_')),
                      active_joints=('torso_pitch', 'torso_roll', 'torso_yaw', *arms),
                      home=(('l_elbow', 1.0), ('r_elbow', 1.0)),
                      capsules=(('l_upper_arm', 'l_forearm', 0.03),))
    r = load_robot(cfg)
    assert r.n_active == 17
    _q, res = solve_ik(r, r.home_active(), r.kinematics(r.home_active())[0][:1] + 0.03, [0])
    assert res < 1e-3


def test_track_reachable_path(robot) -> None:
    q0 = robot.home_active()
    y0, _ = robot.kinematics(q0)
    s = np.linspace(0, 1, 100)[:, None, None]
    path = y0[None] + s * np.array([[0.1, 0.05, 0.1], [0.1, -0.05, 0.05]])[None]
    ro = track(robot, q0, path, [0, 1], 0.02)
    assert np.max(np.linalg.norm(ro.y[-1] - path[-1], axis=-1)) < 1e-3
    assert np.all(ro.q >= robot.lower) and np.all(ro.q <= robot.upper)


def test_unreachable_target_stays_within_limits(robot) -> None:
    q, residual = solve_ik(robot, robot.home_active(), np.array([[3.0, 1.0, 0.5]]), [0])
    assert residual > 1.5
    assert np.all(q >= robot.lower) and np.all(q <= robot.upper)
    at_limit = np.isclose(q, robot.lower + 1e-3) | np.isclose(q, robot.upper - 1e-3)
    assert at_limit.any()


def test_attractor_dynamics_are_linear() -> None:
    dyn = make_attractor_dynamics(120, 0.02, 8)
    rng = np.random.default_rng(0)
    A = rng.normal(size=(8, 3))
    x0 = rng.normal(size=3)
    X = dyn.path(x0, A)
    # the same signal simulated directly, per dimension
    t = np.arange(120) * 0.02
    sig = np.stack([np.interp(t, dyn.tau, A[:, d], left=A[0, d]) for d in range(3)], axis=1)
    for d in range(3):
        direct = _simulate(sig[:, d:d + 1], x0[d], 0.02, dyn.omega)[:, 0]
        assert np.allclose(X[:, d], direct, atol=1e-10)
    # a constant attractor at x0 keeps the path at rest
    assert np.allclose(dyn.path(x0, np.tile(x0, (8, 1))), x0, atol=1e-12)


def test_robot_config_from_parameter_strings() -> None:
    from ts_reproduction.robot import robot_config

    icub = os.path.join(example_robot_data_dir(), 'icub_description/robots/icub.urdf')
    joints = [f'{s}_{j}' for s in ('l', 'r') for j in ('shoulder_pitch', 'shoulder_roll',
                                                       'shoulder_yaw', 'elbow')]
    r = load_robot(robot_config(icub, joints, ['left=l_hand', 'right=r_hand']))
    assert r.hand_names == ['left', 'right'] and r.n_active == 8
    with pytest.raises(RobotModelError, match='name=frame'):
        robot_config(icub, joints, ['l_hand'])
