"""Object shapes shared by the renderer and the teacher (numpy only).

Every object has a reference point, the position published as ground truth. For the symmetric
shapes (box, cylinder, basket) it is the centre of the bounding box. For the bottle it is the
centroid of its side silhouette on the axis, which is what a colour tracker measures (the
centroid of the segmented area); the bounding-box centre would sit 0.08 h above it, 15 mm for
the 0.2 m bottle.
"""

from __future__ import annotations

import numpy as np

# Bottle profile: (radius / R, height / h) from the bottom up: body, shoulder, neck.
BOTTLE_PROFILE: tuple[tuple[float, float], ...] = (
    (1.0, 0.0), (1.0, 0.62), (0.75, 0.72), (0.36, 0.8), (0.36, 1.0),
)


def _bottle_centroid_fraction() -> float:
    """Height fraction of the bottle's silhouette centroid: int z r(z) dz / int r(z) dz."""
    z = np.linspace(0.0, 1.0, 20001)
    r = np.interp(z, [p[1] for p in BOTTLE_PROFILE], [p[0] for p in BOTTLE_PROFILE])
    return float((z * r).sum() / r.sum())


BOTTLE_CENTROID = _bottle_centroid_fraction()


def bottom_below_reference(shape: str, height: float) -> float:
    """Distance from the object's bottom up to its reference point (m)."""
    if shape == 'bottle':
        return BOTTLE_CENTROID * height
    return 0.5 * height
