"""Trajectory optimisation: analytic gradient against finite differences, cost decrease."""

import numpy as np
import pytest

from ts_reproduction.attractor import make_attractor_dynamics
from ts_reproduction.errors import InputError
from ts_reproduction.optimisation import HandTask, Obstacle, OptimisationConfig, TrajectoryOptimiser
from ts_reproduction.robot import load_robot


@pytest.fixture(scope='module')
def robot():
    return load_robot()


def _problem(robot, T=60, obstacle=True, limit=False):
    q0 = robot.home_active()
    y0, _ = robot.kinematics(q0)
    s = np.linspace(0, 1, T)[:, None]
    shape = 3 * s ** 2 - 2 * s ** 3
    tasks = []
    goals = [np.array([0.15, 0.05, 0.12]), np.array([0.12, -0.08, 0.05])]
    for h in range(2):
        tasks.append(HandTask(h, y0[h] + shape * goals[h], np.full((T, 3), 0.8)))
    obs = []
    if obstacle:  # a capsule close to the left hand's path
        mid = y0[0] + 0.5 * goals[0] + np.array([0.0, 0.0, -0.07])
        half = np.array([0.0, 0.0, 0.02])
        obs = [Obstacle(mid - half, mid + half, 0.03, 'box')]
    cfg = OptimisationConfig(n_attractors=6, limit_band=0.5 if limit else 0.9)
    dyn = make_attractor_dynamics(T, 0.03, 6)
    return TrajectoryOptimiser(robot, dyn, q0, tasks, obs, cfg)


@pytest.mark.parametrize('limit', [False, True])
def test_analytic_gradient_matches_finite_differences(robot, limit) -> None:
    opt = _problem(robot, limit=limit)
    A = opt.initial_attractors() + 0.02 * np.random.default_rng(1).normal(size=(6, 6))
    terms, g, _ = opt.evaluate(A)
    assert terms.collision > 0
    if limit:
        assert terms.joint_limit > 0
    g_fd = opt.numerical_gradient(A, eps=1e-6)
    cos = float(np.sum(g * g_fd) / np.linalg.norm(g) / np.linalg.norm(g_fd))
    assert cos > 0.99
    assert np.linalg.norm(g - g_fd) / np.linalg.norm(g_fd) < 0.1


def test_similarity_gradient_is_exact_without_robot_limits(robot) -> None:
    opt = _problem(robot, obstacle=False)
    A = opt.initial_attractors() + 0.01
    terms, g, _ = opt.evaluate(A)
    assert terms.collision == 0 and terms.joint_limit == 0
    g_fd = opt.numerical_gradient(A, eps=1e-6)
    assert np.linalg.norm(g - g_fd) / np.linalg.norm(g_fd) < 0.05


def test_optimisation_reduces_cost_and_respects_limits(robot) -> None:
    opt = _problem(robot)
    res = opt.optimise()
    assert res.cost.total <= res.initial_cost.total
    assert np.all(res.rollout.q >= robot.lower) and np.all(res.rollout.q <= robot.upper)
    assert np.max(res.endpoint_residual) < 0.01


def test_bad_task_shapes_rejected(robot) -> None:
    dyn = make_attractor_dynamics(20, 0.05, 4)
    with pytest.raises(InputError, match='must be'):
        TrajectoryOptimiser(robot, dyn, robot.home_active(),
                            [HandTask(0, np.zeros((10, 3)), np.ones((10, 3)))])
    with pytest.raises(InputError, match='no hand task'):
        TrajectoryOptimiser(robot, dyn, robot.home_active(), [])
