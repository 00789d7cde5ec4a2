"""``transit_with_load``: fly 200 m at 40 kt and stop over a point with as little swing as possible.

Start: trimmed level flight at 40 kt over the ground, heading north, 50 m up, in the episode's wind.  The
reference point flies on at 40 kt and decelerates at 1.5 m/s^2 to stop exactly 200 m from the start
(2.9 s of cruise, 13.7 s of deceleration), then holds.  Reward per control step, in [0, 1]:
``track * swing`` with ``track = tolerance(CG distance from the reference point, 2 m, margin 30 m)`` and
``swing = tolerance(cable angle from its trim, 2 deg, margin 15 deg)`` (dm_control's Gaussian
``rewards.tolerance``, 0.1 at the margin); the trim cable angle is interpolated between the 40 kt and the
hover trim by the reference's speed.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from dm_control.utils import rewards

from ..analysis.trim import trim
from ..units import KNOT
from .base import SlungLoadTask

SPEED = 40.0 * KNOT
DISTANCE = 200.0
DECELERATION = 1.5


def profile(t: float) -> tuple[float, float]:
    """Distance [m] from the start and speed [m/s] of the reference point at time t [s]."""
    t_stop = SPEED / DECELERATION
    t1 = (DISTANCE - 0.5 * SPEED * t_stop) / SPEED  # end of the cruise
    if t <= t1:
        return SPEED * t, SPEED
    tau = min(t - t1, t_stop)
    return SPEED * t1 + SPEED * tau - 0.5 * DECELERATION * tau * tau, SPEED - DECELERATION * tau


class TransitWithLoad(SlungLoadTask):
    """Fly 200 m at 40 kt and stop (see the module's text)."""

    NAME = "transit_with_load"
    TIME_LIMIT = 40.0
    ALTITUDE = 50.0
    START_SPEED = SPEED

    def start(self, physics) -> None:
        # the hover trim's cable angles (the swing's reference at the stop), then the 40 kt trim again
        sim = physics.sim
        fs = sim.flight_state()
        hover = trim(sim, ground_velocity=(0.0, 0.0, 0.0), position=fs.position, psi=0.0)
        self._hover_cable = tuple(0.0 if not math.isfinite(a) else a
                                  for a in (hover.cable_angle_long, hover.cable_angle_lat))
        self._hover_offset = np.asarray(sim.sling_state().load_position) - np.asarray(sim.flight_state().position)
        self.trim = trim(sim, ground_velocity=(SPEED, 0.0, 0.0), position=fs.position, psi=0.0)

    def make_reference(self, physics):
        ref = super().make_reference(physics)

        def path(t: float):
            s, v = profile(t)
            return (s - SPEED * t, 0.0, 0.0), (v - SPEED, 0.0, 0.0)

        return dataclasses.replace(ref, velocity=(SPEED, 0.0, 0.0), path=path)

    def target(self, physics) -> np.ndarray:
        """Where the load should be: under the reference point, trailing as trimmed at its speed (the 40 kt
        and the hover trims' load positions, interpolated by the reference's speed)."""
        t = physics.time()
        pos, _ = self.reference.at(t)
        f = profile(t)[1] / SPEED
        return np.asarray(pos) + f * self.load_offset + (1.0 - f) * self._hover_offset

    def trim_cable(self, physics) -> tuple[float, float]:
        f = profile(physics.time())[1] / SPEED
        cruise = super().trim_cable(physics)
        return tuple(f * c + (1.0 - f) * h for c, h in zip(cruise, self._hover_cable, strict=True))

    def get_reward(self, physics) -> float:
        pos, _ = self.reference.at(physics.time())
        err = float(np.linalg.norm(np.asarray(self.measured(physics)[0].position) - np.asarray(pos)))
        track = rewards.tolerance(err, bounds=(0.0, 2.0), margin=30.0)
        swing = rewards.tolerance(self.swing(physics), bounds=(0.0, math.radians(2.0)), margin=math.radians(15.0))
        return float(track * swing)
