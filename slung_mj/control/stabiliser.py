"""A minimal hands-off hold: attitude, vertical and horizontal position and velocity, about a reference
point that is fixed (hover) or moves at the trimmed flight velocity (cruise).

Design: dynamic inversion of the model's own control sensitivity at trim.
``control_sensitivity`` differentiates the full nonlinear model (MuJoCo + rotor
callback) to get the 4x4 matrix from (theta_0, theta_1s, theta_1c, theta_0t)
to (vertical acceleration, p-dot, q-dot, r-dot); the stabiliser asks for
second-order responses in height, roll, pitch and heading and solves that
matrix for the control increments.  Horizontal position and velocity are held
through the attitude commands (``u-dot = -g theta``, ``v-dot = g phi``).  The
gains are natural frequencies and damping ratios, so the same law holds the
Bo105, the Lynx and the Puma.  The flight-control issue replaces this with
SCAS and autopilot designs from the linear model.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .. import frames
from ..model.sim import Simulator
from ..model.state import FlightState, PilotControls
from ..units import G0
from .base import Reference


def control_sensitivity(sim: Simulator, delta: float = 1e-4) -> np.ndarray:
    """d[a_down, pdot, qdot, rdot]/d[theta_0, theta_1s, theta_1c, theta_0t] at the current state, shape (4, 4).

    Central differences of the full model; a_down [m/s^2] in earth axes, angular
    accelerations [rad/s^2] in body FRD.  The rotor's states (a dynamic inflow's, a flapping's) are put at their
    equilibrium for each control (the sensitivity of a quasi-steady rotor: the inversion asks for responses far
    slower than theirs).
    Leaves the state and controls as found.
    """
    m, d = sim.model, sim.data
    base = sim.controls.as_tuple()
    act = d.act.copy()
    out = np.zeros((4, 4))
    for j in range(4):
        acc = []
        for sgn in (1.0, -1.0):
            c = list(base)
            c[j] += sgn * delta
            sim.set_controls(c, check=False)
            sim.forward_steady_inflow()
            a_e, pqr_dot = sim.body_accelerations()  # NED, body FRD
            acc.append(np.array([a_e[2], *pqr_dot]))
        out[:, j] = (acc[0] - acc[1]) / (2 * delta)
    sim.set_controls(base, check=False)
    d.act[:] = act
    mujoco.mj_forward(m, d)
    return out


@dataclass
class HoverStabiliser:
    """Hands-off hover hold.  Frequencies [rad/s] and damping ratios of the commanded responses."""

    sensitivity: np.ndarray  # from control_sensitivity(), (4, 4)
    gravity: float = G0
    omega_height: float = 0.8
    omega_roll: float = 3.5
    omega_pitch: float = 2.5
    omega_yaw: float = 1.5
    omega_position: float = 0.25
    zeta: float = 0.9
    max_attitude: float = math.radians(15.0)
    #: integral of the height error, as a fraction of omega_height^3 (0.5: inside the Routh limit 2 zeta = 1.8)
    height_integral: float = 0.5
    max_integral_accel: float = 3.0  # anti-windup limit of the integral's acceleration [m/s^2]

    def __post_init__(self):
        self._inv = np.linalg.inv(self.sensitivity)
        self._int_h = 0.0
        self._last_t = None

    def reset(self) -> None:
        """Clear the height integral and the time of the last update (before a new run)."""
        self._int_h = 0.0
        self._last_t = None

    def update(self, t: float, state: FlightState, ref: Reference) -> PilotControls:
        """The controls [rad] at sim time ``t`` [s]: ``ref.trim`` plus the increments that give the commanded
        height, roll, pitch and heading responses (earth NED, body FRD), through the inverse sensitivity."""
        phi, theta, psi = state.euler
        p, q, r = state.rates
        n, e, dn = state.position
        vn, ve, vd = state.velocity_earth
        z = self.zeta
        (rn, re_, rd), (rvn, rve, rvd) = ref.at(t)
        # horizontal hold in the heading frame: forward error -> pitch up, starboard error -> roll left
        cp, sp = math.cos(ref.psi), math.sin(ref.psi)
        dx = cp * (n - rn) + sp * (e - re_)
        dy = -sp * (n - rn) + cp * (e - re_)
        vx = cp * (vn - rvn) + sp * (ve - rve)
        vy = -sp * (vn - rvn) + cp * (ve - rve)
        wo = self.omega_position
        theta_cmd = ref.theta + max(-self.max_attitude,
                                    min(self.max_attitude, (2 * z * wo * vx + wo * wo * dx) / self.gravity))
        phi_cmd = ref.phi - max(-self.max_attitude,
                                min(self.max_attitude, (2 * z * wo * vy + wo * wo * dy) / self.gravity))
        wh, wr, wp, wy = self.omega_height, self.omega_roll, self.omega_pitch, self.omega_yaw
        dpsi = frames.wrap_angle(psi - ref.psi)
        # integral action on height, so that a change of weight (a load set down or picked up) leaves no offset
        dt = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        ki = self.height_integral * wh**3
        if ki > 0:
            lim = self.max_integral_accel / ki
            self._int_h = max(-lim, min(lim, self._int_h + (dn - rd) * dt))
        want = np.array([
            -wh * wh * (dn - rd) - 2 * z * wh * (vd - rvd) - ki * self._int_h,
            wr * wr * (phi_cmd - phi) - 2 * z * wr * p,
            wp * wp * (theta_cmd - theta) - 2 * z * wp * q,
            -wy * wy * dpsi - 2 * z * wy * r,
        ])
        du = self._inv @ want
        tr = ref.trim
        return PilotControls(tr.theta_0 + du[0], tr.theta_1s + du[1], tr.theta_1c + du[2], tr.theta_0t + du[3])
