"""``load_placement``: carry the load to a ground target and set it down.

Start: trimmed hover in the episode's wind with the load's lowest point 5 m above the ground; the target is
a point on the ground 10 to 25 m away, on a random bearing.  The observation ``target`` is the ground point
relative to the load's CG.  Reward per control step, in [0, 1]:
``near * (1 + down * gentle) / 2`` with ``near = tolerance(horizontal distance load - target, 0.5 m,
margin 20 m)``, ``down = tolerance(height of the load's lowest point, 5 cm, margin 5 m)`` and
``gentle = tolerance(load speed, 0.5 m/s, margin 3 m/s)`` (dm_control's Gaussian ``rewards.tolerance``, 0.1
at the margin): over the target earns half, setting the load down gently there the rest.

The task's reference (which the autopilot policy flies in load-positioning mode, ALPS) moves the load over
the target in 20 s (minimum jerk), holds it there, and from 25 s lowers the helicopter at 0.5 m/s until the
load rests on the ground with 0.3 m of slack.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from dm_control.utils import rewards

from .base import SlungLoadTask

#: the reference's timing [s] and descent rate [m/s]
MOVE_TIME, DESCENT_START, DESCENT_RATE, SLACK = 20.0, 25.0, 0.5, 0.3


def _min_jerk(s: float) -> tuple[float, float]:
    """Minimum-jerk blend 0 -> 1 over s in [0, 1] and its derivative d/ds."""
    s = min(max(s, 0.0), 1.0)
    return 10 * s**3 - 15 * s**4 + 6 * s**5, 30 * s**2 - 60 * s**3 + 30 * s**4


class LoadPlacement(SlungLoadTask):
    """Put the load on a ground target (see the module's text)."""

    NAME = "load_placement"
    TIME_LIMIT = 60.0
    ALTITUDE = None
    LOAD_CLEARANCE = 5.0
    AUTOPILOT_MODE = "load"
    #: distance [m] of the target from the load's start, drawn uniformly; bearing uniform over 360 deg
    TARGET_DISTANCE = (10.0, 25.0)

    def start(self, physics) -> None:
        dist = self.random.uniform(*self.TARGET_DISTANCE)
        bearing = self.random.uniform(0.0, 2.0 * math.pi)
        load = np.asarray(physics.sim.sling_state().load_position)
        self.goal = np.array([load[0] + dist * math.cos(bearing), load[1] + dist * math.sin(bearing), 0.0])

    def _bottom(self, physics, ss=None) -> float:
        """Height of the load's lowest point above the ground [m] (from the sling state ``ss`` if given)."""
        sim = physics.sim
        ss = ss or sim.sling_state()
        return -ss.load_position[2] - (sim.load.depth - sim.load.attach_height)

    def make_reference(self, physics):
        ref = super().make_reference(physics)
        load = np.asarray(physics.sim.sling_state().load_position)
        start = np.array([load[0], load[1], ref.position[2]])  # load mode holds the load's xy, the CG's height
        move = self.goal[:2] - start[:2]
        drop = self._bottom(physics) + SLACK

        def path(t: float):
            b, db = _min_jerk(t / MOVE_TIME)
            dz = min(max(t - DESCENT_START, 0.0) * DESCENT_RATE, drop)
            vz = DESCENT_RATE if 0.0 < (t - DESCENT_START) * DESCENT_RATE < drop else 0.0
            return ((b * move[0], b * move[1], dz), (db * move[0] / MOVE_TIME, db * move[1] / MOVE_TIME, vz))

        return dataclasses.replace(ref, position=tuple(start), velocity=(0.0, 0.0, 0.0), path=path)

    def target(self, physics) -> np.ndarray:
        return self.goal

    def get_reward(self, physics) -> float:
        ss = self.measured(physics)[2]
        load = np.asarray(ss.load_position)
        near = rewards.tolerance(float(np.hypot(*(load[:2] - self.goal[:2]))), bounds=(0.0, 0.5), margin=20.0)
        down = rewards.tolerance(max(self._bottom(physics, ss), 0.0), bounds=(0.0, 0.05), margin=5.0)
        speed = float(np.linalg.norm(ss.load_velocity))
        gentle = rewards.tolerance(speed, bounds=(0.0, 0.5), margin=3.0)
        return float(near * (1.0 + down * gentle) / 2.0)
