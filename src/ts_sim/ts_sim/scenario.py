"""Scenario files of the scripted teacher (YAML, ``src/ts_sim/scenarios/<name>.yaml``).

A scenario names the objects on the table (shape, size, colour, placement region), which objects
may be the moving one, the shaking phase that marks it as salient, and the motion as keyframes.
Each keyframe gives the moving object's centre at a phase ``t`` in [0, 1] of the motion,
expressed in one of these frames:

- ``start``: relative to the moving object's own start position (eq. A.3's reference);
- ``world``: absolute (eq. A.1);
- ``other``: relative to the other candidate of ``moving`` (the leapfrog partner; eq. A.5);
- an object name: relative to that (static) object, e.g. the basket (eq. A.4).

``expected_task_spaces`` names the correct answer by Table I kind and objects or roles.
See ``docs/sim.md`` for the full format.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ts_sim.errors import ScenarioError
from ts_sim.shapes import bottom_below_reference

SCENARIO_DIR = Path(__file__).resolve().parents[1] / 'scenarios'
SHAPES = ('box', 'cylinder', 'basket', 'bottle')
ROLE_FRAMES = ('start', 'world', 'other')
KINDS = ('A.1', 'A.2', 'A.3', 'A.4', 'A.5')


@dataclass(frozen=True)
class ObjectSpec:
    """One object: shape, extent (m) and where it may stand on the table."""

    name: str
    shape: str
    size: tuple[float, float, float]
    color: str
    region: tuple[tuple[float, float], tuple[float, float]]
    yaw_range_deg: tuple[float, float] = (0.0, 0.0)

    @property
    def height(self) -> float:
        return self.size[2]


@dataclass(frozen=True)
class Keyframe:
    """Moving object's centre at phase ``t`` in ``frame``; ``tilt_deg`` tilts its axis."""

    t: float
    frame: str
    position: tuple[float, float, float]
    tilt_deg: float = 0.0
    jitter_m: float = 0.0


@dataclass(frozen=True)
class ShakeSpec:
    """The shaking phase at the start of a demonstration that marks the salient object."""

    duration_s: float = 1.0
    amplitude_m: float = 0.03
    frequency_hz: float = 2.5
    wobble_deg: float = 12.0


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario file."""

    name: str
    description: str
    objects: dict[str, ObjectSpec]
    moving: tuple[str, ...]
    keyframes: tuple[Keyframe, ...]
    expected_task_spaces: tuple[dict[str, Any], ...]
    equivalent_task_spaces: tuple[dict[str, Any], ...] = ()
    n_demonstrations: int = 4
    duration_s: float = 3.0
    duration_jitter: float = 0.15
    warp_strength: float = 0.25
    shake: ShakeSpec = field(default_factory=ShakeSpec)
    tilt_axis: tuple[float, float, float] = (1.0, 0.0, 0.0)
    table_height: float = 0.75
    min_separation_m: float = 0.12
    pause_s: float = 0.6
    rate_hz: float = 15.0
    source: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)
    path: Path | None = None

    def rest_height(self, name: str) -> float:
        """World z of the reference point of ``name`` standing on the table."""
        spec = self.objects[name]
        return self.table_height + bottom_below_reference(spec.shape, spec.height)

    def other(self, moving: str) -> str:
        """The ``other`` role: the candidate of ``moving`` that does not move."""
        others = [m for m in self.moving if m != moving]
        if len(others) != 1:
            raise ScenarioError(
                f"scenario {self.name!r}: frame 'other' needs exactly two moving candidates, "
                f'got {list(self.moving)}'
            )
        return others[0]

    def to_yaml(self) -> str:
        """The scenario file as it was read (copied into ``bags/<name>/scenario.yaml``)."""
        return yaml.safe_dump(self.source, sort_keys=False)


def scenario_names() -> list[str]:
    """Names of the bundled scenarios."""
    return sorted(p.stem for p in SCENARIO_DIR.glob('*.yaml'))


def load_scenario(path_or_name: str | Path) -> Scenario:
    """Read a scenario by bundled name (``leapfrog``) or by path; ScenarioError on bad input."""
    path = Path(path_or_name)
    if not path.suffix and not path.exists():
        path = SCENARIO_DIR / f'{path_or_name}.yaml'
    if not path.is_file():
        raise ScenarioError(
            f'scenario {str(path_or_name)!r} not found (bundled: {", ".join(scenario_names())})'
        )
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise ScenarioError(f'scenario file {path} is not readable YAML: {err}') from err
    scenario = parse_scenario(data, where=str(path))
    return Scenario(**{**scenario.__dict__, 'path': path})


def _floats(value: Any, n: int, what: str) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError) as err:
        raise ScenarioError(f'{what} must be {n} numbers, got {value!r}') from err
    if len(out) != n or not all(math.isfinite(v) for v in out):
        raise ScenarioError(f'{what} must be {n} finite numbers, got {value!r}')
    return out


def _number(data: dict[str, Any], key: str, default: float, what: str, low: float = 0.0) -> float:
    value = data.get(key, default)
    try:
        number = float(value)
    except (TypeError, ValueError) as err:
        raise ScenarioError(f'{what}.{key} must be a number, got {value!r}') from err
    if not math.isfinite(number) or number < low:
        raise ScenarioError(f'{what}.{key} must be a finite number >= {low}, got {value!r}')
    return number


def parse_scenario(data: Any, where: str = '<scenario>') -> Scenario:
    """Validate a scenario mapping (as loaded from YAML) and build a :class:`Scenario`."""
    if not isinstance(data, dict):
        raise ScenarioError(f'{where}: a scenario must be a YAML mapping')
    name = str(data.get('name', '')).strip()
    if not name:
        raise ScenarioError(f'{where}: missing name')
    raw_objects = data.get('objects')
    if not isinstance(raw_objects, dict) or not raw_objects:
        raise ScenarioError(f'{where}: objects must be a non-empty mapping name -> spec')
    objects: dict[str, ObjectSpec] = {}
    for obj_name, spec in raw_objects.items():
        what = f'{where}: objects.{obj_name}'
        if not isinstance(spec, dict):
            raise ScenarioError(f'{what} must be a mapping')
        shape = spec.get('shape', 'box')
        if shape not in SHAPES:
            raise ScenarioError(f'{what}.shape {shape!r} is not one of {", ".join(SHAPES)}')
        size = _floats(spec.get('size', (0.06, 0.06, 0.08)), 3, f'{what}.size')
        if min(size) <= 0.0:
            raise ScenarioError(f'{what}.size must be positive, got {list(size)}')
        region = spec.get('region')
        if not isinstance(region, dict):
            raise ScenarioError(f'{what}.region must be a mapping with x and y ranges')
        rx = _floats(region.get('x'), 2, f'{what}.region.x')
        ry = _floats(region.get('y'), 2, f'{what}.region.y')
        if rx[0] > rx[1] or ry[0] > ry[1]:
            raise ScenarioError(f'{what}.region ranges must be [low, high]')
        yaw = _floats(spec.get('yaw_deg', (0.0, 0.0)), 2, f'{what}.yaw_deg')
        objects[str(obj_name)] = ObjectSpec(
            name=str(obj_name),
            shape=shape,
            size=(size[0], size[1], size[2]),
            color=str(spec.get('color', obj_name)),
            region=((rx[0], rx[1]), (ry[0], ry[1])),
            yaw_range_deg=(yaw[0], yaw[1]),
        )
    moving = data.get('moving')
    if isinstance(moving, str):
        moving = [moving]
    if not isinstance(moving, list) or not moving or any(m not in objects for m in moving):
        raise ScenarioError(
            f'{where}: moving must list objects of the scenario, got {moving!r} '
            f'(objects: {", ".join(objects)})'
        )
    raw_keyframes = data.get('keyframes')
    if not isinstance(raw_keyframes, list) or len(raw_keyframes) < 2:
        raise ScenarioError(f'{where}: keyframes must be a list of at least 2 entries')
    keyframes = []
    for i, kf in enumerate(raw_keyframes):
        what = f'{where}: keyframes[{i}]'
        if not isinstance(kf, dict):
            raise ScenarioError(f'{what} must be a mapping')
        frame = str(kf.get('frame', 'start'))
        if frame not in ROLE_FRAMES and frame not in objects:
            raise ScenarioError(
                f'{what}.frame {frame!r} is not start, world, other or an object name'
            )
        if frame in moving and len(moving) == 1:
            raise ScenarioError(f'{what}.frame {frame!r} is the moving object itself')
        t = _number(kf, 't', -1.0, what, low=-math.inf)
        if not 0.0 <= t <= 1.0:
            raise ScenarioError(f'{what}.t must be in [0, 1], got {kf.get("t")!r}')
        position = _floats(kf.get('position', (0.0, 0.0, 0.0)), 3, f'{what}.position')
        tilt = _number(kf, 'tilt_deg', 0.0, what, low=-180.0)
        jitter = _number(kf, 'jitter_m', 0.0, what)
        keyframes.append(
            Keyframe(t, frame, (position[0], position[1], position[2]), tilt, jitter)
        )
    ts = [k.t for k in keyframes]
    if ts[0] != 0.0 or ts[-1] != 1.0 or any(b <= a for a, b in itertools.pairwise(ts)):
        raise ScenarioError(f'{where}: keyframe phases must rise strictly from 0 to 1, got {ts}')
    expected = data.get('expected_task_spaces')
    if not isinstance(expected, list) or not expected:
        raise ScenarioError(f'{where}: expected_task_spaces must be a non-empty list')
    expected_list = [_task_space(e, objects, f'{where}: expected_task_spaces') for e in expected]
    equivalent = [
        _task_space(e, objects, f'{where}: equivalent_task_spaces')
        for e in data.get('equivalent_task_spaces', []) or []
    ]
    shake_data = data.get('shake', {}) or {}
    if not isinstance(shake_data, dict):
        raise ScenarioError(f'{where}: shake must be a mapping')
    shake = ShakeSpec(
        duration_s=_number(shake_data, 'duration_s', 1.0, f'{where}: shake'),
        amplitude_m=_number(shake_data, 'amplitude_m', 0.03, f'{where}: shake'),
        frequency_hz=_number(shake_data, 'frequency_hz', 2.5, f'{where}: shake'),
        wobble_deg=_number(shake_data, 'wobble_deg', 12.0, f'{where}: shake'),
    )
    axis = np.array(_floats(data.get('tilt_axis', (1.0, 0.0, 0.0)), 3, f'{where}: tilt_axis'))
    if np.linalg.norm(axis) == 0.0:
        raise ScenarioError(f'{where}: tilt_axis must not be zero')
    axis = axis / np.linalg.norm(axis)
    n_demos = int(_number(data, 'n_demonstrations', 4, where, low=1))
    rate = _number(data, 'rate_hz', 15.0, where, low=1.0)
    duration = _number(data, 'duration_s', 3.0, where, low=0.2)
    warp = _number(data, 'warp_strength', 0.25, where)
    if warp >= 0.33:
        raise ScenarioError(f'{where}: warp_strength must be < 0.33 to keep warps monotonic')
    return Scenario(
        name=name,
        description=str(data.get('description', '')).strip(),
        objects=objects,
        moving=tuple(str(m) for m in moving),
        keyframes=tuple(keyframes),
        expected_task_spaces=tuple(expected_list),
        equivalent_task_spaces=tuple(equivalent),
        n_demonstrations=n_demos,
        duration_s=duration,
        duration_jitter=_number(data, 'duration_jitter', 0.15, where),
        warp_strength=warp,
        shake=shake,
        tilt_axis=(float(axis[0]), float(axis[1]), float(axis[2])),
        table_height=_number(data, 'table_height', 0.75, where),
        min_separation_m=_number(data, 'min_separation_m', 0.12, where),
        pause_s=_number(data, 'pause_s', 0.6, where),
        rate_hz=rate,
        source=data,
    )


def _task_space(entry: Any, objects: dict[str, ObjectSpec], what: str) -> dict[str, Any]:
    if not isinstance(entry, dict) or entry.get('kind') not in KINDS:
        raise ScenarioError(f'{what}: each entry needs kind in {", ".join(KINDS)}, got {entry!r}')
    names = entry.get('objects', [])
    if not isinstance(names, list) or not names:
        raise ScenarioError(f'{what}: {entry.get("kind")} needs a list of objects or roles')
    for n in names:
        if n not in objects and n not in ('salient', 'other', 'moving'):
            raise ScenarioError(f'{what}: {n!r} is neither an object nor a role')
    return {'kind': entry['kind'], 'objects': [str(n) for n in names]}
