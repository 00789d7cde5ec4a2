"""The autopilot's control law: gain-scheduled LQR state feedback, a command model, actuators, the cable-angle
sensor (the :class:`~slung_mj.control.base.Controller` protocol).

At each control tick: the reference (position, velocity and heading) passes through the command model
(a first-order velocity response; a rate-limited first-order heading response whose rate lags by 1 s); the
schedule is interpolated at the reference's airspeed; the state error ``z - z_trim`` is formed in the
design's state order (body velocities against the reference velocity seen in trim axes, attitude against
the trim attitude, the cable angles against their trim, the held point's position error in the reference
heading frame and its integral, the actuators against the trim controls); the actuator command
``u_trim - K (z - z_trim)`` goes through the actuators' lag, rate limit and travel.  In forward flight
(above 10 m/s) a heading change is flown as a coordinated turn: the bank angle ``atan(V psi_dot / g)`` and
the yaw rate ``psi_dot`` join the reference, and in velocity mode the commanded ground velocity turns with
the heading.
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ... import frames
from ...config import Config, ConfigError
from ...model.sim import Simulator
from ...model.state import FlightState, PilotControls
from ..actuators import Actuators
from ..base import Reference
from ..sensors import CableAngleSensor
from .schedule import Schedule

#: above this airspeed [m/s] heading changes are coordinated turns
TURN_COORDINATION_SPEED = 10.0
#: first-order lag of the commanded turn rate [s]
HEADING_RATE_LAG = 1.0
#: anti-windup: the integrals of the position errors are held within this [m s]
MAX_INTEGRAL = 30.0


def variant_for(cfg: Config, alds: bool | None = None) -> str:
    """The design variant that ``cfg.autopilot`` (mode, ALDS) flies."""
    ap = cfg.autopilot
    on = ap.alds if alds is None else alds
    if ap.mode == "load":
        if cfg.load.kind == "none":
            raise ConfigError("autopilot.mode = 'load': load positioning needs a load (load.kind is none)")
        if not on:
            raise ConfigError("autopilot.mode = 'load' with autopilot.alds = false: load positioning feeds the "
                              "cable angles back, so it needs ALDS")
        return "load"
    return ap.mode if (on and cfg.load.kind != "none") else f"{ap.mode}-noalds"


class AutopilotLaw:
    """Gain-scheduled LQR autopilot: the control law that flies ``cfg.autopilot``
    (:class:`slung_mj.config.Autopilot`, its configuration).

    Args:
        schedule: from :func:`~slung_mj.control.autopilot.schedule.load_or_design`.
        sim: the simulator (read by the cable-angle sensor).
        cfg: the configuration flown (``cfg.autopilot``: mode, ALDS, actuators, command model, sensor).
        alds: optional ``t -> bool``, ALDS on or off over time (a scenario that switches it).
        trim: the run's trim point (:class:`~slung_mj.analysis.trim.TrimPoint`), to carry its difference from
            the design's trim as a bias (see ``__init__``); None: the schedule's trims as they are.
    """

    #: what a run records as its ``controller`` (summary and metadata): the name the class had before it was
    #: renamed, so that the records of runs stay comparable across versions
    record_name = "Autopilot"

    def __init__(self, schedule: Schedule, sim: Simulator, cfg: Config,
                 alds: Callable[[float], bool] | None = None, trim=None):
        self.schedule = schedule
        self.cfg = cfg
        self.ap = cfg.autopilot
        self.sim = sim
        self.has_load = sim.sling is not None
        self.alds = alds
        variant_for(cfg)  # refuses impossible combinations now, before the run
        self.states = schedule.states
        self._idx = {s: i for i, s in enumerate(self.states)}
        ap = self.ap
        self.sensor = CableAngleSensor(sim, noise=ap.sensor_noise, rate_noise=ap.sensor_rate_noise,
                                       bias=ap.sensor_bias, delay=ap.sensor_delay, rate=ap.sensor_rate,
                                       seed=cfg.seed) if self.has_load else None
        self.actuators = Actuators.for_autopilot(sim.controls.as_tuple(), cfg)
        self.gravity = cfg.environment.gravity
        self.wind = np.asarray(cfg.wind.velocity, dtype=float)
        # the run's own trim against the schedule's at the start's airspeed: the design model (a point load on
        # a rigid sling, still air) trims a little differently from the configuration flown (a box, an
        # elastic sling, wind); that difference is carried through the run as a bias on the trims
        self._bias = {"trim_controls": np.zeros(4), "trim_attitude": np.zeros(2), "trim_cable": np.zeros(2),
                      "trim_flap": np.zeros(2)}
        if trim is not None:
            v0 = np.asarray(sim.flight_state().velocity_earth) - self.wind
            sch = schedule.at(float(math.hypot(v0[0], v0[1])))
            self._bias["trim_controls"] = np.array(trim.controls.as_tuple()) - sch["trim_controls"]
            self._bias["trim_attitude"] = np.array([trim.phi, trim.theta]) - sch["trim_attitude"]
            if "beta_1c" in self._idx:  # the run's disc tilt at its trim (the simulator is there now)
                rs = sim.rotor_state()
                self._bias["trim_flap"] = np.array([rs.beta_1c, rs.beta_1s]) - sch["trim_flap"]
            if self.has_load and math.isfinite(trim.cable_angle_long):
                self._bias["trim_cable"] = (np.array([trim.cable_angle_long, trim.cable_angle_lat])
                                            - sch["trim_cable"])
        self.reset()

    def reset(self) -> None:
        """Clear the integrals and the command model (before a new run)."""
        self._int = np.zeros(3)
        self._last_t: float | None = None
        self._vel_cmd: np.ndarray | None = None
        self._psi_cmd: float | None = None
        self._psi_rate = 0.0
        self._pos_cmd: np.ndarray | None = None

    # ------------------------------------------------------------------ the command model
    def _commands(self, t: float, ref: Reference, dt: float):
        pos, vel = ref.at(t)
        vel = np.asarray(vel, dtype=float)
        if self.ap.mode == "velocity":
            if self._vel_cmd is None:
                self._vel_cmd = vel.copy()
            a = 1.0 - math.exp(-dt / self.ap.velocity_time_constant) if dt > 0 else 0.0
            self._vel_cmd = self._vel_cmd + a * (vel - self._vel_cmd)
            vel = self._vel_cmd
        target = ref.heading_at(t)
        if self._psi_cmd is None:
            self._psi_cmd = target
        err = frames.wrap_angle(target - self._psi_cmd)
        want = max(-self.ap.max_heading_rate, min(self.ap.max_heading_rate, err / self.ap.heading_time_constant))
        # the turn rate itself lags by HEADING_RATE_LAG, so that the bank of a coordinated turn can build up
        a = 1.0 - math.exp(-dt / HEADING_RATE_LAG) if dt > 0 else 0.0
        self._psi_rate += a * (want - self._psi_rate)
        rate = self._psi_rate
        self._psi_cmd += rate * dt
        if self.ap.mode == "attitude" and ref.attitude is not None:
            # a bank is a coordinated turn: the heading follows it at g tan(phi) / V
            speed = max(float(math.hypot(vel[0], vel[1])), 1.0)
            turn = self.gravity * math.tan(ref.attitude(t)[0]) / speed
            if speed > TURN_COORDINATION_SPEED:
                self._psi_rate = turn
                self._psi_cmd += (turn - rate) * dt
                rate = turn
        if self.ap.mode in ("velocity", "attitude"):
            # the commanded ground velocity turns with the commanded heading (a turn, not a crab)
            d = self._psi_cmd - ref.psi
            c, s = math.cos(d), math.sin(d)
            vel = np.array([c * vel[0] - s * vel[1], s * vel[0] + c * vel[1], vel[2]])
        if self.ap.mode in ("velocity", "attitude"):
            # the point moving at the commanded velocity: its distance from the helicopter is the integral of
            # the velocity error (velocity hold's integral action)
            if self._pos_cmd is None:
                self._pos_cmd = np.asarray(pos, dtype=float).copy()
            self._pos_cmd = self._pos_cmd + vel * dt
            pos = self._pos_cmd
        return np.asarray(pos, dtype=float), vel, self._psi_cmd, rate

    # ------------------------------------------------------------------ the law
    def update(self, t: float, state: FlightState, ref: Reference) -> PilotControls:
        dt = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        pos_ref, vel_ref, psi_ref, psi_rate = self._commands(t, ref, dt)
        air = vel_ref - self.wind
        speed = float(math.hypot(air[0], air[1]))
        sch = self.schedule.at(speed)
        for key, b in self._bias.items():
            sch[key] = sch[key] + b
        on = self.ap.alds if self.alds is None else bool(self.alds(t))
        variant = variant_for(self.cfg, on)
        k = sch["gains"][variant]
        u0 = sch["trim_controls"]
        phi_e, theta_e = sch["trim_attitude"]
        phi_turn, r_ref = 0.0, 0.0
        if speed > TURN_COORDINATION_SPEED:
            phi_turn = math.atan(speed * psi_rate / self.gravity)
            r_ref = psi_rate
        phi_ref = phi_e + phi_turn
        if self.ap.mode == "attitude" and ref.attitude is not None:
            d_phi, d_theta = ref.attitude(t)
            phi_ref, theta_e = phi_e + d_phi, theta_e + d_theta
        # body velocity the reference implies at the trim attitude
        r_ref_fe = frames.euler_to_dcm(phi_ref, theta_e, psi_ref)
        uvw_ref = r_ref_fe.T @ vel_ref
        phi, theta, psi = state.euler
        p, q, r = state.rates
        u, v, w = state.velocity_body
        z = np.zeros(len(self.states))
        idx = self._idx
        dpsi = frames.wrap_angle(psi - psi_ref)
        for name, value in (("u", u - uvw_ref[0]), ("v", v - uvw_ref[1]), ("w", w - uvw_ref[2]),
                            ("p", p), ("q", q), ("r", r - r_ref), ("theta", theta - theta_e),
                            ("phi", phi - phi_ref), ("psi", dpsi)):
            z[idx[name]] = value
        if "beta_1c" in idx:  # the rotor's flapping is a state: the disc's tilt, as blade flap sensors give it
            rs = self.sim.rotor_state()
            fc, fs = sch["trim_flap"]  # the bias of the run's trim included, as every trim value
            z[idx["beta_1c"]], z[idx["beta_1s"]] = rs.beta_1c - fc, rs.beta_1s - fs
        point = np.asarray(state.position, dtype=float)
        if self.has_load and "theta_c" in idx:
            cm = self.sensor.read(t)
            tc, pc = sch["trim_cable"]
            z[idx["theta_c"]] = cm.theta_c - tc
            z[idx["phi_c"]] = cm.phi_c - pc
            z[idx["theta_c_dot"]] = cm.theta_c_dot
            z[idx["phi_c_dot"]] = cm.phi_c_dot
            if variant == "load":
                # the load: the hook (CG + attitude x hook offset) + the measured cable, heading frame -> NED
                hook = frames.euler_to_dcm(phi, theta, psi) @ np.asarray(self.cfg.hook_position, float)
                c, s = math.cos(psi), math.sin(psi)
                rx, ry, rz = cm.relative
                load = point + hook + np.array([c * rx - s * ry, s * rx + c * ry, rz])
                point = np.array([load[0], load[1], point[2]])
        err = point - pos_ref
        c, s = math.cos(psi_ref), math.sin(psi_ref)
        e_h = np.array([c * err[0] + s * err[1], -s * err[0] + c * err[1], err[2]])
        self._int = np.clip(self._int + e_h * dt, -MAX_INTEGRAL, MAX_INTEGRAL)
        for i, axis in enumerate("xyz"):
            if axis in idx:
                z[idx[axis]] = e_h[i]
            if f"int_{axis}" in idx:
                z[idx[f"int_{axis}"]] = self._int[i]
        for i, name in enumerate(("act_theta_0", "act_theta_1s", "act_theta_1c", "act_theta_0t")):
            z[idx[name]] = self.actuators.position[i] - u0[i]
        command = u0 - k @ z
        out = self.actuators.step(command, dt)
        return PilotControls(*(float(x) for x in out))


#: deprecated: the earlier name of :class:`AutopilotLaw`, which the configuration class
#: :class:`slung_mj.config.Autopilot` shares
Autopilot = AutopilotLaw


class FixedControls:
    """``controller = "none"``: the trim controls, held (the bare helicopter's response)."""

    def __init__(self, controls: PilotControls):
        self.controls = controls

    def update(self, t: float, state: FlightState, ref: Reference) -> PilotControls:
        return self.controls
