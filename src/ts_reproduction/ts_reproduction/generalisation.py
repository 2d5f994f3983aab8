"""Generalisation to new scenes: learned relations turned into hand targets and reproduced.

Targets from Table I: with the robot holding the moving object o in a hand,
  A.1[o]:       x_t = mu_t                           (absolute)
  A.3[o]:       x_t = pos_0(o) + mu_t                 (relative to its start in the new scene)
  A.4[o1,o2]:   x_t = pos(o2) + mu_t  (o1 held)  or  pos(o1) - mu_t  (o2 held)
  A.5[s,o]:     x_t = pos(o) + mu_t   (salient s held)
Orientation spaces (A.2) are learned but not controlled. Several spaces serving the same hand are
blended by their Task Blending Matrix weights (eq. 6: the weighted sum of quadratic forms equals
one quadratic form around the weight-averaged target).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ts_reproduction.attractor import make_attractor_dynamics
from ts_reproduction.control import ControllerConfig, solve_ik
from ts_reproduction.errors import InputError, NoSelectionError
from ts_reproduction.learning import POSITION_KINDS, LearnedMovement, TaskSpaceSpec
from ts_reproduction.optimisation import (
    HandTask,
    Obstacle,
    OptimisationConfig,
    OptimisationResult,
    TrajectoryOptimiser,
)
from ts_reproduction.robot import RobotModel


@dataclass
class Scene:
    """Object positions (world, m) at the start of the reproduction, and the salient object."""

    positions: dict[str, NDArray[np.float64]]
    salient: str | None = None
    object_height: dict[str, float] = field(default_factory=dict)
    object_radius: dict[str, float] = field(default_factory=dict)

    def resolve(self, obj: str) -> str:
        if obj == 'salient':
            if self.salient is None:
                raise InputError('the task space needs the salient object but the scene has none')
            return self.salient
        if obj == 'other':
            rest = [o for o in self.positions if o != self.salient]
            if len(rest) != 1:
                raise InputError(f'role "other" needs exactly two objects, scene has '
                                 f'{sorted(self.positions)}')
            return rest[0]
        return obj

    def position(self, obj: str) -> NDArray[np.float64]:
        name = self.resolve(obj)
        if name not in self.positions:
            raise InputError(f'object {name!r} of the task space is not in the scene '
                             f'({sorted(self.positions)})')
        return np.asarray(self.positions[name], dtype=float)


@dataclass
class ObjectTarget:
    """Target path (T, 3) and weight (T, 3) of one held object, with the objects involved."""

    held: str
    target: NDArray[np.float64]
    weight: NDArray[np.float64]
    involved: set[str]


def object_targets(movement: LearnedMovement, scene: Scene,
                   moving: set[str] | None = None) -> dict[str, ObjectTarget]:
    """Hand targets of every held object from the selected position task spaces."""
    T = movement.mean.shape[0]
    acc: dict[str, list[tuple[NDArray, NDArray, set[str]]]] = {}
    for space in movement.task_spaces:
        if space.kind not in POSITION_KINDS or len(space.dims) != 3:
            continue
        cols = movement.columns(space)
        mu = movement.mean[:, cols]
        w = np.clip(movement.blending[:, cols], 0.0, None)
        objs = [scene.resolve(o) for o in space.objects]
        if space.kind == 'A.1':
            held, target = objs[0], mu
        elif space.kind == 'A.3':
            held, target = objs[0], scene.position(objs[0]) + mu
        elif space.kind == 'A.5' or (moving is None or objs[0] in moving):
            held, target = objs[0], scene.position(objs[1]) + mu
        elif objs[1] in moving:
            held, target = objs[1], scene.position(objs[0]) - mu
        else:
            continue
        acc.setdefault(held, []).append((target, w, set(objs)))
    out: dict[str, ObjectTarget] = {}
    for held, items in acc.items():
        W = np.sum([w for _, w, _ in items], axis=0)
        num = np.sum([w * t for t, w, _ in items], axis=0)
        mean_t = np.mean([t for t, _, _ in items], axis=0)
        target = np.where(W > 1e-12, num / np.maximum(W, 1e-12), mean_t)
        involved = set().union(*[s for _, _, s in items])
        out[held] = ObjectTarget(held, target.reshape(T, 3), W.reshape(T, 3), involved)
    if not out:
        raise NoSelectionError('the selected task spaces contain no position space the robot '
                               f'can reproduce ({[s.name for s in movement.task_spaces]})')
    return out


def assign_hands(robot: RobotModel, scene: Scene, held: list[str]) -> dict[str, int]:
    """Hands for the held objects: by their lateral position seen from the robot."""
    if len(held) > len(robot.hand_names):
        raise InputError(f'{len(held)} objects to hold but the robot has '
                         f'{len(robot.hand_names)} hands')
    lateral = {}
    inv = robot.base_rotation.T
    for o in held:
        lateral[o] = float((inv @ (scene.position(o) - robot.base_translation))[1])
    left = robot.hand_names.index('left') if 'left' in robot.hand_names else 0
    right = robot.hand_names.index('right') if 'right' in robot.hand_names else 1 % len(
        robot.hand_names)
    order = sorted(held, key=lambda o: -lateral[o])
    if len(order) == 1:
        return {order[0]: left if lateral[order[0]] >= 0 else right}
    return {order[0]: left, order[1]: right}


@dataclass
class SceneReproduction:
    """Result of reproducing one scene: the optimisation, targets and the endpoint errors."""

    result: OptimisationResult
    hands: dict[str, int]
    targets: dict[str, ObjectTarget]
    endpoint_error_m: float
    grasp_residual_m: float
    joint_limit_violations: int
    q_start: NDArray[np.float64]
    transfer_steps: int = 0


def obstacles_of(scene: Scene, default_height: float = 0.08, default_radius: float = 0.04
                 ) -> list[Obstacle]:
    out = []
    for name, p in scene.positions.items():
        h = scene.object_height.get(name, default_height)
        r = scene.object_radius.get(name, default_radius)
        p = np.asarray(p, dtype=float)
        half = np.array([0.0, 0.0, h / 2])
        out.append(Obstacle(p - half, p + half, r, name))
    return out


def count_limit_violations(robot: RobotModel, q: NDArray[np.float64]) -> int:
    """Samples of q (T, n) outside the URDF limits."""
    return int(np.sum((q < robot.lower) | (q > robot.upper)))


def reproduce_in_scene(robot: RobotModel, movement: LearnedMovement, scene: Scene,
                       moving: set[str] | None = None,
                       config: OptimisationConfig | None = None,
                       controller: ControllerConfig | None = None,
                       reference: LearnedMovement | None = None, transfer_min_s: float = 1.0,
                       transfer_speed: float = 0.2, transfer_weight: float = 0.3,
                       n_attractors_transfer: int = 3) -> SceneReproduction:
    """Targets in the new scene, grasp posture by IK, optimised reproduction, endpoint error.

    The robot first grasps the held object where it stands in the new scene (IK), then moves it
    to the start of the learned movement along a minimum-jerk transfer (at ``transfer_speed``
    m/s, at least ``transfer_min_s``, weighted ``transfer_weight``), then reproduces.

    ``reference`` is the movement whose relation defines the correct endpoint (defaults to
    ``movement``); for the absolute-position baseline pass the selected model here.
    """
    config = config or OptimisationConfig()
    targets = object_targets(movement, scene, moving)
    ref_targets = object_targets(reference, scene, moving) if reference is not None else targets
    held = sorted(targets)
    hands = assign_hands(robot, scene, held)
    hand_list = [hands[o] for o in held]
    grasp = np.stack([scene.position(o) for o in held])
    q_start, grasp_res = solve_ik(robot, robot.home_active(), grasp, hand_list, controller)
    T = movement.mean.shape[0]
    dt = float(np.median(np.diff(movement.times))) if T > 1 else 0.02
    # transfer phase: from the grasp to the start of the learned movement, minimum jerk
    gap = max(float(np.linalg.norm(targets[o].target[0] - scene.position(o))) for o in held)
    n_pre = int(np.ceil(max(transfer_min_s, gap / transfer_speed) / dt))
    s = np.linspace(0.0, 1.0, n_pre + 1)[:-1, None]
    blend = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    tasks = []
    for o in held:
        start = scene.position(o)
        pre = start + blend * (targets[o].target[0] - start)
        tasks.append(HandTask(hands[o], np.vstack([pre, targets[o].target]),
                              np.vstack([np.full((n_pre, 3), transfer_weight),
                                         targets[o].weight]),
                              frozenset(targets[o].involved)))
    dyn = make_attractor_dynamics(n_pre + T, dt, config.n_attractors + n_attractors_transfer)
    opt = TrajectoryOptimiser(robot, dyn, q_start, tasks, obstacles_of(scene), config, controller)
    res = opt.optimise()
    errors = []
    for i, o in enumerate(held):
        goal = ref_targets[o].target[-1] if o in ref_targets else targets[o].target[-1]
        errors.append(float(np.linalg.norm(res.rollout.y[-1, i] - goal)))
    return SceneReproduction(result=res, hands=hands, targets=targets,
                             endpoint_error_m=max(errors), grasp_residual_m=grasp_res,
                             joint_limit_violations=count_limit_violations(robot, res.rollout.q),
                             q_start=q_start, transfer_steps=n_pre)


def random_placements(scene: Scene, n: int, rng: np.random.Generator, radius: float = 0.1,
                      min_separation: float = 0.1, attempts: int = 1000) -> list[Scene]:
    """``n`` scenes with every object moved by up to ``radius`` (m) on the table plane."""
    if n < 0:
        raise InputError(f'number of placements must be >= 0, got {n}')
    names = sorted(scene.positions)
    out: list[Scene] = []
    for _ in range(n):
        for _attempt in range(attempts):
            pos = {}
            for o in names:
                r = radius * np.sqrt(rng.uniform())
                a = rng.uniform(0, 2 * np.pi)
                shift = np.array([r * np.cos(a), r * np.sin(a), 0.0])
                pos[o] = np.asarray(scene.positions[o], dtype=float) + shift
            P = np.stack([pos[o][:2] for o in names])
            d = np.linalg.norm(P[:, None] - P[None, :], axis=-1) + np.eye(len(names)) * 1e9
            if d.min() >= min_separation:
                break
        out.append(Scene(pos, scene.salient, dict(scene.object_height),
                         dict(scene.object_radius)))
    return out


def ensure_specs(names: list[str]) -> list[TaskSpaceSpec]:
    return [TaskSpaceSpec.parse(n) for n in names]
