"""Linear model and modes of a trimmed formation (twin lift): every helicopter, the load and the ropes between.

The state is the whole rig's MuJoCo state ``[dq (nv), v (nv)]`` about the trim (``dq`` in MuJoCo's tangent space,
``v`` = qvel), as the single helicopter's ``full`` model (:mod:`slung_mj.analysis.linearize`); the controls are
each helicopter's four, in the rig's order (``helicopter_1.theta_0``, ...).  A and B are central differences of
the derivative along the MuJoCo flow, every helicopter's rotor model in every evaluation: the continuous-time
Jacobian, to compare with the discrete one-step map of ``mujoco.mjd_transitionFD`` through ``log(mu) / dt``.

Mode names: the physical name :func:`slung_mj.analysis.modes.analyse` gives (each helicopter's DOFs count as a
helicopter's, the load's as the load's relative to the middle of the formation), then which parts move, from
the modal participation factors summed per part: ``"dutch roll: helicopter_1 and helicopter_2, opposed"``,
``"lateral pendulum: load"`` (the load moves on both ropes: with one point load, which rope moves is the load's
motion seen from each hook); with a spreader bar, ``spreader_bar`` is a part too (its DOFs' roles ``bar_x``, ...,
``bar_yaw``).  Two helicopters in one mode are ``together`` or ``opposed``: the sign of the real
part of the ratio of their largest eigenvector components on the same DOF.
"""
from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np

from ..model.state import CONTROL_NAMES
from .linearize import (
    LinearModel,
    flow_rate,
    full_state,
    full_state_names,
    jacobians,
    put_full_state,
    rotor_state_names,
)
from .modes import Mode, analyse

__all__ = ["linearize_rig", "rig_modes", "PART_SHARE"]

#: the share of a mode's participation from which a part counts as moving in it
PART_SHARE = 0.2

_HELI_ROLES = ("x", "y", "z", "roll", "pitch", "yaw")
#: a spreader bar's DOFs' roles (its free joint: world translations north, west, up; rotations in its own axes:
#: tilting one end up, twisting about its own axis, yawing) and the names of the modes each one leads
BAR_MOTIONS = {"bar_x": "bar swing fore-aft", "bar_y": "bar swing sideways", "bar_z": "bar bounce",
               "bar_tilt": "bar tilt", "bar_twist": "bar twist", "bar_yaw": "bar yaw"}
BAR_ROLES = tuple(BAR_MOTIONS)


def _bar_roles(bar) -> tuple[str, ...]:
    """The roles of a spreader bar's six DOFs (its model ``bar``: its axis is its body's x or y)."""
    along = "bar_twist", "bar_tilt"
    return ("bar_x", "bar_y", "bar_z", *(along if bar.axis[0] else along[::-1]), "bar_yaw")


def _roles(rig) -> tuple[dict[int, str], dict[int, str]]:
    """(state index -> physical role, for the mode names; state index -> part name) of the rig's full state."""
    m = rig.model
    role, part = {}, {}
    for h in rig.helicopters:
        for k, r in enumerate(_HELI_ROLES):
            role[h.vadr + k], part[h.vadr + k] = r, h.name
    for ld in rig.loads:
        va = ld.sling.vadr
        if ld.model.has_attitude:  # the spreader bar (a formation's load is a point load)
            for k, r in enumerate(_bar_roles(ld.model)):
                role[va + k], part[va + k] = r, ld.name
        else:
            for k, r in enumerate(("load_x", "load_y", "load_z")):
                role[va + k], part[va + k] = r, "load"
    nv = m.nv
    double = lambda d: d | {nv + i: v for i, v in d.items()}  # noqa: E731 - dq and v of a DOF share its role
    return double(role), double(part)


def linearize_rig(rig, *, eps: float = 1e-5) -> LinearModel:
    """The continuous-time A, B of the formation ``rig`` about its current state (its trim: call
    :func:`~slung_mj.analysis.rig_trim.trim_rig` first, which leaves it there).  Leaves ``rig`` as it was."""
    m, d = rig.model, rig.data
    q0, v0 = d.qpos.copy(), d.qvel.copy()
    u0 = np.concatenate([h.controls.as_tuple() for h in rig.helicopters])
    nv = m.nv

    def put_u(u):
        for i, h in enumerate(rig.helicopters):
            h.controls = type(h.controls)(*(float(c) for c in u[4 * i:4 * i + 4]))

    # each helicopter's rotor states (a dynamic inflow's, a flapping's: MjData.act), after [dq, v]
    act0, na = d.act.copy(), m.na

    def xdot(x, u):
        put_u(u)
        put_full_state(m, d, q0, x[:2 * nv])
        d.act[:] = x[2 * nv:]
        rate = flow_rate(m, d, lambda q, v: full_state(m, q0, q, v))
        return np.concatenate([rate, d.act_dot]) if na else rate

    x0 = np.concatenate([np.zeros(nv), v0, act0])
    try:
        A, B = jacobians(xdot, x0, u0, eps)
    finally:
        put_u(u0)
        d.qpos[:], d.qvel[:], d.act[:] = q0, v0, act0
        mujoco.mj_forward(m, d)
    controls = tuple(f"{h.name}.{c}" for h in rig.helicopters for c in CONTROL_NAMES)
    # the pendulum below the middle of the formation: its length is the load's depth below the hooks' centroid
    hooks = np.mean([d.site_xpos[h.hook_sid] for h in rig.helicopters], axis=0)
    depth = float(hooks[2] - d.xpos[rig.loads[0].model.bid][2])
    pendulum = float(np.sqrt(rig.spec.config.environment.gravity / depth))
    states, roles = full_state_names(m), _roles(rig)[0]
    for h in rig.helicopters:  # the rotor states in actuator order, named and given their role (their name)
        own = rotor_state_names(h.config.airframe.main_rotor)
        roles |= {len(states) + k: n for k, n in enumerate(own)}
        states += tuple(f"{h.name}.{n}" for n in own)
    return LinearModel(A, B, states, controls, "full", None, x0, u0, roles, pendulum)


def _parts_moving(vec: np.ndarray, left: np.ndarray, part: dict[int, str], names: list[str],
                  helicopters: list[str]) -> str:
    """Which parts a mode moves (participation share >= PART_SHARE), and two helicopters together or opposed."""
    p = np.abs(left * vec)
    p = p / p.sum() if p.sum() > 0 else p
    share = {n: float(sum(p[i] for i, k in part.items() if k == n)) for n in names}
    moving = [n for n in names if share[n] >= PART_SHARE] or [max(names, key=share.get)]
    helis = [n for n in moving if n in helicopters]
    text = " and ".join(moving) if len(moving) < 3 else ", ".join(moving[:-1]) + " and " + moving[-1]
    if len(helis) == 2:
        # the same DOF of each helicopter (their DOFs come in one order): the ratio of the largest pair
        a = [i for i, k in sorted(part.items()) if k == helis[0]]
        b = [i for i, k in sorted(part.items()) if k == helis[1]]
        j = int(np.argmax([abs(vec[i]) + abs(vec[k]) for i, k in zip(a, b, strict=True)]))
        ratio = vec[a[j]] / vec[b[j]] if abs(vec[b[j]]) > 0 else 1.0
        text += ", together" if ratio.real >= 0 else ", opposed"
    return text


def rig_modes(model: LinearModel, rig) -> list[Mode]:
    """Every mode of the formation's linear model (:func:`linearize_rig`), sorted by frequency, each named by its
    motion and the parts that move (see the module docstring)."""
    part = _roles(rig)[1]
    names = [h.name for h in rig.helicopters] + ["load"] + [ld.name for ld in rig.loads if ld.model.has_attitude]
    lam, vec = np.linalg.eig(model.A)
    left = np.linalg.pinv(vec)
    out = []
    helicopters = names[:len(rig.helicopters)]
    for mode in analyse(model):
        k = int(np.argmin(np.abs(lam - mode.eigenvalue)))
        out.append(replace(mode, name=f"{_motion(mode, model.pendulum_frequency)}: "
                                      f"{_parts_moving(vec[:, k], left[k, :], part, names, helicopters)}"))
    return out


def _motion(mode: Mode, pendulum_frequency: float | None) -> str:
    """The mode's physical name: the single rig's (:func:`~slung_mj.analysis.modes.analyse`), except the ropes'
    stretch and a spreader bar's own modes (:data:`BAR_MOTIONS`, named by the bar's DOF that leads them).  With a
    load on two ropes, the load moving across the line between the hooks (or up and down) while
    the helicopters heave against it is not a pendulum or a phugoid, but a rope stretch: far above the pendulum
    (``bounce`` where the load moves mostly up and down, as the single rope's)."""
    p = mode.participation
    lead = max(p, key=p.get) if p else ""
    if lead in BAR_MOTIONS and p[lead] > 0.5:
        return BAR_MOTIONS[lead]
    ropes = sum(p.get(r, 0.0) for r in ("load_x", "load_y", "load_z", "z"))
    if pendulum_frequency and mode.frequency > 3 * pendulum_frequency and ropes > 0.5:
        return "bounce" if p.get("load_z", 0.0) > 0.5 else "rope stretch"
    return mode.name
