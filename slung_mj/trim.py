"""Steady hover: the four controls and the pitch and roll attitude, with the load hanging in equilibrium.

The unknowns are ``(theta_0, theta_1s, theta_1c, theta_0t, phi, theta)``; the
residuals are the helicopter's six accelerations from the full MuJoCo model
(``mj_forward`` with the rotor callback), with the load hung statically below
the hook, so the hook force and its moment about the CG come out of the
multibody physics.  Solved with :func:`scipy.optimize.root` (MINPACK hybrd).
Forward-flight and turning trim belong to the stability analysis.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import root

from .sim import PilotControls, Simulator


class TrimError(RuntimeError):
    """No trim: the message names the limit hit (control travel or convergence)."""


@dataclass(frozen=True)
class HoverTrim:
    controls: PilotControls  # [rad]
    phi: float  # roll attitude [rad]
    theta: float  # pitch attitude [rad]
    psi: float  # heading [rad] (given)
    thrust: float  # main-rotor thrust [N]
    power: float  # main-rotor shaft power [W]
    tail_power: float  # [W]
    residual: float  # max |acceleration| left [m/s^2 or rad/s^2]

    def as_dict(self) -> dict:
        c = self.controls
        return {"theta_0": c.theta_0, "theta_1s": c.theta_1s, "theta_1c": c.theta_1c, "theta_0t": c.theta_0t,
                "phi": self.phi, "theta": self.theta, "psi": self.psi, "thrust": self.thrust,
                "power": self.power, "tail_power": self.tail_power, "residual": self.residual}


def hover_residual(sim: Simulator, x, position, psi: float) -> np.ndarray:
    """Helicopter accelerations [udot vdot wdot (world), pdot qdot rdot (body)] at hover state ``x``."""
    th0, th1s, th1c, th0t, phi, theta = x
    sim.set_controls((th0, th1s, th1c, th0t), clip=False)
    sim.set_state(position=position, euler=(phi, theta, psi))
    return np.array(sim.data.qacc[0:6])


def hover_trim(sim: Simulator, *, position=(0.0, 0.0, -30.0), psi: float = 0.0, tol: float = 1e-9) -> HoverTrim:
    """Find steady hover for ``sim`` (free mount) and leave the simulator in it.

    Args:
        position: CG in earth axes NED [m], high enough that the load clears the ground.
        psi: heading [rad].
    Raises:
        TrimError: no solution, or one outside the control travel (the message says which control).
    """
    if sim.mount != "free":
        raise ValueError("hover_trim needs a free-flying helicopter (mount='free')")
    x0 = np.array([0.2, 0.0, 0.0, 0.05, 0.0, 0.0])
    lo = np.array(sim.control_min)
    hi = np.array(sim.control_max)

    def fun(x):
        # beyond the travel the model still answers (the limit check comes after convergence)
        return hover_residual(sim, x, position, psi)

    sol = root(fun, x0, method="hybr", options={"xtol": tol})
    res = fun(sol.x)
    err = float(np.max(np.abs(res)))
    if not np.all(np.isfinite(sol.x)) or err > 1e-5:
        raise TrimError(f"hover trim did not converge (max residual {err:.2e}): {sol.message}")
    names = ("theta_0", "theta_1s", "theta_1c", "theta_0t")
    for name, v, a, b in zip(names, sol.x[:4], lo, hi):
        if v < a or v > b:
            raise TrimError(f"hover trim needs {name} = {math.degrees(v):.2f} deg, outside its travel "
                            f"[{math.degrees(a):.1f}, {math.degrees(b):.1f}] deg: control limit")
    th0, th1s, th1c, th0t, phi, theta = (float(v) for v in sol.x)
    hover_residual(sim, sol.x, position, psi)
    r = sim.rotor_state()
    return HoverTrim(PilotControls(th0, th1s, th1c, th0t), phi, theta, psi, r.thrust, r.power, r.tail_power, err)
