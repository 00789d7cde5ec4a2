"""``hover_swing_damping``: hover over a point and damp the load's swing after a random initial swing.

Start: trimmed hover 50 m above the ground in the episode's wind, the load swung out by 5 to 15 deg in a
random direction.  Reward per control step, in [0, 1]:
``swing * (1 + hold) / 2`` with ``swing = tolerance(cable angle from trim, 1 deg, margin 10 deg)`` and
``hold = tolerance(CG distance from the hover point, 1 m, margin 10 m)`` (dm_control's Gaussian
``rewards.tolerance``, 0.1 at the margin): damping the swing earns most, holding the point the rest.
"""
from __future__ import annotations

import math

import numpy as np
from dm_control.utils import rewards

from .base import SlungLoadTask, swing_load


class HoverSwingDamping(SlungLoadTask):
    """Hover and damp a swinging load (see the module's text)."""

    NAME = "hover_swing_damping"
    TIME_LIMIT = 30.0
    ALTITUDE = 50.0
    #: amplitude of the initial swing [rad], drawn uniformly; its direction uniform over 360 deg
    SWING = (math.radians(5.0), math.radians(15.0))

    def start(self, physics) -> None:
        amp = self.random.uniform(*self.SWING)
        chi = self.random.uniform(0.0, 2.0 * math.pi)
        swing_load(physics.sim, amp * math.cos(chi), amp * math.sin(chi))

    def get_reward(self, physics) -> float:
        swing = rewards.tolerance(self.swing(physics), bounds=(0.0, math.radians(1.0)), margin=math.radians(10.0))
        pos, _ = self.reference.at(physics.time())
        err = float(np.linalg.norm(np.asarray(self.measured(physics)[0].position) - np.asarray(pos)))
        hold = rewards.tolerance(err, bounds=(0.0, 1.0), margin=10.0)
        return float(swing * (1.0 + hold) / 2.0)
