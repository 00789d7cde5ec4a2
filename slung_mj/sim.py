"""The Simulator: MjModel + MjData + the rotor/aero force callback + flight-mechanics accessors.

The force callback
------------------
MuJoCo's ``mjcb_control`` hook is process-global.  slung-mj installs one
dispatcher that looks the :class:`Simulator` up by its ``MjData`` (a registry of
weak references), so any number of simulators live in one process without
sharing state; an ``MjData`` that no simulator owns passes through to
whatever callback was installed before.  The hook runs inside every
``mj_forward``/``mj_step`` after positions and velocities are computed and
before actuation, so the rotor forces are always those of the current state:
``mj_step`` with any integrator (RK4 calls it at every stage),
``mjd_transitionFD`` and a hand-written finite difference all see the rotor
forces' dependence on the state.

Each call computes, in plain floats:
main rotor (6 hub actuators, shaft axes), tail rotor (thrust, torque),
fuselage + surfaces (6 CG actuators, FRD), the elastic sling tension (tendon
actuator), and load drag and swivel torque (``xfrc_applied``).
"""
from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import mujoco
import numpy as np

from . import frames
from .aero.airframe import AirframeAero
from .aero.rotor import MainRotorModel, TailRotorModel
from .build import NAMES, build_model
from .config import Config, ConfigError

# ----------------------------------------------------------------------------- callback registry

_REGISTRY: "weakref.WeakValueDictionary[int, Simulator]" = weakref.WeakValueDictionary()
_PREVIOUS_CALLBACK = None


def _dispatch(m, d):
    sim = _REGISTRY.get(id(d))
    if sim is not None and sim.data is d:
        sim._apply_forces()
    elif _PREVIOUS_CALLBACK is not None:
        _PREVIOUS_CALLBACK(m, d)


def _install_dispatcher() -> None:
    global _PREVIOUS_CALLBACK
    current = mujoco.get_mjcb_control()
    if current is _dispatch:
        return
    _PREVIOUS_CALLBACK = current
    mujoco.set_mjcb_control(_dispatch)


# ----------------------------------------------------------------------------- data types


@dataclass(frozen=True)
class PilotControls:
    """The four pilot controls [rad of blade pitch] (Padfield's signs).

    theta_0: main-rotor collective; theta_1s: longitudinal cyclic (positive
    tilts the disc aft, nose up); theta_1c: lateral cyclic (positive tilts the
    disc to the retreating side: left for an anticlockwise rotor);
    theta_0t: tail-rotor collective (positive = thrust to starboard).
    """

    theta_0: float = 0.0
    theta_1s: float = 0.0
    theta_1c: float = 0.0
    theta_0t: float = 0.0

    def as_tuple(self) -> tuple[float, float, float, float]:
        return (self.theta_0, self.theta_1s, self.theta_1c, self.theta_0t)


CONTROL_NAMES = ("theta_0", "theta_1s", "theta_1c", "theta_0t")


@dataclass(frozen=True)
class FlightState:
    """Flight-mechanics state at one instant.  SI; body axes FRD, earth axes NED, Euler 3-2-1."""

    t: float
    position: tuple[float, float, float]  # CG, earth NED [m]
    euler: tuple[float, float, float]  # (phi, theta, psi) [rad]
    velocity_body: tuple[float, float, float]  # (u, v, w) inertial velocity, body FRD [m/s]
    rates: tuple[float, float, float]  # (p, q, r), body FRD [rad/s]
    velocity_earth: tuple[float, float, float]  # NED [m/s]
    airspeed_body: tuple[float, float, float]  # velocity relative to the air, body FRD [m/s]

    @property
    def altitude(self) -> float:
        return -self.position[2]

    @property
    def airspeed(self) -> float:
        return math.sqrt(sum(c * c for c in self.airspeed_body))


@dataclass(frozen=True)
class SlingState:
    """Sling and load at one instant (NaN fields when there is no load)."""

    tension: float  # [N], hook end
    length: float  # hook-to-load-attachment distance [m] (HALAS eq. 13)
    cable_angle_long: float  # theta_C [rad], HALAS eq. 22 (load forward of the hook > 0)
    cable_angle_lat: float  # phi_C [rad], HALAS eq. 23 (load to starboard < 0)
    load_position: tuple[float, float, float]  # load CG, earth NED [m]
    load_velocity: tuple[float, float, float]  # NED [m/s]
    hook_position: tuple[float, float, float]  # NED [m]


@dataclass(frozen=True)
class RotorState:
    """Main- and tail-rotor quantities from the last force evaluation."""

    thrust: float  # [N]
    thrust_coefficient: float  # C_T [-]
    inflow_ratio: float  # lambda_0 [-]
    induced_velocity: float  # [m/s]
    beta_0: float  # coning [rad]
    beta_1c: float  # longitudinal flapping, + forward [rad] (shaft axes)
    beta_1s: float  # lateral flapping [rad]
    advance_ratio: float  # mu [-]
    power: float  # main-rotor shaft power [W]
    induced_power: float  # [W]
    profile_power: float  # [W]
    torque: float  # [N m]
    tail_thrust: float  # [N]
    tail_power: float  # [W]
    vortex_ring: bool


# ----------------------------------------------------------------------------- simulator


class Simulator:
    """One helicopter-sling-load simulation.

    Args:
        config: validated :class:`~slung_mj.config.Config`.
        mount: ``free`` (flight), ``fixed`` (helicopter welded to the world) or
            ``translating`` (attitude held by three slide joints).
        aero: compute rotor and airframe loads in the callback.  With ``False``
            the helicopter actuators take :attr:`applied_wrench` instead (tests).
        altitude: initial CG height above the ground [m].
    """

    def __init__(self, config: Config, *, mount: str = "free", aero: bool = True, altitude: float = 30.0):
        self.config = config
        self.mount = mount
        self.aero = aero
        self.model = build_model(config, mount=mount, position_world=(0.0, 0.0, altitude))
        self.data = mujoco.MjData(self.model)
        m = self.model
        env = config.environment
        af = config.airframe
        self.has_load = config.load.kind != "none"
        self.rotor = MainRotorModel(af.main_rotor, env.air_density)
        self.tail = TailRotorModel(af.tail_rotor, env.air_density)
        self.airframe_aero = AirframeAero(af, env.air_density)
        self._controls = PilotControls()
        lo, hi = af.controls.as_arrays()
        self.control_min = tuple(lo)
        self.control_max = tuple(hi)
        #: (X, Y, Z, L, M, N) body FRD at the CG, used instead of aero when ``aero=False``
        self.applied_wrench = (0.0,) * 6
        # ids
        self.hid = m.body(NAMES.helicopter).id
        self.hook_sid = m.site(NAMES.hook).id
        self.load_bid = m.body(NAMES.load).id if self.has_load else -1
        self.attach_sid = m.site(NAMES.load_attach).id if self.has_load else -1
        self.sling_kind = config.sling.kind
        self.load_kind = config.load.kind
        if self.has_load and self.sling_kind == "chain":
            self._stretch_dofs = [m.joint(f"sling_{i}_stretch").dofadr[0] for i in range(config.sling.segments)]
            self._stretch_qpos = [m.joint(f"sling_{i}_stretch").qposadr[0] for i in range(config.sling.segments)]
            self._segment_bids = [m.body(NAMES.segment.format(i=i)).id for i in range(config.sling.segments)]
            self._k_seg = float(m.tendon_stiffness[m.tendon(NAMES.segment.format(i=0) + "_axial").id])
            self._d_seg = float(m.dof_damping[self._stretch_dofs[0]])
        if self.has_load and self.sling_kind == "rigid":
            self._limit_sensor = m.sensor(NAMES.sling_limit_sensor).adr[0]
        # constants for the hot path
        mr = af.main_rotor
        self._hub = tuple(mr.hub_position)
        self._tail = tuple(af.tail_rotor.hub_position)
        self._cs = (math.cos(mr.shaft_tilt), math.sin(mr.shaft_tilt))
        # shaft-axes roll rate seen by the rotor: cos(gamma_s) p + sin(gamma_s) r, or p as in Helisim
        self._rate_c = math.cos(mr.shaft_tilt) if mr.shaft_rate_coupling else 1.0
        self._rate_tilt = math.sin(mr.shaft_tilt) if mr.shaft_rate_coupling else 0.0
        w = config.wind.velocity
        self._wind_world = (w[0], -w[1], -w[2])  # NED -> MuJoCo world (NWU)
        sl = config.sling
        self._L0 = sl.length
        self._c = sl.stiffness
        self._d = 2.0 * sl.damping_ratio * math.sqrt(sl.stiffness * max(config.load_mass, 1e-9))
        ld = config.load
        self._drag = 0.5 * env.air_density * ld.reference_area
        self._cd0, self._cda = ld.cd0, ld.cd_alpha
        self._swivel = ld.kind == "box" and ld.swivel
        self._kyaw, self._cyaw = ld.yaw_stiffness, ld.yaw_damping
        self.tension = 0.0
        self._frozen_aero = None
        _REGISTRY[id(self.data)] = self
        _install_dispatcher()
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ lifecycle

    def close(self) -> None:
        """Unregister from the callback dispatcher (idempotent)."""
        _REGISTRY.pop(id(self.data), None)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    # ------------------------------------------------------------------ controls

    @property
    def controls(self) -> PilotControls:
        return self._controls

    @controls.setter
    def controls(self, value) -> None:
        self.set_controls(value)

    def set_controls(self, value, *, clip: bool = True, check: bool = True) -> PilotControls:
        """Set the pilot controls [rad]; a tuple is (theta_0, theta_1s, theta_1c, theta_0t).

        Values outside the airframe's control travel are clipped (a pilot hits the stop) unless
        ``clip=False``, which raises a ValueError instead.  ``check=False`` takes the values as they are
        (trim and linearisation probe beyond the travel and report it afterwards).
        """
        vals = value.as_tuple() if isinstance(value, PilotControls) else tuple(float(v) for v in value)
        if len(vals) != 4:
            raise ValueError(f"controls: expected 4 values {CONTROL_NAMES}, got {len(vals)}")
        if not check:
            self._controls = PilotControls(*vals)
            return self._controls
        out = []
        for name, v, lo, hi in zip(CONTROL_NAMES, vals, self.control_min, self.control_max):
            if not math.isfinite(v):
                raise ValueError(f"controls.{name} = {v}: must be finite")
            if v < lo or v > hi:
                if not clip:
                    raise ValueError(f"controls.{name} = {v:.4f} rad: outside the travel [{lo:.4f}, {hi:.4f}] rad")
                v = min(max(v, lo), hi)
            out.append(v)
        self._controls = PilotControls(*out)
        return self._controls

    def freeze_aero(self, on: bool) -> None:
        """Hold the rotor and airframe loads at their present values (body-fixed), or release them."""
        self._frozen_aero = tuple(float(v) for v in self.data.ctrl[0:14]) if on else None

    # ------------------------------------------------------------------ stepping

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps (the callback applies the rotor forces at each)."""
        m, d = self.model, self.data
        for _ in range(n):
            mujoco.mj_step(m, d)

    def forward(self) -> None:
        """Recompute everything derived from the current state (no time advance)."""
        mujoco.mj_forward(self.model, self.data)

    # ------------------------------------------------------------------ the force callback

    def _apply_forces(self) -> None:
        d = self.data
        hid = self.hid
        xm = d.xmat[hid].tolist()
        if self.mount == "free":
            qv = d.qvel[0:6].tolist()
            vw0, vw1, vw2, o0, o1, o2 = qv
        elif self.mount == "translating":
            vw0, vw1, vw2 = d.qvel[0:3].tolist()
            o0 = o1 = o2 = 0.0
        else:
            vw0 = vw1 = vw2 = o0 = o1 = o2 = 0.0
        ww0, ww1, ww2 = self._wind_world
        a0, a1, a2 = vw0 - ww0, vw1 - ww1, vw2 - ww2
        # world -> body FLU (R^T a) -> FRD
        u = xm[0] * a0 + xm[3] * a1 + xm[6] * a2
        v = -(xm[1] * a0 + xm[4] * a1 + xm[7] * a2)
        w = -(xm[2] * a0 + xm[5] * a1 + xm[8] * a2)
        p, q, r = o0, -o1, -o2
        ctrl = d.ctrl
        if self._frozen_aero is not None:
            ctrl[0:14] = self._frozen_aero
        elif self.aero:
            th0, th1s, th1c, th0t = self._controls.as_tuple()
            # main rotor: hub velocity = V + omega x r_hub, then to shaft axes
            hx, hy, hz = self._hub
            uh = u + q * hz - r * hy
            vh = v + r * hx - p * hz
            wh = w + p * hy - q * hx
            c, s = self._cs
            f = self.rotor.compute(c * uh + s * wh, vh, -s * uh + c * wh, self._rate_c * p + self._rate_tilt * r, q,
                                   th0, th1s, th1c)
            # tail rotor
            tx, ty, tz = self._tail
            tt, tq = self.tail.compute(u + q * tz - r * ty, v + r * tx - p * tz, w + p * ty - q * tx, th0t)
            af = self.airframe_aero.compute(u, v, w, p, q, r)
            ctrl[0:14] = (*f, tt, tq, *af)
        else:
            ctrl[0:6] = 0.0
            ctrl[6:8] = 0.0
            ctrl[8:14] = self.applied_wrench
        if not self.has_load:
            return
        if self.sling_kind == "elastic":
            dl = d.ten_length[0] - self._L0
            if dl > 0.0:
                t = self._c * dl + self._d * d.ten_velocity[0]
                self.tension = t if t > 0.0 else 0.0
            else:
                self.tension = 0.0
            ctrl[14] = self.tension
        # load drag (HALAS eq. 10; Heli-Dyn+ eqs. 8-9) on the load's airspeed, world frame
        lb = self.load_bid
        if self._drag > 0.0:
            lv = self._load_velocity_world()
            r0, r1, r2 = lv[0] - ww0, lv[1] - ww1, lv[2] - ww2
            sp = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
            if sp > 1e-6:
                cd = self._cd0
                if self.load_kind == "box" and self._cda != 0.0:
                    lm = d.xmat[lb].tolist()
                    bx = lm[0] * r0 + lm[3] * r1 + lm[6] * r2
                    bz = lm[2] * r0 + lm[5] * r1 + lm[8] * r2
                    # angle of attack of the box's airflow folded into [-pi/2, pi/2]: the box is symmetric fore-aft
                    alpha = math.atan2(-bz, abs(bx))
                    cd += self._cda * alpha * alpha
                k = -self._drag * cd * sp
                d.xfrc_applied[lb, 0:3] = (k * r0, k * r1, k * r2)
            else:
                d.xfrc_applied[lb, 0:3] = 0.0
        if self._swivel:
            # Heli-Dyn+ eq. 14: yaw spring-damper between helicopter and load headings (about world z)
            lm = d.xmat[lb].tolist()
            yaw_h = math.atan2(xm[3], xm[0])
            yaw_l = math.atan2(lm[3], lm[0])
            dpsi = (yaw_h - yaw_l + math.pi) % (2.0 * math.pi) - math.pi
            # world-frame yaw rates: z component of R omega_local
            wz_h = xm[6] * o0 + xm[7] * o1 + xm[8] * o2
            wz_l = self._load_yaw_rate(lm)
            tau = self._kyaw * dpsi + self._cyaw * (wz_h - wz_l)
            d.xfrc_applied[lb, 5] = tau
            d.xfrc_applied[hid, 5] = -tau

    def _load_velocity_world(self):
        """Linear velocity of the load CG in the world frame (3 floats)."""
        d = self.data
        if self.sling_kind in ("rigid", "elastic"):
            adr = self.model.body_dofadr[self.load_bid]
            return d.qvel[adr:adr + 3].tolist()
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_BODY, self.load_bid, vel, 0)
        return vel[3:6].tolist()

    def _load_yaw_rate(self, lm) -> float:
        d = self.data
        if self.sling_kind in ("rigid", "elastic"):
            adr = self.model.body_dofadr[self.load_bid]
            o = d.qvel[adr + 3:adr + 6].tolist()
            return lm[6] * o[0] + lm[7] * o[1] + lm[8] * o[2]
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, d, mujoco.mjtObj.mjOBJ_BODY, self.load_bid, vel, 0)
        return float(vel[2])

    # ------------------------------------------------------------------ state accessors

    def flight_state(self) -> FlightState:
        """The helicopter's flight-mechanics state, read from ``qpos``/``qvel`` (current after a step)."""
        d = self.data
        if self.mount == "free":
            r_fe = frames.mj_quat_to_dcm(d.qpos[3:7])
            pos_w = d.qpos[0:3]
            vw = d.qvel[0:3]
            om = d.qvel[3:6]
        else:
            r_fe = frames.mj_xmat_to_dcm(d.xmat[self.hid])
            pos_w = d.xpos[self.hid]
            vw = d.qvel[0:3] if self.mount == "translating" else np.zeros(3)
            om = np.zeros(3)
        phi, theta, psi = frames.dcm_to_euler(r_fe)
        pos = frames.world_to_ned(pos_w)
        v_e = frames.world_to_ned(vw)
        v_b = r_fe.T @ v_e
        air_b = r_fe.T @ (v_e - np.asarray(self.config.wind.velocity))
        rates = frames.flu_to_frd(om)
        return FlightState(
            t=float(d.time), position=tuple(float(x) for x in pos), euler=(phi, theta, psi),
            velocity_body=tuple(float(x) for x in v_b), rates=tuple(float(x) for x in rates),
            velocity_earth=tuple(float(x) for x in v_e), airspeed_body=tuple(float(x) for x in air_b))

    def sling_state(self) -> SlingState:
        """Sling tension, length and the HALAS cable angles (eqs. 13, 21-23)."""
        d = self.data
        hook = frames.world_to_ned(d.site_xpos[self.hook_sid])
        if not self.has_load:
            nan = float("nan")
            return SlingState(0.0, nan, nan, nan, (nan,) * 3, (nan,) * 3, tuple(hook))
        end = frames.world_to_ned(d.site_xpos[self.attach_sid])
        load = frames.world_to_ned(d.xpos[self.load_bid])
        load_v = frames.world_to_ned(self._load_velocity_world())
        xc = end - hook  # HALAS eq. 11
        psi = frames.dcm_to_euler(frames.mj_xmat_to_dcm(d.xmat[self.hid]))[2]
        cp, sp = math.cos(psi), math.sin(psi)
        x_psi = cp * xc[0] + sp * xc[1]  # eq. 21
        y_psi = -sp * xc[0] + cp * xc[1]
        z_psi = xc[2]
        theta_c = math.atan2(x_psi, z_psi)  # eq. 22
        phi_c = -math.atan2(y_psi, z_psi)  # eq. 23
        return SlingState(self.sling_tension(), float(np.linalg.norm(xc)), theta_c, phi_c,
                          tuple(float(x) for x in load), tuple(float(x) for x in load_v), tuple(float(x) for x in hook))

    def sling_tension(self) -> float:
        """Tension at the hook [N] (>= 0)."""
        if not self.has_load:
            return 0.0
        d = self.data
        if self.sling_kind == "elastic":
            return self.tension
        if self.sling_kind == "rigid":
            return abs(float(d.sensordata[self._limit_sensor]))
        return float(self.segment_tensions()[0])

    def segment_tensions(self) -> np.ndarray:
        """Chain sling: tension in each link's axial spring, hook first [N], shape (N,)."""
        if not (self.has_load and self.sling_kind == "chain"):
            return np.array([self.sling_tension()])
        # the link's own spring-damper force while stretched (slack links carry none); qfrc_constraint is not
        # used, since it also carries every contact and limit force below the link projected onto this DOF
        d = self.data
        q = d.qpos[self._stretch_qpos]
        qd = d.qvel[self._stretch_dofs]
        return np.where(q > 0.0, np.maximum(0.0, self._k_seg * q + self._d_seg * qd), 0.0)

    def hook_reaction(self) -> tuple[np.ndarray, np.ndarray]:
        """Force of the sling on the helicopter at the hook [N] and its moment about the CG [N m], body FRD.

        Tendon slings: tension along the sling (HALAS eq. 14).  Chain: the joint force MuJoCo computes
        between the helicopter and the first link (``cfrc_int``), so it includes the link's inertia.
        """
        if not self.has_load:
            return np.zeros(3), np.zeros(3)
        m, d = self.model, self.data
        r_fe = frames.mj_xmat_to_dcm(d.xmat[self.hid])
        if self.sling_kind == "chain":
            mujoco.mj_rnePostConstraint(m, d)
            f_world = -d.cfrc_int[self._segment_bids[0], 3:6]
        else:
            vec = d.site_xpos[self.attach_sid] - d.site_xpos[self.hook_sid]
            n = np.linalg.norm(vec)
            f_world = self.sling_tension() * vec / n if n > 0 else np.zeros(3)
        f_body = r_fe.T @ frames.world_to_ned(f_world)
        moment = np.cross(np.asarray(self.config.hook_position, float), f_body)
        return f_body, moment

    def sling_points(self) -> np.ndarray:
        """The sling as a polyline from the hook to the load attachment, earth NED [m], shape (K, 3)."""
        d = self.data
        if not self.has_load:
            return np.zeros((0, 3))
        pts = [d.site_xpos[self.hook_sid]]
        if self.sling_kind == "chain":
            # link i's origin is the bottom of link i-1; link 0's is the hook itself
            pts += [d.xpos[b] for b in self._segment_bids[1:]]
        pts.append(d.site_xpos[self.attach_sid])
        return frames.world_to_ned(np.array(pts))

    def rotor_state(self) -> RotorState:
        mr, tr = self.rotor, self.tail
        return RotorState(mr.thrust, mr.ct, mr.inflow, mr.induced_velocity, mr.beta_0, mr.beta_1c, mr.beta_1s,
                          mr.advance_ratio, mr.power, mr.induced_power, mr.profile_power, mr.torque,
                          tr.thrust, tr.power, mr.vortex_ring)

    # ------------------------------------------------------------------ setting the state

    def set_state(self, *, position=(0.0, 0.0, -30.0), euler=(0.0, 0.0, 0.0), velocity_body=(0.0, 0.0, 0.0),
                  rates=(0.0, 0.0, 0.0), hang_load: bool = True, forward: bool = True) -> None:
        """Place the helicopter and (optionally) hang the load in static equilibrium under the hook.

        Args:
            position: CG in earth axes NED [m] (altitude = -position[2]).
            euler: (phi, theta, psi) [rad], 3-2-1.
            velocity_body: (u, v, w) [m/s], body FRD.
            rates: (p, q, r) [rad/s], body FRD.
            hang_load: put the load straight below the hook, the sling stretched by
                the load's weight, moving with the hook.
            forward: finish with ``mj_forward``; ``False`` leaves only the kinematics done, for callers
                (trim, linearisation) that change more of the state and run ``mj_forward`` themselves.
        """
        m, d = self.model, self.data
        pos_w = frames.ned_to_world(position)
        r_fe = frames.euler_to_dcm(*euler)
        quat = frames.dcm_to_mj_quat(r_fe)
        v_e = r_fe @ np.asarray(velocity_body, float)
        om_b = frames.frd_to_flu(rates)
        if self.mount == "free":
            d.qpos[0:3] = pos_w
            d.qpos[3:7] = quat
            d.qvel[0:3] = frames.ned_to_world(v_e)
            d.qvel[3:6] = om_b
        else:
            if self.mount == "translating":
                d.qpos[0:3] = pos_w - m.body_pos[self.hid]
                d.qvel[0:3] = frames.ned_to_world(v_e)
            if any(abs(x) > 0 for x in euler) and self.mount != "free":
                raise ValueError("euler: a fixed or translating helicopter keeps its level attitude")
        mujoco.mj_kinematics(m, d)
        if self.has_load and hang_load:
            self._hang_load(v_e, np.asarray(rates, float), r_fe)
        if forward:
            mujoco.mj_forward(m, d)

    def _settle_rigid(self, qadr: int, vadr: int) -> None:
        """Lower the load into the soft length limit until its vertical acceleration vanishes (secant)."""
        m, d = self.model, self.data
        z0 = float(d.qpos[qadr])

        def acc(dz):
            d.qpos[qadr] = z0 - dz
            mujoco.mj_forward(m, d)
            return float(d.qacc[vadr])

        a, b = 0.0, 1e-4
        fa, fb = acc(a), acc(b)
        for _ in range(30):
            if abs(fb) < 1e-10 or fb == fa:
                break
            a, b, fa = b, b - fb * (b - a) / (fb - fa), fb
            fb = acc(b)
        d.qpos[qadr] = z0 - b

    def _hang_load(self, v_cg_e, rates_frd, r_fe) -> None:
        m, d = self.model, self.data
        g = self.config.environment.gravity
        sl, ld = self.config.sling, self.config.load
        hook_w = d.site_xpos[self.hook_sid].copy()
        v_hook_e = v_cg_e + r_fe @ np.cross(rates_frd, self.config.hook_position)
        v_hook_w = frames.ned_to_world(v_hook_e)
        if self.sling_kind in ("rigid", "elastic"):
            stretch = ld.mass * g / self._c if self.sling_kind == "elastic" else 0.0
            below = (ld.size[2] / 2) if ld.kind == "box" else 0.0
            target = hook_w - np.array([0.0, 0.0, sl.length + stretch + below])
            adr = m.jnt_qposadr[m.body_jntadr[self.load_bid]]
            vadr = m.body_dofadr[self.load_bid]
            if ld.kind == "box":
                d.qpos[adr:adr + 3] = target
                d.qpos[adr + 3:adr + 7] = frames.dcm_to_mj_quat(frames.euler_to_dcm(0.0, 0.0, frames.dcm_to_euler(r_fe)[2]))
                d.qvel[vadr:vadr + 3] = v_hook_w
                d.qvel[vadr + 3:vadr + 6] = 0.0
            else:
                d.qpos[adr:adr + 3] = target - m.body_pos[self.load_bid]
                d.qvel[vadr:vadr + 3] = v_hook_w
            if self.sling_kind == "rigid":
                self._settle_rigid(adr + 2, vadr + 2)
            return
        # chain: turn the first link so the chain hangs vertically; stretch each link by the weight below it
        n = sl.segments
        k_s = self._k_seg
        m_seg = sl.mass_per_length * sl.length / n
        q_heli = frames.dcm_to_mj_quat(r_fe)
        q_inv = np.array([q_heli[0], -q_heli[1], -q_heli[2], -q_heli[3]])  # link 0 aligned with the world
        for i in range(n):
            adr = m.joint(f"sling_{i}_bend").qposadr[0]
            d.qpos[adr:adr + 4] = q_inv if i == 0 else (1.0, 0.0, 0.0, 0.0)
            d.qpos[self._stretch_qpos[i]] = g * (ld.mass + m_seg * (n - i)) / k_s
        jb = m.joint("load_swing")
        d.qpos[jb.qposadr[0]:jb.qposadr[0] + 4] = (1.0, 0.0, 0.0, 0.0)
        # the chain's joint velocities stay zero: it moves with the helicopter (steady, no rotation)
        if np.linalg.norm(rates_frd) > 0:
            raise ConfigError("set_state: the chain sling is hung only for a non-rotating helicopter (rates = 0)")
