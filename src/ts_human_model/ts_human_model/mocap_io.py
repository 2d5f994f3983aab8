"""Reading optical motion capture files: C3D (ezc3d) and Qualisys TSV exports.

Both give a :class:`MocapRecording` in metres, with NaN for missing or occluded samples.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .errors import MocapFileError

UNIT_TO_METRES = {'mm': 1e-3, 'cm': 1e-2, 'dm': 1e-1, 'm': 1.0}


@dataclass
class MocapRecording:
    """Marker trajectories: labels (M,), rate (Hz), positions (F, M, 3) in metres (NaN = missing),
    the unit the file was written in and the file it came from."""

    labels: list[str]
    rate_hz: float
    positions: NDArray[np.float64]
    source_unit: str
    source: str

    @property
    def n_frames(self) -> int:
        return int(self.positions.shape[0])

    @property
    def times(self) -> NDArray[np.float64]:
        """(F,) frame times in seconds from the first frame."""
        return np.arange(self.n_frames) / self.rate_hz


def _unit_scale(unit: str, source: str) -> float:
    key = unit.strip().lower()
    if key not in UNIT_TO_METRES:
        raise MocapFileError(f'{source}: unknown point unit {unit!r}; expected one of '
                             f'{", ".join(UNIT_TO_METRES)}')
    return UNIT_TO_METRES[key]


def read_c3d(path: str | Path) -> MocapRecording:
    """Read every labelled 3-D point of a C3D file; units from POINT:UNITS, output in metres.

    A sample is missing (NaN) when ezc3d marks it invalid (negative residual) or not finite.
    """
    path = Path(path)
    if not path.is_file():
        raise MocapFileError(f'{path}: no such file')
    if path.stat().st_size == 0:
        raise MocapFileError(f'{path}: the file is empty')
    import ezc3d  # local import: only the C3D path needs it

    try:
        c3d = ezc3d.c3d(str(path))
    except (RuntimeError, ValueError, OSError) as err:
        raise MocapFileError(f'{path}: not a readable C3D file ({err})') from err
    point = c3d['parameters'].get('POINT', {})
    labels = list(point.get('LABELS', {}).get('value', []))
    rate_values = point.get('RATE', {}).get('value', [c3d['header']['points']['frame_rate']])
    rate = float(rate_values[0]) if len(rate_values) else 0.0
    units = point.get('UNITS', {}).get('value', ['mm'])
    unit = str(units[0]) if len(units) else 'mm'
    points = np.asarray(c3d['data']['points'], dtype=float)  # (4, M, F)
    if points.ndim != 3 or points.shape[1] == 0 or points.shape[2] == 0:
        raise MocapFileError(f'{path}: the file holds no 3-D marker samples')
    if not rate > 0:
        raise MocapFileError(f'{path}: point rate {rate!r} Hz is not positive')
    if len(labels) < points.shape[1]:
        labels += [f'unlabelled_{i}' for i in range(len(labels), points.shape[1])]
    labels = labels[:points.shape[1]]
    xyz = points[:3].transpose(2, 1, 0) * _unit_scale(unit, str(path))  # (F, M, 3)
    residuals = c3d['data'].get('meta_points', {}).get('residuals')
    if residuals is not None and np.shape(residuals)[1:] == points.shape[1:]:
        invalid = (np.asarray(residuals)[0] < 0).T  # (F, M)
        xyz[invalid] = np.nan
    xyz[~np.isfinite(xyz).all(axis=2)] = np.nan
    return MocapRecording(labels, rate, xyz, unit, str(path))


def read_qualisys_tsv(path: str | Path) -> MocapRecording:
    """Read a Qualisys Track Manager 3-D TSV export (millimetres; 0, 0, 0 = missing)."""
    path = Path(path)
    if not path.is_file():
        raise MocapFileError(f'{path}: no such file')
    lines = path.read_text(errors='replace').splitlines()
    if not lines:
        raise MocapFileError(f'{path}: the file is empty')
    header: dict[str, list[str]] = {}
    start = None
    for i, line in enumerate(lines):
        parts = line.rstrip('\n').split('\t')
        if not parts or not parts[0]:
            continue
        if parts[0] == 'Frame' or _is_number(parts[0]):
            start = i
            break
        header[parts[0].upper()] = parts[1:]
    labels = [s for s in header.get('MARKER_NAMES', []) if s]
    if not labels:
        raise MocapFileError(f'{path}: no MARKER_NAMES header line; is this a Qualisys 3-D TSV?')
    try:
        rate = float(header.get('FREQUENCY', ['nan'])[0])
    except ValueError:
        rate = float('nan')
    if not rate > 0:
        raise MocapFileError(f'{path}: FREQUENCY header missing or not positive')
    if start is None:
        raise MocapFileError(f'{path}: the file holds no data rows')
    skip_cols = 0
    if lines[start].startswith('Frame'):
        skip_cols = sum(1 for c in lines[start].split('\t') if c in ('Frame', 'Time'))
        start += 1
    rows = [ln.split('\t') for ln in lines[start:] if ln.strip()]
    if not rows:
        raise MocapFileError(f'{path}: the file holds no data rows')
    n = 3 * len(labels)
    try:
        data = np.array([[float(v) if v.strip() else np.nan for v in r[skip_cols:skip_cols + n]]
                         for r in rows], dtype=float)
    except ValueError as err:
        raise MocapFileError(f'{path}: a data row is not numeric ({err})') from err
    if data.ndim != 2 or data.shape[1] != n:
        raise MocapFileError(f'{path}: expected {n} coordinates per row for {len(labels)} markers')
    xyz = data.reshape(len(rows), len(labels), 3)
    xyz[(xyz == 0.0).all(axis=2)] = np.nan
    xyz[~np.isfinite(xyz).all(axis=2)] = np.nan
    return MocapRecording(labels, rate, xyz * 1e-3, 'mm', str(path))


def read_recording(path: str | Path) -> MocapRecording:
    """C3D or Qualisys TSV by file extension."""
    suffix = Path(path).suffix.lower()
    if suffix == '.c3d':
        return read_c3d(path)
    if suffix in ('.tsv', '.txt'):
        return read_qualisys_tsv(path)
    raise MocapFileError(f'{path}: unknown file type {suffix!r}; expected .c3d or .tsv')


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
