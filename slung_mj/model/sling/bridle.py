"""A bridle: 2 or 4 legs from an apex (or straight from the hook) to points on a box, on one hook or two in tandem.

The rigging (``sling.legs = 2 | 4``, ``hook.count = 1 | 2``):

* **Hooks.** One hook (``hook.position``), or two in tandem, fore and aft (``hook.positions``, CH-47 style): the
  first half of the legs (the fore attach points, in the default order) hang from the fore hook, the rest from
  the aft one.  With two hooks the ``hook`` site stays at ``hook.position``, between them: the cable angles and
  ``hook_x/y/z`` are measured from it.
* **Main line.** ``sling.length > 0``: under each hook a main line of that length to an apex, the master link
  where that hook's legs meet (a body of ``sling.apex_mass`` on three slide joints: a tendon cannot branch, so
  the legs need a point to start from).  ``sling.length = 0``: the legs start at the hook.
* **Legs.** Each leg a tendon of ``sling.leg_length`` to its attach point on the box (``load.attach_points``,
  load body FRD; default the top corners for 4 legs, the top edges' midpoints of the ends for 2).

Every line is a tendon of the sling's kind: ``rigid`` (a length limit, as
:class:`~slung_mj.model.sling.tendon.RigidSling`'s) or ``elastic`` (HALAS eqs. 14-20, each line's own
``c = EA / L`` and ``d = 2 D sqrt(c m)`` with m its share of the load, :class:`ElasticSling`'s law).  A line
meets the hook, the apex and the load at points, so no line carries a moment: the load's yaw stiffness is the
bridle's geometry alone (legs meeting at one apex give none; two hooks with one leg each, a bifilar
pendulum's, ``m g a b / h``; two legs from each hook lock the yaw but for the legs' stretch), never an extra
spring, and ``load.swivel`` and the Heli-Dyn+ eq. 14 spring do not apply.

Trim unknowns: the load's CG relative to the ``hook`` site (NED), its pitch and roll in heading axes (its yaw
is the helicopter's heading: neutral under one apex, the symmetric equilibrium under two hooks), and each
apex's position relative to the ``hook`` site.  An elastic bridle has the full MuJoCo linear model (the
load's six DOFs and each apex's three); a rigid one has none (its limits are constraints too stiff to
difference), as a rigid single rope with a box.

Compiled twin: the rigid bridle's force is MuJoCo's limit, and the load's motion its free joint, which the
``tendon`` kernel of ``_hotpath.c`` reads; ``_hotpath.c`` repeats ElasticBridle.apply expression by expression
(REST_LINES, reading its ``_rope`` array), so a change there is made here too, or ``tests/model/test_hotpath.py``
fails.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from ... import frames
from ...config import Config, ConfigError
from .. import names
from ..helicopter import frd_to_flu
from ..load import LoadModel
from .tendon import TendonSling

__all__ = ["BridleSling", "RigidBridle", "ElasticBridle", "make_bridle"]

#: MuJoCo body FLU <-> FRD: y and z change sign
_FLIP = np.array([1.0, -1.0, -1.0])


class BridleSling(TendonSling):
    """What the rigid and the elastic bridle share: the hooks, apexes, lines, hanging, trim and readers."""

    def __init__(self, config: Config, load: LoadModel):
        super().__init__(config, load)
        sl = config.sling
        self.hooks_frd = tuple(tuple(float(v) for v in h) for h in config.hook_positions)
        self.tandem = len(self.hooks_frd) > 1
        self.attach_frd = config.load.attach_points_frd(sl.legs)
        per = sl.legs // len(self.hooks_frd)
        #: the hook of each leg (fore first)
        self.leg_hook = tuple(i // per for i in range(sl.legs))
        self.main = sl.length > 0
        self.n_main = len(self.hooks_frd) if self.main else 0
        self.mass = sl.apex_mass * self.n_main
        #: (tendon name, rest length [m], hook index): main lines, then legs (each one's share of the load's mass,
        #: which its damping follows, is ElasticBridle.load_mass_changed's)
        self.lines = tuple([(names.MAIN_LINE.format(i=h), sl.length, h) for h in range(self.n_main)]
                           + [(names.LEG.format(i=i), sl.leg_length, self.leg_hook[i]) for i in range(sl.legs)])
        self.trim_size = 5 + 3 * self.n_main
        self._tids = np.zeros(0, dtype=int)
        self._hook_sids: list[int] = []
        self._apex: list[tuple[int, int, int]] = []  # (body id, qpos address, qvel address)
        self._ends: list[tuple[int, int]] = []  # each line's (top site, bottom site)

    # ------------------------------------------------------------------ names

    def _hook_site(self, h: int) -> str:
        p = self.prefixes.helicopter
        return p + (names.HOOK_TANDEM.format(i=h) if self.tandem else names.HOOK)

    def _top_site(self, k: int) -> str:
        """The site at the top of line ``k``: its hook (a main line, or a leg without one), or its apex."""
        name, _, h = self.lines[k]
        if k < self.n_main or not self.main:
            return self._hook_site(h)
        return self.prefixes.sling + names.APEX.format(i=h)

    def _bottom_site(self, k: int) -> str:
        if k < self.n_main:
            return self.prefixes.sling + names.APEX.format(i=self.lines[k][2])
        return self.prefixes.load + names.LEG_ATTACH.format(i=k - self.n_main)

    # ------------------------------------------------------------------ MJCF

    def hang_offset(self) -> np.ndarray:
        """Where the load's CG hangs at rest below a level helicopter, relative to the ``hook`` site in heading
        axes (x forward, y right, z down) [m], each line stretched by its share of the weight: below the
        centroid of the hooks, as high as the tightest leg allows."""
        g = self.config.environment.gravity
        ref = np.array(self.config.hook_position)
        hooks = np.array(self.hooks_frd) - ref
        centre = hooks.mean(axis=0)
        m_l = self.load.mass
        depth = -math.inf
        for i, a in enumerate(self.attach_frd):
            h = self.leg_hook[i]
            top = hooks[h].copy()
            if self.main:  # the main line holds its share of the load and the apex
                top[2] += self._main_drop(h)
            rho = float(np.hypot(top[0] - centre[0] - a[0], top[1] - centre[1] - a[1]))
            k = self.n_main + i
            length = self.lines[k][1]
            if rho >= length:
                raise ConfigError(f"sling.leg_length = {length:g} m cannot reach load.attach_points[{i}], "
                                  f"{rho:.2f} m sideways from its {'apex' if self.main else 'hook'}; allowed: a "
                                  f"leg longer than {rho:.2f} m, or attach points nearer the hook")
            # the leg's tension: its share of the weight over its cosine (the stretch, once)
            vert = math.sqrt(length * length - rho * rho)
            tension = m_l * g / len(self.attach_frd) * length / vert
            length += self._stretch(k, tension)
            vert = math.sqrt(length * length - rho * rho)
            depth = max(depth, top[2] + vert - a[2])
        return np.array([centre[0], centre[1], depth])

    def hang_drop(self) -> float:
        """Height of the ``hook`` site above the load's top-centre site (``load_attach``) at rest [m]."""
        return self.pendulum_length() - self.load.attach_height

    def pendulum_length(self) -> float:
        return float(self.hang_offset()[2])

    def _main_drop(self, h: int, tension: float | None = None) -> float:
        """Main line ``h``'s length [m], stretched by ``tension`` [N] (None: its share of the load's weight and its
        apex's, as it hangs)."""
        if tension is None:
            tension = (self.load.mass / len(self.hooks_frd) + self.sling.apex_mass) * self.config.environment.gravity
        return self.sling.length + self._stretch(h, tension)

    def _stretch(self, k: int, tension: float) -> float:
        """Stretch of line ``k`` under ``tension`` [N] (0: rigid)."""
        return 0.0

    def add_to_spec(self, spec: mujoco.MjSpec, hook_world: np.ndarray) -> None:
        p = self.prefixes
        heli = spec.body(p.helicopter + names.HELICOPTER)
        if self.tandem:
            for h, pos in enumerate(self.hooks_frd):
                heli.add_site(name=self._hook_site(h), pos=frd_to_flu(pos), size=[0.05, 0, 0])
        ref = np.array(self.config.hook_position)
        off = self.hang_offset()
        body = spec.worldbody.add_body(name=p.load + names.LOAD, pos=list(hook_world + _FLIP * off))
        self.load.add_free_joints(body)
        self.load.add_geoms(body)
        for i, a in enumerate(self.attach_frd):
            body.add_site(name=p.load + names.LEG_ATTACH.format(i=i), pos=frd_to_flu(a), size=[0.04, 0, 0])
        for h in range(self.n_main):
            at = hook_world + _FLIP * (np.array(self.hooks_frd[h]) - ref) - [0.0, 0.0, self.sling.length]
            apex = spec.worldbody.add_body(name=p.sling + names.APEX.format(i=h), pos=list(at))
            for axis, a in (((1, 0, 0), "x"), ((0, 1, 0), "y"), ((0, 0, 1), "z")):
                apex.add_joint(name=p.sling + names.APEX_SLIDE.format(i=h, axis=a), type=mujoco.mjtJoint.mjJNT_SLIDE,
                               axis=list(axis))
            m = self.sling.apex_mass
            r = 0.08
            apex.add_geom(name=p.sling + names.APEX.format(i=h), type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0],
                          material=names.MATERIAL_ROPE, group=names.GROUP_SLUNG, contype=0, conaffinity=0, density=0)
            apex.mass = m
            apex.inertia = [0.4 * m * r * r] * 3
            apex.explicitinertial = True
            apex.add_site(name=p.sling + names.APEX.format(i=h), size=[0.04, 0, 0])
        for k, (name, length, _) in enumerate(self.lines):
            ten = spec.add_tendon(name=p.sling + name, width=max(self.sling.diameter / 2, 0.03),
                                  material=names.MATERIAL_ROPE, group=names.GROUP_SLUNG)
            ten.wrap_site(self._top_site(k))
            ten.wrap_site(self._bottom_site(k))
            self._add_line_tension(spec, ten, length)

    def _add_line_tension(self, spec: mujoco.MjSpec, tendon, length: float) -> None:  # pragma: no cover
        raise NotImplementedError

    def bind(self, model: mujoco.MjModel) -> None:
        # SlingBase's ids (helicopter, hook, the load's top-centre site), not TendonSling's one tendon
        super(TendonSling, self).bind(model)
        p = self.prefixes
        self._tids = np.array([model.tendon(p.sling + name).id for name, *_ in self.lines], dtype=int)
        self._hook_sids = [model.site(self._hook_site(h)).id for h in range(len(self.hooks_frd))]
        self._ends = [(model.site(self._top_site(k)).id, model.site(self._bottom_site(k)).id)
                      for k in range(len(self.lines))]
        self._apex = []
        for h in range(self.n_main):
            bid = model.body(p.sling + names.APEX.format(i=h)).id
            self._apex.append((bid, int(model.jnt_qposadr[model.body_jntadr[bid]]), int(model.body_dofadr[bid])))
        lb = self.load.bid
        self.qadr = int(model.jnt_qposadr[model.body_jntadr[lb]])
        self.vadr = int(model.body_dofadr[lb])

    # ------------------------------------------------------------------ tensions and forces

    def line_tensions(self, data: mujoco.MjData) -> np.ndarray:  # pragma: no cover - interface
        """Tension in each line, main lines first, then the legs [N], shape (lines,)."""
        raise NotImplementedError

    def segment_tensions(self, data: mujoco.MjData) -> np.ndarray:
        return self.line_tensions(data)

    def leg_tensions(self, data: mujoco.MjData) -> np.ndarray:
        """Tension in each leg [N], shape (legs,)."""
        return self.line_tensions(data)[self.n_main:]

    def hook_forces(self, data: mujoco.MjData) -> np.ndarray:
        """Force of the lines on each hook, MuJoCo world [N], shape (hooks, 3): along each line at the hook."""
        t = self.line_tensions(data)
        out = np.zeros((len(self.hooks_frd), 3))
        x = data.site_xpos
        for k, (top, bottom) in enumerate(self._ends):
            if k < self.n_main or not self.main:
                vec = x[bottom] - x[top]
                n = float(np.linalg.norm(vec))
                if n > 0:
                    out[self.lines[k][2]] += t[k] * vec / n
        return out

    def hook_force(self, data: mujoco.MjData) -> np.ndarray:
        return self.hook_forces(data).sum(axis=0)

    def tension(self, data: mujoco.MjData) -> float:
        """The force on the hook(s) [N]: the magnitude of the lines' resultant there (their sum's)."""
        return float(np.linalg.norm(self.hook_force(data)))

    def points(self, data: mujoco.MjData) -> list:
        # the bridle's axis from the hook site: through the apex under one hook (its legs are leg_points)
        return [data.site_xpos[self._ends[0][1]].copy()] if self.main and not self.tandem else []

    def leg_points(self, data: mujoco.MjData) -> np.ndarray:
        """Every line of the bridle as its two ends, top first, MuJoCo world [m], shape (lines, 2, 3)."""
        x = data.site_xpos
        return np.array([(x[top], x[bottom]) for top, bottom in self._ends])

    def static_stretch(self) -> float:
        return self.hang_drop() - self.sling.length

    def dof_roles(self, model: mujoco.MjModel) -> dict[int, str]:
        # the box's rotations are its rocking on the legs (slung_mj.analysis.modes: load pitch, roll, yaw), not
        # the swing of a box about one rope's attachment
        va = self.vadr
        roles = {va: "load_x", va + 1: "load_y", va + 2: "load_z", va + 3: "bridle_roll", va + 4: "bridle_pitch",
                 va + 5: "bridle_yaw"}
        for _, _, va in self._apex:
            roles |= {va: "apex_x", va + 1: "apex_y", va + 2: "apex_z"}
        return roles

    def check_linear_model(self, model: str) -> None:
        if model not in self.linear_models:
            raise ValueError(f"model {model!r} is not available for a {self.kind} bridle "
                             f"({self.sling.legs} legs): allowed helicopter (with the load frozen)"
                             + ("" if self.linear_models else "; an elastic bridle (sling.kind = elastic) has "
                                "model 'full'") + "".join(f", {m}" for m in self.linear_models))

    # ------------------------------------------------------------------ hanging

    def hang(self, data: mujoco.MjData, hook_world: np.ndarray, v_hook_world: np.ndarray, r_fe: np.ndarray,
             rates_frd: np.ndarray, *, exact: bool = True) -> None:
        m, d = self.model, data
        psi = frames.dcm_to_euler(r_fe)[2]
        r_psi = frames.euler_to_dcm(0.0, 0.0, psi)
        cg = hook_world + frames.ned_to_world(r_psi @ self.hang_offset())
        d.qpos[self.qadr:self.qadr + 3] = cg
        d.qpos[self.qadr + 3:self.qadr + 7] = frames.dcm_to_mj_quat(r_psi)
        d.qvel[self.vadr:self.vadr + 3] = v_hook_world
        d.qvel[self.vadr + 3:self.vadr + 6] = 0.0
        for h, (bid, qa, va) in enumerate(self._apex):
            at = d.site_xpos[self._hook_sids[h]] - [0.0, 0.0, self._main_drop(h)]
            d.qpos[qa:qa + 3] = at - m.body_pos[bid]
            d.qvel[va:va + 3] = v_hook_world
        if exact:
            self._settle(data)

    def _settle(self, data: mujoco.MjData) -> None:
        """Lower the load, and move the apexes, until their accelerations vanish (the load's vertical one, the
        apexes' all three; scipy's root, on ``mj_forward``): the analytic hang's stretches are one iteration's,
        a rigid line's force needs it inside its soft limit, and two hooks' main lines splay where the legs
        pull their apexes sideways."""
        from scipy.optimize import root  # here, not at import: only a bridle's trim needs it

        m, d = self.model, data
        qs = [self.qadr + 2] + [qa + k for _, qa, _ in self._apex for k in range(3)]
        vs = [self.vadr + 2] + [va + k for _, _, va in self._apex for k in range(3)]
        z0 = d.qpos[qs].copy()

        def acc(dz):
            d.qpos[qs] = z0 - dz
            mujoco.mj_forward(m, d)
            return d.qacc[vs].copy()

        sol = root(acc, np.full(len(qs), 1e-4), method="hybr", options={"xtol": 1e-12})
        acc(sol.x)

    def swing(self, data: mujoco.MjData, rotation_ned: np.ndarray) -> None:
        """Turn the load and the apexes about the ``hook`` site by ``rotation_ned`` (earth NED, (3, 3)), every
        line's length kept (an initial swing); positions only (``mj_forward`` after).

        Raises:
            ConfigError: a tandem bridle (two hooks, a closed loop: it starts from rest)."""
        if self.tandem:
            raise ConfigError("hook.count = 2: an initial swing turns the load about one hook; a bridle on two "
                              "hooks (a closed loop) starts from rest (hook.count = 1)")
        m, d = self.model, data
        mujoco.mj_kinematics(m, d)
        hook = d.site_xpos[self.hook_sid].copy()
        flip = np.diag(_FLIP)
        r_w = flip @ rotation_ned @ flip  # the same rotation in MuJoCo's world axes

        def turned(p):
            return hook + r_w @ (p - hook)

        d.qpos[self.qadr:self.qadr + 3] = turned(d.qpos[self.qadr:self.qadr + 3].copy())
        q_r, q = np.zeros(4), np.zeros(4)
        mujoco.mju_mat2Quat(q_r, r_w.reshape(-1))
        mujoco.mju_mulQuat(q, q_r, d.qpos[self.qadr + 3:self.qadr + 7].copy())
        d.qpos[self.qadr + 3:self.qadr + 7] = q
        for bid, qa, _ in self._apex:
            d.qpos[qa:qa + 3] = turned(d.xpos[bid].copy()) - m.body_pos[bid]

    # ------------------------------------------------------------------ trim

    def trim_guess(self, v_e: np.ndarray, turn_rate: float, psi: float) -> tuple[np.ndarray, np.ndarray]:
        f = self.cable_force(v_e, turn_rate)
        direction = f / float(np.linalg.norm(f))  # from the hook towards the load, NED
        r_psi = frames.euler_to_dcm(0.0, 0.0, psi)
        off = self.hang_offset()
        cg = r_psi @ np.array([off[0], off[1], 0.0]) + direction * off[2]
        cp, sp = math.cos(psi), math.sin(psi)
        dx, dy, dz = cp * direction[0] + sp * direction[1], -sp * direction[0] + cp * direction[1], direction[2]
        # one apex: the taut bridle swings as a rigid pyramid, the box tilted with the line; two hooks: the legs
        # swing as a parallelogram fore and aft, the box parallel to the hooks' line
        pitch = 0.0 if self.tandem else math.atan2(dx, dz)
        out = [*cg, pitch, -math.asin(max(-1.0, min(1.0, dy)))]
        ref = np.array(self.config.hook_position)
        # each main line stretched by its share of the cable force and its apex's weight, as the hang's offset
        # has the legs: at its rest length a line pulls nothing, and the solver starts from a slack line
        share = float(np.linalg.norm(f)) / max(self.n_main, 1) + self.sling.apex_mass * self.config.environment.gravity
        for h in range(self.n_main):
            out += list(r_psi @ (np.array(self.hooks_frd[h]) - ref) + direction * self._main_drop(h, share))
        return np.array(out), direction

    def trim_apply(self, data: mujoco.MjData, x: np.ndarray, reference: np.ndarray, v_e_cg: np.ndarray,
                   turn_rate: float, r_fe: np.ndarray) -> None:
        """``x``: the load's CG relative to the ``hook`` site, earth NED [m]; its pitch (under two hooks: relative
        to the helicopter's) and roll in heading axes [rad]; each apex relative to the ``hook`` site, earth NED
        [m]."""
        m, d = self.model, data
        mujoco.mj_kinematics(m, d)
        omega_e = np.array([0.0, 0.0, turn_rate])
        cg_w = d.xpos[self.hid].copy()
        hook_w = d.site_xpos[self.hook_sid].copy()
        _, theta, psi = frames.dcm_to_euler(r_fe)
        # two hooks hold the box level with the line between them: its pitch relative to the helicopter's
        r_box = frames.euler_to_dcm(x[4], x[3] + (theta if self.tandem else 0.0), psi)
        cg_l = hook_w + frames.ned_to_world(x[0:3])
        d.qpos[self.qadr:self.qadr + 3] = cg_l
        d.qpos[self.qadr + 3:self.qadr + 7] = frames.dcm_to_mj_quat(r_box)
        v = v_e_cg + np.cross(omega_e, frames.world_to_ned(cg_l - cg_w))
        d.qvel[self.vadr:self.vadr + 3] = frames.ned_to_world(v)
        d.qvel[self.vadr + 3:self.vadr + 6] = frames.frd_to_flu(r_box.T @ omega_e)
        for h, (bid, qa, va) in enumerate(self._apex):
            at = hook_w + frames.ned_to_world(x[5 + 3 * h:8 + 3 * h])
            d.qpos[qa:qa + 3] = at - m.body_pos[bid]
            v = v_e_cg + np.cross(omega_e, frames.world_to_ned(at - cg_w))
            d.qvel[va:va + 3] = frames.ned_to_world(v)

    def trim_residual(self, data: mujoco.MjData, turn_rate: float) -> np.ndarray:
        """The load and the apexes move with the helicopter (their co-rotating centripetal accelerations), the
        load's pitch and roll steady."""
        d = data
        omega_e = np.array([0.0, 0.0, turn_rate])
        out = []
        # an apex's residual as the force on it over the load's mass: its own acceleration, of a light body between
        # stiff lines, would swamp the load's in the solver's norm
        scale = self.sling.apex_mass / self.load.mass
        for va in [self.vadr] + [va for _, _, va in self._apex]:
            v = frames.world_to_ned(d.qvel[va:va + 3])
            a = frames.world_to_ned(d.qacc[va:va + 3]) - np.cross(omega_e, v)
            if va == self.vadr:
                out += [a, d.qacc[va + 3:va + 5]]
            else:
                out.append(a * scale)
        return np.concatenate(out)

    def trim_hint(self) -> str | None:
        if self.kind == "rigid" and self.tandem:
            return ("a rigid bridle on two hooks is a closed loop of stiff one-sided limits, which the trim's "
                    "Newton steps cannot follow in forward flight; use sling.kind = elastic")
        return None

    def _guess_length(self, tension: float) -> float:  # pragma: no cover - trim_guess is its own
        return self.sling.length


class RigidBridle(BridleSling):
    """A bridle of inextensible, tension-only lines (``sling.kind = rigid``): each a length limit."""

    kind = "rigid"
    compiled = "tendon"  # no force of its own (MuJoCo's limits); the load's motion from its free joint

    def __init__(self, config: Config, load: LoadModel):
        super().__init__(config, load)
        self.linear_models = ()
        self._limit_adrs = np.zeros(0, dtype=int)

    def _add_line_tension(self, spec: mujoco.MjSpec, ten, length: float) -> None:
        # as RigidSling's: a stiff, critically damped limit, active from 2 mm before the length
        ten.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        ten.range = [0.0, length]
        ten.solref_limit = [max(2 * spec.option.timestep, 0.004), 1.0]
        ten.solimp_limit = [0.99, 0.999, 0.001, 0.5, 2]
        ten.margin = 0.002
        spec.add_sensor(name=names.TENDON_LIMIT_SENSOR.format(tendon=ten.name),
                        type=mujoco.mjtSensor.mjSENS_TENDONLIMITFRC, objtype=mujoco.mjtObj.mjOBJ_TENDON,
                        objname=ten.name)

    def bind(self, model: mujoco.MjModel) -> None:
        super().bind(model)
        p = self.prefixes.sling
        self._limit_adrs = np.array([int(model.sensor(names.TENDON_LIMIT_SENSOR.format(tendon=p + name)).adr[0])
                                     for name, *_ in self.lines], dtype=int)

    def line_tensions(self, data: mujoco.MjData) -> np.ndarray:
        return np.abs(data.sensordata[self._limit_adrs])


class ElasticBridle(BridleSling):
    """A bridle of HALAS spring-damper lines, tension only (``sling.kind = elastic``)."""

    kind = "elastic"
    linear_models = ("full",)
    callback_force = True
    compiled = "lines"  # apply's tensions from the _rope array; the load's motion from its free joint

    def __init__(self, config: Config, load: LoadModel):
        super().__init__(config, load)
        sl = config.sling
        n = len(self.lines)
        #: each line's (L0, then c, then d), one array, as the compiled callback reads it (REST_LINES); _L0, _c
        #: and _d are views of it
        self._rope = np.zeros(3 * n)
        self._L0, self._c, self._d = self._rope[:n], self._rope[n:2 * n], self._rope[2 * n:]
        self._L0[:] = [length for _, length, _ in self.lines]
        self._c[:] = sl.axial_stiffness / self._L0  # HALAS eq. 17, each line its own
        self.load_mass_changed()  # d: eq. 18 on each line's share of the load's mass
        self._ctrl = np.zeros(0, dtype=int)
        self.ctrl_adr = -1

    def _main_drop(self, h: int, tension: float | None = None) -> float:
        """Main line ``h``'s length [m], stretched by ``tension`` [N] (None: its share of the load's weight and its
        apex's, as it hangs)."""
        if tension is None:
            tension = (self.load.mass / len(self.hooks_frd) + self.sling.apex_mass) * self.config.environment.gravity
        return self.sling.length + self._stretch(h, tension)

    def _stretch(self, k: int, tension: float) -> float:
        return tension / float(self._c[k])

    def _add_line_tension(self, spec: mujoco.MjSpec, ten, length: float) -> None:
        spec.add_actuator(name=names.TENDON_ACTUATOR.format(tendon=ten.name), trntype=mujoco.mjtTrn.mjTRN_TENDON,
                          target=ten.name, gear=[-1, 0, 0, 0, 0, 0])

    def bind(self, model: mujoco.MjModel) -> None:
        super().bind(model)
        p = self.prefixes.sling
        self._ctrl = np.array([model.actuator(names.TENDON_ACTUATOR.format(tendon=p + name)).id
                               for name, *_ in self.lines], dtype=int)
        # the compiled callback walks the lines from the first tendon and actuator (add_to_spec adds them in order)
        n = len(self.lines)
        if list(self._tids) != list(range(self._tids[0], self._tids[0] + n)) or \
                list(self._ctrl) != list(range(self._ctrl[0], self._ctrl[0] + n)):  # pragma: no cover - by design
            raise ValueError(f"the bridle's tendons {list(self._tids)} and actuators {list(self._ctrl)} must each be "
                             "consecutive")
        self.tid, self.ctrl_adr = int(self._tids[0]), int(self._ctrl[0])

    def timestep(self, base: float) -> float:
        """The configured step, or the largest divisor of it that resolves the stiffest part twice over: an
        apex between its lines (sqrt(sum c / m_apex)), the load on its legs (bounce and rotation)."""
        omega = 0.0
        legs = self._c[self.n_main:]
        if self.main:
            per = len(legs) // self.n_main
            omega = math.sqrt((float(self._c[0]) + float(legs[:per].sum())) / self.sling.apex_mass)
        m = self.load.mass
        lx, ly, lz = self.load.size
        i_min = m / 12 * min(ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2)
        arm2 = max(float(np.dot(a, a)) for a in self.attach_frd)
        omega = max(omega, math.sqrt(float(legs.sum()) / m), math.sqrt(float(legs.sum()) * arm2 / i_min))
        h_max = 1.0 / omega  # half the explicit limit 2 / omega
        return base / max(1, math.ceil(base / h_max - 1e-9))

    def apply(self, data: mujoco.MjData) -> None:
        # HALAS eqs. 14-20 on each line: F = c dL + d dL_dot while stretched, and a rope cannot push
        dl = data.ten_length[self._tids] - self._L0
        t = self._c * dl + self._d * data.ten_velocity[self._tids]
        data.ctrl[self._ctrl] = np.where((dl > 0.0) & (t > 0.0), t, 0.0)

    def line_tensions(self, data: mujoco.MjData) -> np.ndarray:
        return np.array(data.ctrl[self._ctrl], dtype=float)

    def load_mass_changed(self) -> None:
        # HALAS eq. 18 on each line's share of the load's mass (a main line its hook's, a leg its own), in place
        sl = self.sling
        n = len(self.hooks_frd)
        shares = [self.load.mass / n] * self.n_main + [self.load.mass / sl.legs] * sl.legs
        self._d[:] = [2.0 * sl.damping_ratio * math.sqrt(c * max(s, 1e-9)) for c, s in zip(self._c, shares,
                                                                                            strict=True)]


def make_bridle(config: Config, load: LoadModel) -> BridleSling:
    """The bridle of ``config`` (``sling.legs > 1``) of its kind, rigid or elastic."""
    return {"rigid": RigidBridle, "elastic": ElasticBridle}[config.sling.kind](config, load)
