"""The in-sim gaze used to make the bundled bags (the real one is ts_tracker's gaze_controller).

A deliberately simple rule on ground truth, so that the head moves while the teacher
demonstrates, as in the paper: look at the salient object of the current (or, in a pause, the
next) demonstration, i.e. at the object that is shaken and then moved. The command follows the
look-at angles through a first-order lag (time constant ``time_constant_s``) and the neck adds
its velocity limit, so the head turns smoothly and lags behind fast motions: the cameras move
and the objects do not stay centred.
"""

from __future__ import annotations

import math

from ts_sim.world import WorldState
from ts_tracker.head_kinematics import DEFAULT_GEOMETRY, HeadGeometry, look_at


class SimGaze:
    """Look-at of the salient object with a first-order lag."""

    def __init__(
        self, geometry: HeadGeometry = DEFAULT_GEOMETRY, time_constant_s: float = 0.25
    ) -> None:
        self.geometry = geometry
        self.time_constant_s = float(time_constant_s)
        self._command: tuple[float, float] | None = None

    def command(self, state: WorldState, dt: float) -> tuple[float, float]:
        """[pan, tilt] command after ``dt`` seconds, within the joint limits."""
        target = look_at(state.positions[state.salient], self.geometry)
        if self._command is None:
            self._command = target
        else:
            a = 1.0 - math.exp(-dt / self.time_constant_s) if self.time_constant_s > 0 else 1.0
            self._command = (
                self._command[0] + a * (target[0] - self._command[0]),
                self._command[1] + a * (target[1] - self._command[1]),
            )
        return self._command
