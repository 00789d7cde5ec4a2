"""Continuous-time linear models of the helicopter from the full nonlinear MuJoCo model.

:func:`helicopter_linear_model` perturbs the 9 rigid-body states in Padfield's
order ``[u w q theta v p phi r psi]`` (body FRD, Euler 3-2-1, SI) and the four
controls about the simulator's current (trimmed) state and takes central
differences of the state derivatives, rotor forces included (the force
callback runs inside every ``mj_forward``).  The result is the continuous-time
Jacobian ``xdot = A x + B u``, directly comparable with Padfield's Helisim
tables (whose A rows already contain the inertia coupling).
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .. import frames
from ..sim import Simulator

STATES = ("u", "w", "q", "theta", "v", "p", "phi", "r", "psi")
CONTROLS = ("theta_0", "theta_1s", "theta_1c", "theta_0t")


@dataclass(frozen=True)
class LinearModel:
    A: np.ndarray  # (n, n) [SI per SI]
    B: np.ndarray  # (n, 4)
    states: tuple[str, ...]
    controls: tuple[str, ...]

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    def sub(self, names) -> "LinearModel":
        """The model restricted to the states ``names`` (e.g. Padfield's 8 without psi)."""
        idx = [self.states.index(n) for n in names]
        return LinearModel(self.A[np.ix_(idx, idx)], self.B[idx, :], tuple(names), self.controls)


def _state_derivative(sim: Simulator, x9, position) -> np.ndarray:
    """xdot for the 9 Padfield states x9 = [u w q theta v p phi r psi] (helicopter alone)."""
    u, w, q, theta, v, p, phi, r, psi = x9
    sim.set_state(position=position, euler=(phi, theta, psi), velocity_body=(u, v, w), rates=(p, q, r), hang_load=False)
    d = sim.data
    r_fe = frames.euler_to_dcm(phi, theta, psi)
    a_e = frames.world_to_ned(d.qacc[0:3])  # CG acceleration, earth axes
    a_b = r_fe.T @ a_e
    om = np.array([p, q, r])
    vb = np.array([u, v, w])
    vdot = a_b - np.cross(om, vb)  # rate of change of the body-axes velocity components
    pdot, qdot, rdot = frames.flu_to_frd(d.qacc[3:6])
    phid, thetad, psid = frames.euler_rates(phi, theta, p, q, r)
    return np.array([vdot[0], vdot[2], qdot, thetad, vdot[1], pdot, phid, rdot, psid])


def helicopter_linear_model(sim: Simulator, *, position=(0.0, 0.0, -30.0), step: float = 1e-4) -> LinearModel:
    """A (9x9) and B (9x4) about the simulator's current state and controls (central differences).

    The simulator must be free-flying with no load (the 9-state rigid-body model).
    Leaves the simulator at the reference state.
    """
    if sim.mount != "free" or sim.has_load:
        raise ValueError("helicopter_linear_model needs a free helicopter without a load (load.kind = none)")
    fs = sim.flight_state()
    x0 = np.array([fs.velocity_body[0], fs.velocity_body[2], fs.rates[1], fs.euler[1], fs.velocity_body[1],
                   fs.rates[0], fs.euler[0], fs.rates[2], fs.euler[2]])
    u0 = np.array(sim.controls.as_tuple())
    n = len(x0)
    A = np.zeros((n, n))
    B = np.zeros((n, 4))
    for j in range(n):
        dx = np.zeros(n)
        dx[j] = step
        A[:, j] = (_state_derivative(sim, x0 + dx, position) - _state_derivative(sim, x0 - dx, position)) / (2 * step)
    for j in range(4):
        du = np.zeros(4)
        du[j] = step
        sim.set_controls(u0 + du, check=False)
        fp = _state_derivative(sim, x0, position)
        sim.set_controls(u0 - du, check=False)
        fm = _state_derivative(sim, x0, position)
        B[:, j] = (fp - fm) / (2 * step)
    sim.set_controls(u0, check=False)
    _state_derivative(sim, x0, position)
    mujoco.mj_forward(sim.model, sim.data)
    return LinearModel(A, B, STATES, CONTROLS)
