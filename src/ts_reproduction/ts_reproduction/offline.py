"""Offline reproduction: learn from the pool and the selector's result, reproduce in new scenes.

``reproduce_study`` is what ``ts_reproduce`` prints and what the benchmarks call: it learns the
selected task spaces (GMM/BIC/GMR on the DTW-aligned demonstrations, the selector's blending) and,
as the baseline, the absolute positions (A.1) of the held objects, then reproduces both in N
random new placements of the objects and measures the endpoint error with respect to the learned
relation of the selected model.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ts_reproduction.control import ControllerConfig
from ts_reproduction.errors import InputError, NoSelectionError
from ts_reproduction.generalisation import (
    Scene,
    SceneReproduction,
    object_targets,
    random_placements,
    reproduce_in_scene,
)
from ts_reproduction.learning import LearnedMovement, LearningInput, TaskSpaceSpec, learn_movement
from ts_reproduction.optimisation import OptimisationConfig
from ts_reproduction.robot import RobotConfig, RobotModel, load_robot, place_robot

MOVING_THRESHOLD_M = 0.05


def _spec_of(space: Any) -> TaskSpaceSpec:
    return TaskSpaceSpec(name=str(space.name), kind=str(space.kind),
                         objects=tuple(str(o) for o in space.objects),
                         dims=tuple(str(d) for d in space.dims))


def learning_input_from_selection(pool: Any, result: Any) -> LearningInput:
    """Selected task spaces, their aligned demonstrations and blending from the selector."""
    if not result.selected:
        raise NoSelectionError('the selector selected no task space; nothing to reproduce')
    specs = [_spec_of(pool.space(n)) for n in result.selected]
    return LearningInput(times=np.asarray(result.times, dtype=float),
                         aligned=np.asarray(result.aligned, dtype=float),
                         dimension_names=list(result.dimension_names), task_spaces=specs,
                         blending=np.asarray(result.blending, dtype=float))


def _time_normalised(values: NDArray[np.float64], T: int) -> NDArray[np.float64]:
    s_old = np.linspace(0.0, 1.0, values.shape[0])
    s_new = np.linspace(0.0, 1.0, T)
    return np.stack([np.interp(s_new, s_old, values[:, d]) for d in range(values.shape[1])],
                    axis=1)


def baseline_input(pool: Any, result: Any, held_spaces: Sequence[str]) -> LearningInput:
    """Absolute positions (A.1) of the held objects, time-normalised to the common grid."""
    T = np.asarray(result.times).shape[0]
    specs, blocks, names = [], [], []
    for name in held_spaces:
        space = pool.space(name)
        specs.append(_spec_of(space))
        names += list(space.dimension_names)
        blocks.append(np.stack([_time_normalised(tr, T) for tr in pool.trajectories(name)]))
    return LearningInput(times=np.asarray(result.times, dtype=float),
                         aligned=np.concatenate(blocks, axis=2), dimension_names=names,
                         task_spaces=specs, blending=None)


@dataclass
class SelectionView:
    """The parts of the selector's result reproduction needs, rebuilt from its topics."""

    selected: list[str]
    dimension_names: list[str]
    times: NDArray[np.float64]
    aligned: NDArray[np.float64]
    blending: NDArray[np.float64]
    reference: int


def selection_from_topics(pool: Any, selected: Sequence[str], blending_names: Sequence[str],
                          blending: NDArray[np.float64]) -> SelectionView:
    """DTW-align the pool demonstrations on the selected spaces as the selector does.

    ``blending`` (T_b, D) with its dimension names from ``/task_space_selector/blending``; it is
    resampled over normalised time if its length differs from the reference demonstration.
    """
    from ts_selector.selection import align_to_reference

    if not selected:
        raise NoSelectionError('the selection is empty; nothing to reproduce')
    try:
        cols = [np.arange(pool.columns(n).start, pool.columns(n).stop) for n in selected]
    except Exception as err:
        raise InputError(f'selected task space not in the pool: {err}') from None
    idx = np.concatenate(cols)
    names = [pool.dimension_names[i] for i in idx]
    missing = [n for n in names if n not in blending_names]
    if missing:
        raise InputError(f'blending lacks the selected dimensions {missing[:3]}')
    series = [d.values[:, idx] for d in pool.demonstrations]
    ref, aligned = align_to_reference(series, series)
    B = np.asarray(blending, dtype=float)[:, [list(blending_names).index(n) for n in names]]
    T = aligned.shape[1]
    if B.shape[0] != T:
        B = _time_normalised(B, T)
    times = pool.demonstrations[ref].times.copy()
    return SelectionView(list(selected), names, times, aligned, B,
                         int(pool.demonstrations[ref].index))


@dataclass
class DemonstrationScene:
    """Reference scene (start positions of every object in the reference demonstration)."""

    scene: Scene
    moving: set[str]


def reference_scene(pool: Any, result: Any) -> DemonstrationScene:
    """Object start positions of the selector's reference demonstration; moving objects."""
    idx = [d.index for d in pool.demonstrations].index(result.reference)
    demo = pool.demonstrations[idx]
    positions, moving = {}, set()
    for o in pool.objects:
        name = f'A.1[{o}]'
        cols = pool.columns(name)
        positions[o] = np.asarray(demo.values[0, cols], dtype=float)
        for tr in pool.trajectories(name):
            if np.max(np.linalg.norm(tr - tr[0], axis=1)) > MOVING_THRESHOLD_M:
                moving.add(o)
    return DemonstrationScene(Scene(positions, demo.salient), moving)


def held_absolute_spaces(pool: Any, movement: LearnedMovement, scene: Scene,
                         moving: set[str]) -> list[str]:
    """A.1 spaces for the baseline: A.1[salient] if the model uses roles, else A.1[object]."""
    names = {s.name for s in pool.task_spaces}
    uses_roles = any('salient' in s.objects for s in movement.task_spaces)
    out = []
    for held in sorted(object_targets(movement, scene, moving)):
        if uses_roles and held == scene.salient and 'A.1[salient]' in names:
            out.append('A.1[salient]')
        else:
            out.append(f'A.1[{held}]')
    return out


def summary(values: Sequence[float]) -> dict[str, float]:
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return {'median': float('nan'), 'p95': float('nan'), 'max': float('nan')}
    return {'median': float(np.median(v)), 'p95': float(np.percentile(v, 95)),
            'max': float(np.max(v))}


@dataclass
class StudyResult:
    """Everything ``ts_reproduce`` reports."""

    selected: list[str]
    baseline_spaces: list[str]
    robot: str
    urdf: str
    n_components: int
    baseline_n_components: int
    endpoint_errors: list[float]
    baseline_endpoint_errors: list[float]
    joint_limit_violations: int
    grasp_residuals: list[float]
    optimisation_seconds: list[float]
    learn_seconds: float
    movement: LearnedMovement = field(repr=False)
    reproductions: list[SceneReproduction] = field(repr=False, default_factory=list)

    def to_json(self) -> dict[str, Any]:
        return {
            'selected': list(self.selected),
            'baseline_task_spaces': list(self.baseline_spaces),
            'robot': self.robot,
            'urdf': self.urdf,
            'placements': len(self.endpoint_errors),
            'n_components': self.n_components,
            'baseline_n_components': self.baseline_n_components,
            'endpoint_error_m': summary(self.endpoint_errors),
            'baseline_endpoint_error_m': summary(self.baseline_endpoint_errors),
            'joint_limit_violations': int(self.joint_limit_violations),
            'grasp_residual_m': summary(self.grasp_residuals),
            'optimisation_s': summary(self.optimisation_seconds),
            'learn_s': float(self.learn_seconds),
        }


def prepare_robot(config: RobotConfig | None, scene: Scene, auto_place: bool = True
                  ) -> RobotModel:
    """Load the robot and, unless its base is given, stand it in front of the scene.

    Automatic placement: the midpoint of the hands' home positions goes 0.1 m above the centroid
    of the objects, so that the scene lies in the middle of the two-arm workspace.
    """
    robot = load_robot(config)
    if auto_place:
        centre = (np.mean(np.stack(list(scene.positions.values())), axis=0)
                  + np.array([0.0, 0.0, 0.1]))
        robot.base_translation = np.zeros(3)
        pos, _ = robot.kinematics(robot.home_active(), jacobians=False)
        robot.base_translation = centre - pos.mean(axis=0)
    return robot


def reproduce_study(pool: Any, result: Any, n_placements: int = 50, seed: int = 0,
                    robot_config: RobotConfig | None = None, auto_place: bool = True,
                    radius: float = 0.1, config: OptimisationConfig | None = None,
                    controller: ControllerConfig | None = None,
                    progress: Callable[[str], None] | None = None) -> StudyResult:
    """Learn the selected and the baseline model and reproduce both in random new scenes."""
    started = time.perf_counter()
    inp = learning_input_from_selection(pool, result)
    movement = learn_movement(inp, seed=seed)
    ref = reference_scene(pool, result)
    base_names = held_absolute_spaces(pool, movement, ref.scene, ref.moving)
    baseline = learn_movement(baseline_input(pool, result, base_names), seed=seed)
    learn_s = time.perf_counter() - started
    robot = prepare_robot(robot_config, ref.scene, auto_place)
    rng = np.random.default_rng(seed)
    scenes = random_placements(ref.scene, n_placements, rng, radius=radius)
    errors, base_errors, grasp, secs, violations = [], [], [], [], 0
    reps = []
    for i, sc in enumerate(scenes):
        rep = reproduce_in_scene(robot, movement, sc, ref.moving, config, controller)
        base = reproduce_in_scene(robot, baseline, sc, ref.moving, config, controller,
                                  reference=movement)
        errors.append(rep.endpoint_error_m)
        base_errors.append(base.endpoint_error_m)
        grasp.append(rep.grasp_residual_m)
        secs.append(rep.result.seconds)
        violations += rep.joint_limit_violations + base.joint_limit_violations
        reps.append(rep)
        if progress is not None:
            progress(f'placement {i + 1}/{n_placements}: endpoint error '
                     f'{1000 * rep.endpoint_error_m:.1f} mm, baseline '
                     f'{1000 * base.endpoint_error_m:.1f} mm')
    return StudyResult(selected=list(result.selected), baseline_spaces=base_names,
                       robot=robot.name, urdf=robot.urdf_path,
                       n_components=movement.order.n_components,
                       baseline_n_components=baseline.order.n_components,
                       endpoint_errors=errors, baseline_endpoint_errors=base_errors,
                       joint_limit_violations=violations, grasp_residuals=grasp,
                       optimisation_seconds=secs, learn_seconds=learn_s, movement=movement,
                       reproductions=reps)


def reproduce_from_bags(paths: Sequence[str | Path], n_placements: int = 50, seed: int = 0,
                        robot_config: RobotConfig | None = None,
                        progress: Callable[[str], None] | None = None) -> StudyResult:
    """``ts_selector.offline.select_from_bags`` then :func:`reproduce_study`."""
    from ts_selector.errors import SelectorError
    from ts_selector.offline import select_from_bags

    try:
        pool, result = select_from_bags(list(paths), progress=progress)
    except SelectorError as err:
        raise InputError(str(err)) from None
    return reproduce_study(pool, result, n_placements, seed, robot_config, progress=progress)


__all__ = ['place_robot', 'reproduce_from_bags', 'reproduce_study']
