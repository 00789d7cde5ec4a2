"""Continuous-time linear models from the full nonlinear MuJoCo model, rotor forces included.

Three state sets (``model=``):

* ``helicopter``: Padfield's 9 states ``[u w q theta v p phi r psi]`` (body FRD, Euler 3-2-1, SI); a
  slung load, if any, must be frozen (``freeze_load=True``: carried at its trim position relative to
  the hook, so its weight and inertia act but it cannot swing);
* ``slung``: the 13-state form of the Thanapalan seed (sec. 3): the 9 plus the longitudinal and lateral
  cable angles and their rates ``[theta_c phi_c theta_c_dot phi_c_dot]`` (HALAS eqs. 21-23), for a rigid
  sling with a point load (the sling length held at its trim value);
* ``full``: the whole MuJoCo state ``[dq (nv), v (nv)]`` (``dq`` in MuJoCo's tangent space about the
  trim, ``v`` = qvel), for any sling: it adds the bounce and, for the chain, the sling's own modes.

Method: a state set is a pair of maps, x -> MuJoCo state (``put``) and MuJoCo state -> x (``get``).
The time derivative of x is the derivative of ``get`` along the MuJoCo flow, by a central difference
in time of the kinematic flow (positions advanced by the velocities with ``mj_integratePos``,
velocities by ``qacc`` from ``mj_forward``, i.e. the rotor callback sees every perturbed state); the
Jacobians A = df/dx and B = df/du are central differences of that.  The result is the continuous-time
Jacobian, not a discrete map.

``freeze_rotor=True`` holds the rotor and airframe loads at their trim values (body-fixed forces), to
separate the rigid-body/pendulum coupling from the aerodynamics.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from .. import frames
from ..sim import Simulator
from ..trim import TrimPoint, set_steady_state

STATES = ("u", "w", "q", "theta", "v", "p", "phi", "r", "psi")
SLUNG_STATES = STATES + ("theta_c", "phi_c", "theta_c_dot", "phi_c_dot")
CONTROLS = ("theta_0", "theta_1s", "theta_1c", "theta_0t")
UNITS = {"u": "m/s", "w": "m/s", "v": "m/s", "q": "rad/s", "p": "rad/s", "r": "rad/s", "theta": "rad", "phi": "rad",
         "psi": "rad", "theta_c": "rad", "phi_c": "rad", "theta_c_dot": "rad/s", "phi_c_dot": "rad/s"}
MODELS = ("helicopter", "slung", "full")


@dataclass
class LinearModel:
    """xdot = A x + B u about a trim point.  States and controls named; SI."""

    A: np.ndarray
    B: np.ndarray
    states: tuple[str, ...]
    controls: tuple[str, ...] = CONTROLS
    kind: str = "helicopter"
    trim: TrimPoint | None = None
    x0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    u0: np.ndarray = field(default_factory=lambda: np.zeros(0))
    groups: dict = field(default_factory=dict)  # full model: state index -> physical role (for mode names)
    pendulum_frequency: float | None = None  # sqrt(g / L) of the sling [rad/s], for telling sling modes apart

    def eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.A)

    def sub(self, names) -> "LinearModel":
        """The model restricted to the states ``names`` (e.g. Padfield's 8 without psi)."""
        idx = [self.states.index(n) for n in names]
        return LinearModel(self.A[np.ix_(idx, idx)], self.B[idx, :], tuple(names), self.controls, self.kind, self.trim,
                           self.x0[idx] if len(self.x0) else self.x0, self.u0, {}, self.pendulum_frequency)

    def modes(self):
        from .modes import analyse

        return analyse(self)

    def to_dict(self) -> dict:
        ev = self.eigenvalues()
        return {
            "model": self.kind, "states": list(self.states), "controls": list(self.controls),
            "state_units": [UNITS.get(s, "SI") for s in self.states],
            "A": self.A.tolist(), "B": self.B.tolist(),
            "eigenvalues": [[float(z.real), float(z.imag)] for z in ev],
            "modes": [m.as_dict() for m in self.modes()],
            "trim": self.trim.as_dict() if self.trim is not None else None,
        }

    def save(self, path: Path) -> Path:
        """Write ``.npz`` (arrays + JSON header) or ``.json``, chosen by the suffix; never overwrites."""
        path = Path(path)
        if path.exists():
            raise FileExistsError(f"{path} exists: never overwritten")
        if path.suffix == ".json":
            path.write_text(json.dumps(self.to_dict(), indent=1))
        elif path.suffix == ".npz":
            np.savez(path, A=self.A, B=self.B, states=np.array(self.states), controls=np.array(self.controls),
                     eigenvalues=self.eigenvalues(), header=np.array(json.dumps({k: v for k, v in self.to_dict().items()
                                                                                  if k not in ("A", "B")})))
        else:
            raise ValueError(f"{path}: expected a .npz or .json file name")
        return path

    def to_statespace(self):
        """A ``control.StateSpace`` (python-control, the optional ``control`` extra), outputs = all states."""
        try:
            import control
        except ImportError as exc:
            raise ImportError("python-control is not installed: pip install 'slung-mj[control]'") from exc
        n = self.A.shape[0]
        return control.StateSpace(self.A, self.B, np.eye(n), np.zeros((n, self.B.shape[1])),
                                  inputs=list(self.controls), outputs=list(self.states), states=list(self.states))


# ----------------------------------------------------------------------------- state maps


class _Maps:
    """x <-> MuJoCo state for one state set, about a trim point."""

    def __init__(self, sim: Simulator, tp: TrimPoint, kind: str, freeze_load: bool):
        self.sim, self.tp, self.kind = sim, tp, kind
        self.m, self.d = sim.model, sim.data
        self.scratch = mujoco.MjData(sim.model)
        self.freeze_load = freeze_load
        set_steady_state(sim, tp.controls.as_tuple(), tp.phi, tp.theta, psi=tp.psi, airspeed=tp.airspeed,
                         climb_rate=tp.climb_rate, sideslip=tp.sideslip, turn_rate=tp.turn_rate,
                         position=tp.position, sling_x=tp.sling)
        self.q0 = self.d.qpos.copy()
        self.v0 = self.d.qvel.copy()
        if kind == "slung":
            if not (sim.has_load and sim.sling_kind == "rigid" and sim.load_kind == "point"):
                raise ValueError("model 'slung' (13 states) is for a rigid sling with a point load; "
                                 "use model 'full' for elastic or chain slings and box loads")
            ss = sim.sling_state()
            self.length = ss.length
            m = self.m
            self.lq = m.jnt_qposadr[m.body_jntadr[sim.load_bid]]
            self.lv = m.body_dofadr[sim.load_bid]
        if kind == "full" and sim.has_load and sim.sling_kind == "rigid":
            raise ValueError("model 'full' is for elastic and chain slings: the rigid sling's length limit is a "
                             "constraint too stiff to difference; use model 'slung' (13 states) for it")
        if kind == "helicopter" and sim.has_load and not freeze_load:
            raise ValueError("model 'helicopter' (9 states) with a slung load needs freeze_load=True; "
                             "use model 'slung' or 'full' to let the load move")
        if kind == "helicopter" and sim.has_load:
            self._load_rel = None

    # -- helicopter part
    def _put_heli(self, x9):
        u, w, q, theta, v, p, phi, r, psi = x9
        self.sim.set_state(position=self.tp.position, euler=(phi, theta, psi), velocity_body=(u, v, w),
                           rates=(p, q, r), hang_load=False, forward=False)

    def _get_heli(self, qpos, qvel):
        r_fe = frames.mj_quat_to_dcm(qpos[3:7])
        phi, theta, psi = frames.dcm_to_euler(r_fe)
        vb = r_fe.T @ frames.world_to_ned(qvel[0:3])
        p, q, r = frames.flu_to_frd(qvel[3:6])
        psi = self._unwrap(psi, self.tp.psi)
        return np.array([vb[0], vb[2], q, theta, vb[1], p, phi, r, psi])

    @staticmethod
    def _unwrap(a, ref):
        return ref + (a - ref + math.pi) % (2 * math.pi) - math.pi

    # -- x0
    def x0(self) -> np.ndarray:
        return self.get(self.d.qpos.copy(), self.d.qvel.copy())

    # -- put / get
    def put(self, x) -> None:
        d, m = self.d, self.m
        if self.kind == "full":
            q = self.q0.copy()
            mujoco.mj_integratePos(m, q, np.asarray(x[:m.nv]), 1.0)
            d.qpos[:] = q
            d.qvel[:] = x[m.nv:]
            return
        self._put_heli(x[:9])
        if self.kind == "helicopter":
            if self.sim.has_load:
                self._put_frozen_load()
            return
        # slung: the point load on the cable at angles (theta_c, phi_c) and their rates
        th_c, ph_c, thd, phd = x[9:13]
        hook_w = d.site_xpos[self.sim.hook_sid].copy()
        psi = x[8]
        rel = self._rel(th_c, ph_c, psi)
        # hook velocity from the helicopter's motion; the cable's angular motion on top (heading turns with r)
        r_fe = frames.euler_to_dcm(x[6], x[3], psi)
        v_cg_e = r_fe @ np.array([x[0], x[4], x[1]])
        omega_b = np.array([x[5], x[2], x[7]])
        v_hook_e = v_cg_e + r_fe @ np.cross(omega_b, np.asarray(self.sim.config.hook_position, float))
        psid = frames.euler_rates(x[6], x[3], x[5], x[2], x[7])[2]
        h = 1e-6
        rel_dot = (self._rel(th_c + h * thd, ph_c + h * phd, psi + h * psid)
                   - self._rel(th_c - h * thd, ph_c - h * phd, psi - h * psid)) / (2 * h)
        d.qpos[self.lq:self.lq + 3] = hook_w + frames.ned_to_world(rel) - m.body_pos[self.sim.load_bid]
        d.qvel[self.lv:self.lv + 3] = frames.ned_to_world(v_hook_e + rel_dot)

    def _rel(self, th_c, ph_c, psi):
        """Hook -> load, earth NED, for cable angles (HALAS eqs. 21-23 inverted) and heading psi."""
        tx, ty = math.tan(th_c), -math.tan(ph_c)
        z = self.length / math.sqrt(1.0 + tx * tx + ty * ty)
        xp, yp = z * tx, z * ty
        c, s = math.cos(psi), math.sin(psi)
        return np.array([c * xp - s * yp, s * xp + c * yp, z])

    def _put_frozen_load(self):
        """The load at its trim configuration relative to the hook, moving with the helicopter."""
        fs = self.sim.flight_state()
        r_fe = frames.euler_to_dcm(*fs.euler)
        # the trim left its sling model on the simulator (with the reference cable direction it used)
        self.sim._trim_sling.apply(self.tp.sling, np.asarray(fs.velocity_earth), self.tp.turn_rate, r_fe)

    def get(self, qpos, qvel) -> np.ndarray:
        m = self.m
        if self.kind == "full":
            dq = np.zeros(m.nv)
            mujoco.mj_differentiatePos(m, dq, 1.0, self.q0, qpos)
            return np.concatenate([dq, qvel])
        x9 = self._get_heli(qpos, qvel)
        if self.kind == "helicopter":
            return x9
        return np.concatenate([x9, self._cable(qpos, qvel)])

    def _cable(self, qpos, qvel) -> np.ndarray:
        """Cable angles (HALAS eqs. 21-23) and their rates, analytic in positions and velocities."""
        sd = self.scratch
        sd.qpos[:] = qpos
        sd.qvel[:] = qvel
        mujoco.mj_kinematics(self.m, sd)
        mujoco.mj_comPos(self.m, sd)
        sim = self.sim
        cg = sd.xpos[sim.hid]
        xc = frames.world_to_ned(sd.site_xpos[sim.attach_sid] - sd.site_xpos[sim.hook_sid])
        r_fe = frames.mj_xmat_to_dcm(sd.xmat[sim.hid])
        phi, theta, psi = frames.dcm_to_euler(r_fe)
        # velocities: hook = CG velocity + omega x (hook - CG); load from its slide joints
        omega_w = sd.xmat[sim.hid].reshape(3, 3) @ qvel[3:6]
        v_hook_w = qvel[0:3] + np.cross(omega_w, sd.site_xpos[sim.hook_sid] - cg)
        v_load_w = qvel[self.lv:self.lv + 3]
        xcd = frames.world_to_ned(v_load_w - v_hook_w)
        p, q, r = frames.flu_to_frd(qvel[3:6])
        psid = frames.euler_rates(phi, theta, p, q, r)[2]
        c, s = math.cos(psi), math.sin(psi)
        xp, yp, zp = c * xc[0] + s * xc[1], -s * xc[0] + c * xc[1], xc[2]
        # d/dt of the heading-frame components: R_psi xdot + Rdot_psi x
        xpd = c * xcd[0] + s * xcd[1] + psid * (-s * xc[0] + c * xc[1])
        ypd = -s * xcd[0] + c * xcd[1] + psid * (-c * xc[0] - s * xc[1])
        zpd = xcd[2]
        th_c = math.atan2(xp, zp)
        ph_c = -math.atan2(yp, zp)
        th_cd = (zp * xpd - xp * zpd) / (xp * xp + zp * zp)
        ph_cd = -(zp * ypd - yp * zpd) / (yp * yp + zp * zp)
        return np.array([th_c, ph_c, th_cd, ph_cd])

    # -- the state derivative along the MuJoCo flow
    def xdot(self, x, u) -> np.ndarray:
        m, d = self.m, self.d
        self.sim.set_controls(u, check=False)
        self.put(x)
        mujoco.mj_forward(m, d)
        q, v, a = d.qpos.copy(), d.qvel.copy(), d.qacc.copy()
        tau = 1e-5
        qp, qm = q.copy(), q.copy()
        mujoco.mj_integratePos(m, qp, v, tau)
        mujoco.mj_integratePos(m, qm, v, -tau)
        return (self.get(qp, v + tau * a) - self.get(qm, v - tau * a)) / (2 * tau)


def linearize(sim: Simulator, tp: TrimPoint, *, model: str = "helicopter", freeze_rotor: bool = False,
              freeze_load: bool = False, eps: float = 1e-5) -> LinearModel:
    """Linearise ``sim`` about the trim point ``tp`` (from :func:`slung_mj.trim.trim`).

    Returns the continuous-time A, B for the state set ``model`` (see the module docstring).
    Leaves the simulator at the trim state.
    """
    if model not in MODELS:
        raise ValueError(f"model = {model!r}: allowed {', '.join(MODELS)}")
    maps = _Maps(sim, tp, model, freeze_load)
    u0 = np.array(tp.controls.as_tuple())
    x0 = maps.x0()
    if freeze_rotor:
        sim.freeze_aero(True)
    try:
        n = len(x0)
        A = np.zeros((n, n))
        B = np.zeros((n, 4))
        for j in range(n):
            dx = np.zeros(n)
            dx[j] = eps
            A[:, j] = (maps.xdot(x0 + dx, u0) - maps.xdot(x0 - dx, u0)) / (2 * eps)
        for j in range(4):
            du = np.zeros(4)
            du[j] = eps
            B[:, j] = (maps.xdot(x0, u0 + du) - maps.xdot(x0, u0 - du)) / (2 * eps)
    finally:
        if freeze_rotor:
            sim.freeze_aero(False)
        maps.put(x0)
        sim.set_controls(u0, check=False)
        mujoco.mj_forward(sim.model, sim.data)
    if model == "full":
        states = tuple(f"dq{i}" for i in range(sim.model.nv)) + tuple(f"v{i}" for i in range(sim.model.nv))
        groups = _full_groups(sim)
    else:
        states = STATES if model == "helicopter" else SLUNG_STATES
        groups = {}
    cfg = sim.config
    pend = None
    if sim.has_load:
        length = cfg.sling.length + (cfg.load.size[2] / 2 if cfg.load.kind == "box" else 0.0)
        pend = math.sqrt(cfg.environment.gravity / length)
    return LinearModel(A, B, states, CONTROLS, model, tp, x0, u0, groups, pend)


def _full_groups(sim: Simulator) -> dict[int, str]:
    """Physical role of each DOF of the full model: helicopter axes, load motion, chain bend and stretch."""
    m = sim.model
    roles = {}
    for j in range(m.njnt):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) or ""
        adr = m.jnt_dofadr[j]
        jt = m.jnt_type[j]
        if j == 0 and jt == mujoco.mjtJoint.mjJNT_FREE:
            for k, role in enumerate(("x", "y", "z", "roll", "pitch", "yaw")):
                roles[adr + k] = role
        elif name.startswith("load_") and jt == mujoco.mjtJoint.mjJNT_SLIDE:
            roles[adr] = {"load_x": "load_x", "load_y": "load_y", "load_z": "load_z"}[name]
        elif name == "load" and jt == mujoco.mjtJoint.mjJNT_FREE:
            for k, role in enumerate(("load_x", "load_y", "load_z", "load_rot_x", "load_rot_y", "load_rot_z")):
                roles[adr + k] = role
        elif name.endswith("_bend"):
            roles[adr] = "bend_x"
            roles[adr + 1] = "bend_y"
            roles[adr + 2] = "bend_twist"
        elif name.endswith("_stretch"):
            roles[adr] = "stretch"
        elif name == "load_swing":
            for k, role in enumerate(("load_rot_x", "load_rot_y", "load_rot_z")):
                roles[adr + k] = role
    nv = m.nv
    return {i: roles.get(i, "other") for i in range(nv)} | {nv + i: roles.get(i, "other") for i in range(nv)}


def helicopter_linear_model(sim: Simulator, *, position=(0.0, 0.0, -30.0), step: float = 1e-5) -> LinearModel:
    """The 9-state model about the simulator's current hover trim (kept for the first API)."""
    fs = sim.flight_state()
    from ..trim import trim

    tp = trim(sim, airspeed=0.0, psi=fs.euler[2], position=position)
    return linearize(sim, tp, model="helicopter", eps=step)
