"""Anthropometric table: de Leva (1996), male values, scaled by stature and body mass.

Source: P. de Leva, "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
J. Biomechanics 29(9):1223-1230, 1996, Table 4 (males; mean stature 1741 mm, mean mass 73.0 kg).
Per segment: longitudinal length between its endpoints (mm at 1741 mm stature), mass as a
percentage of body mass, position of the centre of mass as a percentage of the length from the
first (proximal or cranial) endpoint, and radii of gyration as a percentage of the length about
the sagittal (x, antero-posterior), transverse (y, medio-lateral) and longitudinal (z) axes.

Lengths scale with stature / 1741 mm, masses with body mass, inertias as m (r L)^2.
"""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ModelError

DE_LEVA_STATURE_M = 1.741

# name: (endpoints, length mm, mass %, CM % from first endpoint, r_sag %, r_trans %, r_long %)
DE_LEVA_MALE: dict[str, tuple[str, float, float, float, float, float, float]] = {
    'head': ('VERT-CERV', 242.9, 6.94, 59.76, 36.2, 37.6, 31.2),
    'upper_trunk': ('CERV-XYPH', 242.1, 15.96, 29.99, 71.6, 45.4, 65.9),
    'middle_trunk': ('XYPH-OMPH', 215.5, 16.33, 45.02, 48.2, 38.3, 46.8),
    'lower_trunk': ('OMPH-MIDH', 145.7, 11.17, 61.15, 61.5, 55.1, 58.7),
    'upper_arm': ('SJC-EJC', 281.7, 2.71, 57.72, 28.5, 26.9, 15.8),
    'forearm': ('EJC-WJC', 268.9, 1.62, 45.74, 27.6, 26.5, 12.1),
    'hand': ('WJC-MET3', 86.2, 0.61, 79.00, 62.8, 51.3, 40.1),
    'thigh': ('HJC-KJC', 422.2, 14.16, 40.95, 32.9, 32.9, 14.9),
    'shank': ('KJC-LMAL', 434.0, 4.33, 44.59, 25.5, 24.9, 10.3),
    'foot': ('HEEL-TTIP', 258.1, 1.37, 44.15, 25.7, 24.5, 12.4),
}

# Widths and offsets that de Leva does not give, as fractions of stature (modelling choices,
# close to the segment-length ratios of Drillis and Contini as printed by Winter, "Biomechanics
# and Motor Control of Human Movement", 4th ed., Fig. 4.1).
SHOULDER_HALF_WIDTH = 0.100  # glenohumeral joint centre from the mid-sagittal plane
HIP_HALF_WIDTH = 0.050  # hip joint centre from the mid-sagittal plane
STERNOCLAVICULAR = (0.035, 0.012, -0.040)  # SC joint from CERV (forward, lateral, down)
GLENOHUMERAL_FROM_CERV = (-0.005, 0.100, -0.030)  # shoulder joint centre from CERV
NECK_FRACTION = 0.30  # upper cervical joint above CERV, fraction of the head+neck length
HEEL_BEHIND_ANKLE = 0.20  # heel behind the ankle joint, fraction of foot length
TOE_JOINT = 0.73  # metatarsophalangeal joint from the heel, fraction of foot length
HAND_LENGTH_TO_TIP = 0.108  # wrist to finger tip, fraction of stature


@dataclass(frozen=True)
class SegmentParameters:
    """Scaled inertial parameters of one segment.

    length_m: endpoint distance; mass_kg; com_fraction: CM from the first endpoint as a
    fraction of length; inertia_diag: (Ixx, Iyy, Izz) about the CM in kg m^2 (x sagittal axis,
    y transverse axis, z longitudinal axis).
    """

    name: str
    length_m: float
    mass_kg: float
    com_fraction: float
    inertia_diag: tuple[float, float, float]


def scaled_segments(height_m: float = 1.8, mass_kg: float = 81.4) -> dict[str, SegmentParameters]:
    """de Leva's male table scaled to a teacher of ``height_m`` and ``mass_kg``."""
    if not (0.5 < height_m < 2.6):
        raise ModelError(f'height {height_m!r} m is outside 0.5-2.6 m; give the stature in metres')
    if not (5.0 < mass_kg < 400.0):
        raise ModelError(f'mass {mass_kg!r} kg is outside 5-400 kg; give the body mass in kg')
    scale = height_m / DE_LEVA_STATURE_M
    out = {}
    for name, (_ends, length_mm, mass_pct, cm_pct, r_sag, r_trans, r_long) in DE_LEVA_MALE.items():
        length = length_mm / 1000.0 * scale
        mass = mass_pct / 100.0 * mass_kg
        inertia = tuple(mass * (r / 100.0 * length) ** 2 for r in (r_sag, r_trans, r_long))
        out[name] = SegmentParameters(name, length, mass, cm_pct / 100.0, inertia)
    return out


def total_mass_fraction() -> float:
    """Sum of the table's mass percentages over the whole body (100 % for de Leva's males)."""
    two_sided = ('upper_arm', 'forearm', 'hand', 'thigh', 'shank', 'foot')
    return sum(v[2] * (2 if k in two_sided else 1) for k, v in DE_LEVA_MALE.items()) / 100.0
