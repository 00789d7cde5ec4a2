"""The Simulator: MjModel + MjData + the force callback + flight-mechanics accessors.

The force callback
------------------
MuJoCo's ``mjcb_control`` hook is process-global.  slung-mj installs one
dispatcher (:mod:`slung_mj.model.callback`) that looks the :class:`Simulator` up by its ``MjData`` (a
registry of weak references), so any number of simulators live in one process without
sharing state; an ``MjData`` that no simulator owns passes through to
whatever callback was installed before.  The hook runs inside every
``mj_forward``/``mj_step`` after positions and velocities are computed and
before actuation, so the rotor forces are always those of the current state:
``mj_step`` with any integrator (RK4 calls it at every stage),
``mjd_transitionFD`` and a hand-written finite difference all see the rotor
forces' dependence on the state.

Each call sums the parts' loads: the helicopter's (main rotor, tail rotor,
fuselage and surfaces: 14 actuators), the sling's (the elastic sling's
tension actuator) and the load's (drag and swivel torque, ``xfrc_applied``).

Where the compiled callback is built (:mod:`slung_mj.model.hotpath`) it is what
is installed: the same computation in C, to the bit, with the same lookup by
``MjData``; :meth:`Simulator._python_part` is what it hands back to Python (a
sling or load it does not cover).  :meth:`Simulator._apply_forces` stays the
reference, and runs when the compiled callback is not in use.

The default rig
---------------
A simulator is the default rig of :mod:`slung_mj.model.rig`, one helicopter, sling and load; its readers
(``flight_state``, ``sling_state``, ``hook_reaction``, ...) are the façade for the first helicopter and the
first load.  A rig of several parts is a :class:`~slung_mj.model.rig.Rig`.

MuJoCo's warnings
-----------------
MuJoCo's default warning handler appends to ``MUJOCO_LOG.TXT`` in the working
directory.  slung-mj replaces it (unless a handler is installed already) with
one that sends the text to the ``slung_mj.mujoco`` logger; each run counts its
warnings from ``MjData.warning`` (:meth:`Simulator.warnings`).
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from .. import frames
from ..config import Config, ConfigError
from . import hotpath, names
from .aero.rope import rope_drag
from .callback import CallbackOwner, SimulatorClosedError, install_warning_handler
from .callback import _dispatch as _dispatch  # re-exported: the bench and the tests install it by this name
from .helicopter import Helicopter
from .load import make_load
from .named_arrays import Named
from .parts import make_parts
from .rig import RigSpec, build_rig_model
from .sling import make_sling
from .sling.base import cable_angles
from .state import CONTROL_NAMES, CableMeasurement, FlightState, PilotControls, RotorState, SlingState

if TYPE_CHECKING:
    from collections.abc import Sequence

    from .aero.rotor import MainRotorModel

__all__ = ["Simulator", "SimulatorClosedError", "install_warning_handler"]

# ----------------------------------------------------------------------------- simulator


class Simulator(CallbackOwner):
    """One helicopter-sling-load simulation.

    Args:
        config: validated :class:`~slung_mj.config.Config`.
        mount: ``free`` (flight), ``fixed`` (helicopter welded to the world) or
            ``translating`` (attitude held by three slide joints).
        aero: compute rotor and airframe loads in the callback.  With ``False``
            the helicopter actuators take :attr:`applied_wrench` instead (tests).
        altitude: initial CG height above the ground [m].

    Attributes:
        helicopter: :class:`~slung_mj.model.helicopter.Helicopter` (rotors, airframe aerodynamics).
        load: the :class:`~slung_mj.model.load.LoadModel`, or None (``load.kind = none``).
        sling: the :class:`~slung_mj.model.sling.SlingModel` carrying it, or None.
        named: ``qpos``/``qvel``/``qacc`` by joint or body name (``sim.named.qpos["load"]``).
        rig_spec: the default rig (:meth:`~slung_mj.model.rig.RigSpec.single`); helicopters, suspensions, loads:
            its built parts (:mod:`slung_mj.model.parts`, each with its readers), one each (none without a load).
        applied_wrench: (X, Y, Z, L, M, N) body FRD at the CG [N, N m], used instead of the
            aerodynamics when ``aero=False``.
    """

    def __init__(self, config: Config, *, mount: str = "free", aero: bool = True, altitude: float = 30.0):
        if config.rig.helicopters != 1:
            raise ConfigError(f"rig.helicopters = {config.rig.helicopters}: a Simulator flies one helicopter; a "
                              "formation is a slung_mj.model.rig.Rig (RigSpec.formation), trimmed by "
                              "slung_mj.analysis.rig_trim.trim_rig (the trim command)")
        self.config = config
        self.mount = mount
        self._aero = aero
        self.load = make_load(config)
        self.sling = make_sling(config, self.load)
        install_warning_handler()
        self.rig_spec = RigSpec.single(config, mount=mount, position_world=(0.0, 0.0, altitude))
        slings = [] if self.sling is None else [self.sling]
        self.model = build_rig_model(self.rig_spec, slings)  # the sling is left bound to the model
        self.data = mujoco.MjData(self.model)
        self.named = Named(self.model, self.data)
        self.helicopter = Helicopter(config)
        self.helicopters, self.suspensions, self.loads = make_parts(self.rig_spec, self.model, self.data, slings,
                                                                     [self.helicopter])
        self._controls = PilotControls()
        self._applied_wrench = (0.0,) * 6
        self.hid = self.model.body(names.HELICOPTER).id
        self.hook_sid = self.model.site(names.HOOK).id
        self._wind_ned = tuple(float(x) for x in config.wind.velocity)
        w = self._wind_ned
        self._wind_world = (w[0], -w[1], -w[2])  # NED -> MuJoCo world (NWU)
        self._part_air = None
        self._load_air = None
        self._frozen_aero = None
        # the rotor's slipstream on the load (wind.rotor_wake; only a load with drag feels it), and its last value
        # at the load, MuJoCo world [m/s]
        self._wake_on = self.load is not None and self.load.has_drag and self.helicopters[0].wake is not None
        self._load_wake = (0.0, 0.0, 0.0)
        # the rope's drag, 1/2 rho C_D d [kg/m^2] (sling.drag_coefficient; 0: none), and the hook, body FRD [m]
        sl = config.sling
        self._rope_k = (0.5 * config.environment.air_density * sl.drag_coefficient * sl.diameter
                        if self.sling is not None and sl.kind in ("rigid", "elastic") else 0.0)
        self._hook_frd = tuple(float(v) for v in config.hook_position)
        self._update_quiet()
        self.hoist = None  # the rescue hoist's winch (slung_mj.model.hoist.Hoist), set by a run that has one
        if self._register(hotpath.attach) and self._fast is not None:
            self._fast_push()
        self.forward_steady_inflow()  # rotor states (if any) at rest, not zero: a trim or set-up moves them on

    # ------------------------------------------------------------------ lifecycle (CallbackOwner)

    _noun = "simulator"

    @property
    def aero(self) -> bool:
        """Whether the callback computes the rotor and airframe loads (else it applies :attr:`applied_wrench`)."""
        return self._aero

    @aero.setter
    def aero(self, on: bool) -> None:
        self._aero = bool(on)
        self._update_quiet()
        self._fast_push()

    def _update_quiet(self) -> None:
        # a rig (aerodynamics off, no sling or load force from Python): the callback writes the applied
        # wrench and nothing else
        self._quiet = not self._aero and (self.sling is None or not (
            self.sling.callback_force or self.load.callback_force or self._rope_k))

    @property
    def rotor_wake(self) -> bool:
        """Whether the main rotor's slipstream adds to the load's air (``wind.rotor_wake``, for a load with drag);
        assigning False switches it off and True back on, e.g. to compare the two on one simulator.

        Raises:
            ValueError: True for a simulator built with ``wind.rotor_wake = false``.
        """
        return self._wake_on

    @rotor_wake.setter
    def rotor_wake(self, on: bool) -> None:
        if on and self.helicopters[0].wake is None:
            raise ValueError("Simulator.rotor_wake = True: this simulator was built with wind.rotor_wake = false; "
                             "build one with wind.rotor_wake = true")
        on = bool(on) and self.load is not None and self.load.has_drag
        self._wake_on = on
        self._load_wake = (0.0, 0.0, 0.0)
        if self._sling_load_compiled:
            f = self._fast
            f.rest = (f.rest | hotpath.REST_WAKE) if on else (f.rest & ~hotpath.REST_WAKE)
            f.load_wake[:] = (0.0, 0.0, 0.0)

    @property
    def _sling_load_compiled(self) -> bool:
        """Whether the compiled callback computes the sling's and load's part itself (not handed back)."""
        f = self._fast
        return f is not None and f.mode != hotpath.MODE_PYTHON and not f.rest & hotpath.REST_PYTHON

    @property
    def compiled_callback(self) -> bool:
        """Whether this simulator's force callback runs compiled (:mod:`slung_mj.model.hotpath`); the numbers
        are the same either way."""
        return self._fast is not None and self._fast.mode != hotpath.MODE_PYTHON

    def _fast_push(self) -> None:
        """Hand the compiled callback what it reads from this object: the controls, the air, the mode."""
        f = self._fast
        if f is None:
            return
        f.controls[:] = self._controls.as_tuple()
        hotpath.set_air(f, self._wind_world, self._part_air, self._load_air)
        f.applied[:] = self._applied_wrench
        hotpath.set_mode(f, frozen=self._frozen_aero, quiet=self._quiet, aero=self._aero)

    @property
    def applied_wrench(self) -> tuple[float, ...]:
        """(X, Y, Z, L, M, N) body FRD at the CG [N, N m], the helicopter's loads when ``aero=False``."""
        return self._applied_wrench

    @applied_wrench.setter
    def applied_wrench(self, value) -> None:
        self._applied_wrench = tuple(float(v) for v in value)
        if self._fast is not None:
            self._fast.applied[:] = self._applied_wrench

    @property
    def timestep(self) -> float:
        """Physics step [s] (the chain sling may use a divisor of ``physics.timestep``)."""
        return float(self.model.opt.timestep)

    @property
    def has_load(self) -> bool:
        """A load (and its sling) is in the model: ``load.kind`` is not ``none``."""
        return self.load is not None

    @property
    def load_bid(self) -> int:
        """Body id of the load (-1 without one)."""
        return self.load.bid if self.load is not None else -1

    @property
    def attach_sid(self) -> int:
        """Site id of the sling's attachment on the load (-1 without one)."""
        return self.sling.attach_sid if self.sling is not None else -1

    @property
    def rotor(self) -> MainRotorModel:
        """The main-rotor model (its last evaluation)."""
        if self.compiled_callback:  # the C code evaluated it (not one it hands to Python whole)
            hotpath.sync(self._fast, self.helicopter)
        return self.helicopter.rotor

    @property
    def control_min(self) -> tuple[float, ...]:
        """Lower end of the control travel [rad], (theta_0, theta_1s, theta_1c, theta_0t)."""
        return self.helicopter.control_min

    @property
    def control_max(self) -> tuple[float, ...]:
        """Upper end of the control travel [rad], (theta_0, theta_1s, theta_1c, theta_0t)."""
        return self.helicopter.control_max

    @property
    def total_mass(self) -> float:
        """Helicopter + sling + load [kg]."""
        if self.load is None:
            return self.config.airframe.mass
        return self.config.airframe.mass + self.sling.mass + self.load.mass

    def warnings(self) -> dict[str, int]:
        """MuJoCo's warnings in this simulation so far: name (e.g. ``BADQACC``) -> count (only those > 0)."""
        out = {}
        for i in range(int(mujoco.mjtWarning.mjNWARNING)):
            n = int(self.data.warning[i].number)
            if n:
                out[mujoco.mjtWarning(i).name.removeprefix("mjWARN_")] = n
        return out

    # ------------------------------------------------------------------ controls

    @property
    def controls(self) -> PilotControls:
        """The pilot controls [rad] the force callback applies; assigning calls :meth:`set_controls`."""
        return self._controls

    @controls.setter
    def controls(self, value: PilotControls | Sequence[float]) -> None:
        """``set_controls(value)``: clipped to the control travel."""
        self.set_controls(value)

    def set_controls(self, value: PilotControls | Sequence[float] | np.ndarray, *, clip: bool = True,
                     check: bool = True) -> PilotControls:
        """Set the pilot controls [rad]; a tuple is (theta_0, theta_1s, theta_1c, theta_0t).

        Values outside the airframe's control travel are clipped (a pilot hits the stop) unless
        ``clip=False``, which raises a ValueError instead.  ``check=False`` takes the values as they are
        (trim and linearisation probe beyond the travel and report it afterwards).
        """
        vals = value.as_tuple() if isinstance(value, PilotControls) else tuple(float(v) for v in value)
        if len(vals) != 4:
            raise ValueError(f"controls: expected 4 values {CONTROL_NAMES}, got {len(vals)}")
        if check:
            out = []
            for name, v, lo, hi in zip(CONTROL_NAMES, vals, self.control_min, self.control_max, strict=True):
                if not math.isfinite(v):
                    raise ValueError(f"controls.{name} = {v}: must be finite")
                if v < lo or v > hi:
                    if not clip:
                        raise ValueError(f"controls.{name} = {v:.4f} rad: outside the travel "
                                         f"[{lo:.4f}, {hi:.4f}] rad")
                    v = min(max(v, lo), hi)
                out.append(v)
            vals = tuple(out)
        self._controls = self.helicopters[0].controls = PilotControls(*vals)
        if self._fast is not None:
            self._fast.controls[:] = vals
        return self._controls

    def freeze_aero(self, on: bool) -> None:
        """Hold the rotor and airframe loads at their present values (body-fixed), or release them."""
        self._frozen_aero = tuple(float(v) for v in self.data.ctrl[names.CTRL_HELICOPTER]) if on else None
        self._fast_push()

    @property
    def wind(self) -> tuple[float, float, float]:
        """The air's velocity now, earth NED [m/s] (the steady wind unless :meth:`set_wind` changed it)."""
        return self._wind_ned

    def set_wind(self, ned: Sequence[float], parts: Sequence[Sequence[float]] | None = None,
                 load: Sequence[float] | None = None) -> None:
        """Set the air's velocity, earth NED [m/s], from the next evaluation: ``ned`` at the CG; ``parts`` at
        each part of :meth:`Helicopter.part_positions` in its order (None: the CG's everywhere); ``load`` at
        the load (None: the CG's)."""
        w = tuple(float(x) for x in ned)
        self._wind_ned = w
        self._wind_world = (w[0], -w[1], -w[2])
        # the parts' air relative to the CG's, NED; turned into body axes at each evaluation
        self._part_air = None if parts is None else [(p[0] - w[0], p[1] - w[1], p[2] - w[2]) for p in parts]
        self._load_air = None if load is None else (float(load[0]), -float(load[1]), -float(load[2]))
        if self._fast is not None:
            hotpath.set_air(self._fast, self._wind_world, self._part_air, self._load_air)

    @property
    def part_winds(self) -> dict[str, tuple[float, float, float]]:
        """The air's velocity at each part and at the load now, earth NED [m/s]."""
        w = self._wind_ned
        names_ = list(self.helicopter.part_positions())
        out = {n: w for n in names_}
        if self._part_air is not None:
            out = {n: (w[0] + d[0], w[1] + d[1], w[2] + d[2]) for n, d in zip(names_, self._part_air, strict=True)}
        la = self._load_air
        out["load"] = w if la is None else (la[0], -la[1], -la[2])
        if self._wake_on:  # the rotor's slipstream at the load (world), at the last evaluation
            wk = tuple(self._fast.load_wake) if self._sling_load_compiled else self._load_wake
            a = out["load"]
            out["load"] = (a[0] + wk[0], a[1] - wk[1], a[2] - wk[2])
        return out

    # ------------------------------------------------------------------ the force callback

    def _apply_forces(self) -> None:
        d = self.data
        ctrl = d.ctrl
        kinematics = None  # the helicopter's, as the rotor's part read them, for the load's part
        # lam: the slipstream blows with the rotor's last inflow, unless its loads are off (then it blows nothing)
        if self._frozen_aero is not None:
            ctrl[names.CTRL_HELICOPTER] = self._frozen_aero
            self.helicopters[0].hold_rotor_states()
            lam = self.helicopter.rotor.lam
        elif self._aero:
            kinematics = self.helicopters[0].apply_wrench(self._wind_world, part_air=self._part_air)
            lam = self.helicopter.rotor.lam
        else:
            ctrl[names.CTRL_MAIN_ROTOR] = 0.0
            ctrl[names.CTRL_TAIL_ROTOR] = 0.0
            ctrl[names.CTRL_AIRFRAME] = self._applied_wrench
            self.helicopters[0].hold_rotor_states()
            if self._quiet:  # aerodynamics off, and no sling or load force from Python
                return
            lam = 0.0
        if self.sling is not None:
            self._apply_sling_load(lam, kinematics)

    def _apply_sling_load(self, lam: float, kinematics=None) -> None:
        """The sling's and the load's part of the callback: the load's air is the wind (or the air field's at the
        load) plus the rotor's slipstream there (``wind.rotor_wake``), for the main rotor's inflow ratio ``lam``
        of this evaluation."""
        d = self.data
        self.sling.apply(d)
        wind = self._wind_world if self._load_air is None else self._load_air
        if self._wake_on:
            wk = self._load_wake = self.helicopters[0].wake_velocity(d.xpos[self.load.bid].tolist(),
                                                                     self._wind_world, lam)
            wind = (wind[0] + wk[0], wind[1] + wk[1], wind[2] + wk[2])
        self.loads[0].apply(wind, kinematics)
        if self._rope_k:
            self._apply_rope_drag(lam)

    def _apply_rope_drag(self, lam: float) -> None:
        """The rope's drag (model/aero/rope.py): its load's share on the load, its hook's on the airframe wrench
        (body FRD at the CG), for the CG's air at the hook and the load's at the load, and the slipstream."""
        d, h = self.data, self.helicopters[0]
        vx, vy, vz, o0, o1, o2 = h.velocity()
        xm = d.xmat[self.hid].tolist()
        # the hook's velocity: the CG's plus omega x r (omega in world axes: R omega_body)
        w0, w1, w2 = (xm[0] * o0 + xm[1] * o1 + xm[2] * o2, xm[3] * o0 + xm[4] * o1 + xm[5] * o2,
                      xm[6] * o0 + xm[7] * o1 + xm[8] * o2)
        hook, cg = d.site_xpos[self.hook_sid].tolist(), d.xpos[self.hid].tolist()
        r0, r1, r2 = hook[0] - cg[0], hook[1] - cg[1], hook[2] - cg[2]
        v_hook = (vx + (w1 * r2 - w2 * r1), vy + (w2 * r0 - w0 * r2), vz + (w0 * r1 - w1 * r0))
        ww = self._wind_world
        wake = (lambda p: h.wake_velocity(p, ww, lam)) if self._wake_on else None
        fh, fl = rope_drag(self._rope_k, hook, d.site_xpos[self.sling.attach_sid].tolist(), v_hook,
                           self.sling.load_velocity(d), ww, ww if self._load_air is None else self._load_air, wake)
        row = d.xfrc_applied[self.load.bid]
        if self.load.has_drag:  # the load's own drag is in the row already
            fl = [row[0] + fl[0], row[1] + fl[1], row[2] + fl[2]]
        row[0:3] = fl
        # world -> body FLU (R^T f) -> FRD, and its moment r_hook x F about the CG
        b0 = xm[0] * fh[0] + xm[3] * fh[1] + xm[6] * fh[2]
        b1 = -(xm[1] * fh[0] + xm[4] * fh[1] + xm[7] * fh[2])
        b2 = -(xm[2] * fh[0] + xm[5] * fh[1] + xm[8] * fh[2])
        rx, ry, rz = self._hook_frd
        c, a = d.ctrl, names.CTRL_AIRFRAME.start
        c[a:a + 6] = (c[a] + b0, c[a + 1] + b1, c[a + 2] + b2, c[a + 3] + (ry * b2 - rz * b1),
                      c[a + 4] + (rz * b0 - rx * b2), c[a + 5] + (rx * b1 - ry * b0))

    def _python_part(self) -> None:
        """What the compiled callback hands back: everything (a simulator it cannot take), or the sling and
        the load it does not cover."""
        if self._fast.mode == hotpath.MODE_PYTHON:
            self._apply_forces()
        else:
            # the inflow the C code has just computed (none while the rotor's loads are off, as _apply_forces)
            self._apply_sling_load(0.0 if self._fast.mode == hotpath.MODE_APPLIED else self._fast.lam)

    # ------------------------------------------------------------------ state accessors

    def flight_state(self) -> FlightState:
        """The helicopter's flight-mechanics state, read from ``qpos``/``qvel`` (current after a step)."""
        if self._callback_error is not None:
            self._raise_callback_error()
        return self.helicopters[0].flight_state(self._wind_ned)

    def body_accelerations(self) -> tuple[np.ndarray, np.ndarray]:
        """The helicopter's (linear acceleration NED [m/s^2], angular acceleration body FRD [rad/s^2])."""
        a = self.named.qacc[names.HELICOPTER]
        return frames.world_to_ned(a[0:3]), frames.flu_to_frd(a[3:6])

    def sling_state(self) -> SlingState:
        """Sling tension, length and the HALAS cable angles (eqs. 13, 21-23)."""
        d = self.data
        # world (NWU) -> NED negates y and z, as frames.world_to_ned does, here on floats
        hx, hy, hz = d.site_xpos[self.hook_sid].tolist()
        hook = (hx, -hy, -hz)
        if self.sling is None:
            nan = float("nan")
            return SlingState(0.0, nan, nan, nan, (nan,) * 3, (nan,) * 3, hook)
        ex, ey, ez = d.site_xpos[self.sling.attach_sid].tolist()
        lx, ly, lz = d.xpos[self.load.bid].tolist()
        vx, vy, vz = self.sling.load_velocity(d)
        xc = (ex - hx, -ey - -hy, -ez - -hz)  # HALAS eq. 11: attachment less hook, NED
        xm = d.xmat[self.hid]
        # heading: dcm_to_euler's atan2(R_FE[1, 0], R_FE[0, 0]), with R_FE = S R_BW S read off the xmat
        psi = math.atan2(0.0 - float(xm[3]), float(xm[0]))  # 0 - x: the +0.0 the matrix product gives for 0
        theta_c, phi_c = cable_angles(xc, psi)[:2]
        return SlingState(self.sling_tension(), float(np.linalg.norm(xc)), theta_c, phi_c,
                          (lx, -ly, -lz), (float(vx), -float(vy), -float(vz)), hook)

    def set_load_mass(self, mass: float) -> None:
        """Change the load's mass [kg] during a run (a person hooked on; cargo released), its inertia scaled
        with it, and the elastic sling's damping with it (HALAS eq. 18)."""
        if self.load is None or self.sling is None:
            raise ValueError("set_load_mass: no load")
        m = self.model
        bid = self.load.bid
        scale = mass / float(m.body_mass[bid])
        m.body_mass[bid] = mass
        m.body_inertia[bid] *= scale
        self.load.mass = float(mass)
        self.sling.load_mass_changed()

    def cable_measurement(self) -> CableMeasurement:
        """The cable angles and their rates in the heading frame, and the load's position relative to the hook
        (HALAS eqs. 21-25), from the hook and the load's attachment point, for any sling (NaN without one)."""
        if self.sling is None:
            nan = float("nan")
            return CableMeasurement(nan, nan, nan, nan, (nan, nan, nan))
        m, d = self.model, self.data
        hook_w = d.site_xpos[self.hook_sid]
        end_w = d.site_xpos[self.sling.attach_sid]
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, self.hook_sid, vel, 0)
        v_hook = vel[3:6].copy()
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_SITE, self.sling.attach_sid, vel, 0)
        v_end = vel[3:6]
        xc = frames.world_to_ned(end_w - hook_w)  # HALAS eq. 11
        xcd = frames.world_to_ned(v_end - v_hook)
        r_fe = frames.mj_xmat_to_dcm(d.xmat[self.hid])
        phi, theta, psi = frames.dcm_to_euler(r_fe)
        p, q, r = frames.flu_to_frd(self.helicopters[0].velocity()[3:6]) if self.mount == "free" else (0.0, 0.0, 0.0)
        psid = frames.euler_rates(phi, theta, p, q, r)[2]
        th_c, ph_c, th_cd, ph_cd, rel = cable_angles(xc, psi, xcd, psid)
        return CableMeasurement(float(th_c), float(ph_c), float(th_cd), float(ph_cd), tuple(float(v) for v in rel))

    @property
    def tension(self) -> float:
        """Tension at the hook [N] (>= 0); 0 without a load."""
        return self.sling_tension()

    def sling_tension(self) -> float:
        """Tension at the hook [N] (>= 0)."""
        return self.sling.tension(self.data) if self.sling is not None else 0.0

    def segment_tensions(self) -> np.ndarray:
        """Tension in each sling element, hook first [N], shape (N,) (a tendon: one value)."""
        if self.sling is None:
            return np.array([0.0])
        return self.sling.segment_tensions(self.data)

    def leg_tensions(self) -> np.ndarray:
        """Tension in each leg of the sling [N], shape (legs,): one rope's is its tension at the hook (0 without
        a load)."""
        return self.suspensions[0].leg_tensions() if self.suspensions else np.array([0.0])

    def leg_points(self) -> np.ndarray:
        """A bridle's lines as their two ends, earth NED [m], shape (lines, 2, 3); (0, 2, 3) for one rope."""
        return self.suspensions[0].leg_points() if self.suspensions else np.zeros((0, 2, 3))

    def hook_reaction(self) -> tuple[np.ndarray, np.ndarray]:
        """Force of the sling on the helicopter at the hook [N] and its moment about the CG [N m], body FRD
        (:meth:`slung_mj.model.parts.SuspensionPart.hook_reaction`); zeros without a sling."""
        if not self.suspensions:
            return np.zeros(3), np.zeros(3)
        return self.suspensions[0].hook_reaction()

    def sling_points(self) -> np.ndarray:
        """The sling as a polyline from the hook to the load attachment, earth NED [m], shape (K, 3), or (0, 3)."""
        return self.suspensions[0].sling_points() if self.suspensions else np.zeros((0, 3))

    def load_touches_helicopter(self) -> bool:
        """Whether the load is in contact with the helicopter now (a load strike), from MuJoCo's contacts."""
        if self.load is None:
            return False
        m, d = self.model, self.data
        lb, hb = self.load.bid, self.hid
        for i in range(d.ncon):
            c = d.contact[i]
            bodies = {int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])}
            if bodies == {lb, hb}:
                return True
        return False

    def load_quaternion(self) -> np.ndarray:
        """The load's attitude, MuJoCo world, quaternion w-x-y-z (identity without a load)."""
        return self.loads[0].quaternion() if self.loads else np.array((1.0, 0.0, 0.0, 0.0))

    def rotor_state(self) -> RotorState:
        """Main- and tail-rotor quantities from the last force evaluation."""
        if self.compiled_callback:
            hotpath.sync(self._fast, self.helicopter)
        return self.helicopter.rotor_state()

    # ------------------------------------------------------------------ setting the state

    def set_state(self, *, position: Sequence[float] = (0.0, 0.0, -30.0), euler: Sequence[float] = (0.0, 0.0, 0.0),
                  velocity_body: Sequence[float] = (0.0, 0.0, 0.0), rates: Sequence[float] = (0.0, 0.0, 0.0),
                  hang_load: bool = True, forward: bool = True) -> None:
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

        Raises:
            SimulatorClosedError: after :meth:`close` (before the state is touched).
        """
        self._check_open("set_state")
        m, d = self.model, self.data
        pos_w = frames.ned_to_world(position)
        r_fe = frames.euler_to_dcm(*euler)
        quat = frames.dcm_to_mj_quat(r_fe)
        v_e = r_fe @ np.asarray(velocity_body, float)
        om_b = frames.frd_to_flu(rates)
        if self.mount == "free":
            q = self.named.qpos[names.HELICOPTER]
            v = self.named.qvel[names.HELICOPTER]
            q[0:3] = pos_w
            q[3:7] = quat
            v[0:3] = frames.ned_to_world(v_e)
            v[3:6] = om_b
        else:
            if self.mount == "translating":
                self.named.qpos[names.HELICOPTER] = pos_w - m.body_pos[self.hid]
                self.named.qvel[names.HELICOPTER] = frames.ned_to_world(v_e)
            if any(abs(x) > 0 for x in euler) and self.mount != "free":
                raise ValueError("euler: a fixed or translating helicopter keeps its level attitude")
        mujoco.mj_kinematics(m, d)
        if self.sling is not None and hang_load:
            rates_frd = np.asarray(rates, float)
            hook_w = d.site_xpos[self.hook_sid].copy()
            v_hook_e = v_e + r_fe @ np.cross(rates_frd, self.config.hook_position)
            self.sling.hang(d, hook_w, frames.ned_to_world(v_hook_e), r_fe, rates_frd)
        if forward:
            mujoco.mj_forward(m, d)
