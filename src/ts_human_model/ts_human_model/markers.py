"""Marker maps: recorded marker label -> point on a body segment, loaded from YAML.

A map file holds ``name``, ``reference_height_m`` and ``markers``: ``LABEL: {segment, offset,
weight (default 1), relative_to (optional label)}``. A marker with ``relative_to`` is a relative
task (its position minus the reference marker's), as the paper maps hands relative to shoulders.
Recorded labels match a map label exactly or after removing a ``Subject:`` prefix.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import yaml
from numpy.typing import NDArray

from .errors import MarkerMapError

DEFAULT_MAP = 'plug_in_gait_upper_body'
BUNDLED_MAPS = ('plug_in_gait_upper_body', 'paper_relative', 'pyomeca_right_arm')


@dataclass(frozen=True)
class MarkerDef:
    """One map entry: label, segment, offset in the segment frame (m), weight, reference label."""

    label: str
    segment: str
    offset: tuple[float, float, float]
    weight: float = 1.0
    relative_to: str | None = None


@dataclass(frozen=True)
class MarkerMap:
    """A whole marker set; offsets are for ``reference_height_m``."""

    name: str
    reference_height_m: float
    markers: tuple[MarkerDef, ...]

    @property
    def labels(self) -> list[str]:
        return [m.label for m in self.markers]

    def scaled_offsets(self, height_m: float) -> NDArray[np.float64]:
        """(M, 3) offsets scaled to a model of stature ``height_m``."""
        return np.array([m.offset for m in self.markers]) * (height_m / self.reference_height_m)

    def resolve(self, recorded: list[str]) -> list[int | None]:
        """For each map marker, the index of the matching recorded label (None if absent).

        Raises MarkerMapError naming the expected labels when no recorded label matches.
        """
        by_label: dict[str, int] = {}
        for i, label in enumerate(recorded):
            by_label.setdefault(label, i)
            by_label.setdefault(strip_prefix(label), i)
        found = [by_label.get(m.label, by_label.get(strip_prefix(m.label))) for m in self.markers]
        if all(f is None for f in found):
            raise MarkerMapError(
                f'none of the recorded marker labels {sorted(set(recorded))[:12]} is in marker map '
                f'{self.name!r}; expected (with or without a "Subject:" prefix): '
                f'{", ".join(self.labels)}')
        return found


def strip_prefix(label: str) -> str:
    """'Derrick:LSHO' -> 'LSHO' (the subject prefix Vicon Nexus writes)."""
    return label.rsplit(':', 1)[-1]


def _entry(label: str, spec: object, segments: set[str] | None) -> MarkerDef:
    if not isinstance(spec, dict) or 'segment' not in spec or 'offset' not in spec:
        raise MarkerMapError(f'marker {label!r}: expected a mapping with "segment" and "offset", '
                             f'got {spec!r}')
    offset = spec['offset']
    if not (isinstance(offset, list) and len(offset) == 3
            and all(isinstance(v, int | float) for v in offset)):
        raise MarkerMapError(f'marker {label!r}: offset must be a list of 3 numbers (m), got '
                             f'{offset!r}')
    segment = str(spec['segment'])
    if segments is not None and segment not in segments:
        raise MarkerMapError(f'marker {label!r}: unknown segment {segment!r}; segments are '
                             f'{", ".join(sorted(segments))}')
    weight = float(spec.get('weight', 1.0))
    if not weight > 0:
        raise MarkerMapError(f'marker {label!r}: weight must be > 0, got {weight!r}')
    rel = spec.get('relative_to')
    return MarkerDef(str(label), segment, tuple(float(v) for v in offset), weight,
                     None if rel is None else str(rel))


def parse_marker_map(text: str, segments: set[str] | None = None,
                     source: str = '<text>') -> MarkerMap:
    """Parse a marker map from YAML text, checking segment names when ``segments`` is given."""
    try:
        doc = yaml.safe_load(text)
    except yaml.YAMLError as err:
        raise MarkerMapError(f'{source}: not valid YAML ({err})') from err
    if not isinstance(doc, dict) or not isinstance(doc.get('markers'), dict) or not doc['markers']:
        raise MarkerMapError(f'{source}: expected a mapping with a non-empty "markers" mapping')
    markers = tuple(_entry(k, v, segments) for k, v in doc['markers'].items())
    labels = {m.label for m in markers}
    for m in markers:
        if m.relative_to is not None and m.relative_to not in labels:
            raise MarkerMapError(f'{source}: marker {m.label!r} is relative to {m.relative_to!r}, '
                                 'which is not in the map')
    height = float(doc.get('reference_height_m', 1.8))
    return MarkerMap(str(doc.get('name', Path(source).stem)), height, markers)


def load_marker_map(name_or_path: str = DEFAULT_MAP,
                    segments: set[str] | None = None) -> MarkerMap:
    """A bundled map by name (``plug_in_gait_upper_body``, ``paper_relative``) or a YAML file."""
    if name_or_path in BUNDLED_MAPS:
        text = resources.files('ts_human_model').joinpath(
            f'marker_maps/{name_or_path}.yaml').read_text()
        return parse_marker_map(text, segments, name_or_path)
    path = Path(name_or_path)
    if not path.is_file():
        raise MarkerMapError(f'marker map {name_or_path!r} is neither a file nor one of the '
                             f'bundled maps {", ".join(BUNDLED_MAPS)}')
    return parse_marker_map(path.read_text(), segments, str(path))
