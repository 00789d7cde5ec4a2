"""The parts of a built rig (:mod:`slung_mj.model.rig`) and their readers: each helicopter, suspension and load
where it sits in the compiled model, what it reads off ``MjData`` and what it writes in the force callback.

A :class:`~slung_mj.model.sim.Simulator` holds the default rig's parts (one of each) and its readers
(``flight_state``, ``hook_reaction``, ``sling_points``, ``load_quaternion``) call the first ones; a
:class:`~slung_mj.model.rig.Rig` holds any number.  Frames: MuJoCo world z-up (NWU) where the model is read;
the readers give flight mechanics in body FRD and earth NED, Euler 3-2-1.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from .. import frames
from . import names
from .aero.wake import RotorWake
from .helicopter import Helicopter
from .state import CONTROL_NAMES, FlightState, PilotControls

if TYPE_CHECKING:
    from collections.abc import Sequence

    from .load import LoadModel
    from .rig import HelicopterSpec, RigSpec
    from .sling import SlingBase

__all__ = ["HelicopterPart", "SuspensionPart", "LoadPart", "make_parts"]


class HelicopterPart:
    """One helicopter of a built rig: where it sits in the model, its rotor and airframe models, its readers.

    Attributes:
        name, prefix: its name and its elements' name prefix (``""`` where the rig has one helicopter).
        config, mount: as its :class:`~slung_mj.model.rig.HelicopterSpec`.
        helicopter: its :class:`~slung_mj.model.helicopter.Helicopter` (rotors, airframe aerodynamics).
        bid, hook_sid: its body's and its hook site's ids.
        ctrl: the slots of its 14 actuators in ``ctrl`` (``names.HELICOPTER_ACTUATORS`` order).
        qadr, vadr: its joint's first ``qpos`` and ``qvel`` address (-1 for the fixed mount).
        controls: the pilot controls its callback applies [rad] (:meth:`set_controls`; a Simulator's
            ``set_controls`` sets them too, after its own checks).
    """

    def __init__(self, spec: HelicopterSpec, name: str, prefix: str, model: mujoco.MjModel, data: mujoco.MjData,
                 helicopter: Helicopter | None = None):
        self.name, self.prefix, self.config, self.mount = name, prefix, spec.config, spec.mount
        self.data = data
        self.helicopter = helicopter if helicopter is not None else Helicopter(spec.config)
        self.bid = model.body(prefix + names.HELICOPTER).id
        self.hook_sid = model.site(prefix + names.HOOK).id
        first = model.actuator(prefix + names.HELICOPTER_ACTUATORS[0]).id
        n = len(names.HELICOPTER_ACTUATORS)
        # Helicopter.wrench's 14 values go to ctrl[self.ctrl] as one slice: they must be contiguous, in order
        want = tuple(prefix + a for a in names.HELICOPTER_ACTUATORS)
        if tuple(model.actuator(first + i).name for i in range(n)) != want:
            raise ValueError(f"helicopter {name!r}: its actuators are not {want} in ctrl order")
        self.ctrl = slice(first, first + n)
        self.qadr = self.vadr = -1
        if spec.mount != "fixed":
            jnt = int(model.body_jntadr[self.bid])
            self.qadr, self.vadr = int(model.jnt_qposadr[jnt]), int(model.jnt_dofadr[jnt])
        self.controls = PilotControls()
        self.hub_sid = model.site(prefix + names.MAIN_HUB).id
        #: its main rotor's states (``names.rotor_actuators``: a dynamic inflow's, then a flapping's): their ctrl
        #: slots (the rates) and their act slots (the states), or None with the quasi-steady rotor
        self.rotor_ctrl = self.rotor_act = None
        if states := names.rotor_actuators(spec.config.airframe.main_rotor):
            i = model.actuator(prefix + states[0]).id
            a = int(model.actuator_actadr[i])
            self.rotor_ctrl, self.rotor_act = slice(i, i + len(states)), slice(a, a + len(states))
        #: its main rotor's slipstream (wind.rotor_wake), or None
        self.wake = RotorWake(self.helicopter.rotor.R) if spec.config.wind.rotor_wake else None

    def wake_velocity(self, point_world: Sequence[float], wind_world: Sequence[float],
                      lam: float) -> tuple[float, float, float]:
        """The velocity its main rotor's slipstream induces at ``point_world`` (MuJoCo world [m/s]), for the
        steady air ``wind_world`` (MuJoCo world [m/s]) that convects it and the rotor's uniform inflow ratio
        ``lam`` (lambda_0, of its last evaluation); zeros without :attr:`wake`."""
        if self.wake is None:
            return (0.0, 0.0, 0.0)
        d = self.data
        sm = d.site_xmat[self.hub_sid].tolist()
        vx, vy, vz = self.velocity()[:3]
        air = (wind_world[0] - vx, wind_world[1] - vy, wind_world[2] - vz)
        # the hub site's z axis is the shaft's, down the slipstream
        return self.wake.velocity(point_world, d.site_xpos[self.hub_sid].tolist(), (sm[2], sm[5], sm[8]), air,
                                  lam * self.helicopter.rotor.tip)

    def main_rotor_force_world(self) -> np.ndarray:
        """The main rotor's force on the airframe from the last evaluation, MuJoCo world (z up) [N], (3,): its
        hub-force actuators' values (shaft axes) turned by the hub site's frame, which is the shaft axes'."""
        d = self.data
        return d.site_xmat[self.hub_sid].reshape(3, 3) @ d.ctrl[self.ctrl][:3]

    def set_controls(self, value: PilotControls | Sequence[float]) -> PilotControls:
        """Set :attr:`controls` [rad], (theta_0, theta_1s, theta_1c, theta_0t), clipped to the control travel.

        Raises:
            ValueError: not 4 values, or one not finite.
        """
        vals = value.as_tuple() if isinstance(value, PilotControls) else tuple(float(v) for v in value)
        if len(vals) != 4 or not all(math.isfinite(v) for v in vals):
            raise ValueError(f"controls: expected 4 finite values {CONTROL_NAMES}, got {vals}")
        h = self.helicopter
        self.controls = PilotControls(*(min(max(v, lo), hi) for v, lo, hi in
                                        zip(vals, h.control_min, h.control_max, strict=True)))
        return self.controls

    def velocity(self) -> tuple[float, ...]:
        """(vx, vy, vz) of the CG, MuJoCo world [m/s], and (wx, wy, wz), body FLU [rad/s], as floats."""
        d, b = self.data, self.vadr
        if self.mount == "free":
            return tuple(d.qvel[b:b + 6].tolist())
        if self.mount == "translating":
            return (*d.qvel[b:b + 3].tolist(), 0.0, 0.0, 0.0)
        return (0.0,) * 6

    def apply_wrench(self, wind_world: Sequence[float], aero: bool = True,
                     part_air: Sequence[Sequence[float]] | None = None):
        """Write its 14 actuator values: the rotor, tail-rotor and airframe loads (Helicopter.wrench) for its
        :attr:`controls` and its velocity relative to the air ``wind_world`` (MuJoCo world [m/s]); zeros with
        ``aero`` off.  ``part_air``: the air at each of the helicopter's parts relative to the CG's, earth NED
        [m/s] (None: the CG's air everywhere).  Returns its rotation matrix (row-major, 9 floats) and angular
        velocity (body FLU, 3 floats) as it read them, for the load's part of the same evaluation (None with
        ``aero`` off)."""
        d = self.data
        if not aero:
            d.ctrl[self.ctrl] = 0.0
            self.hold_rotor_states()
            return None
        xm = d.xmat[self.bid].tolist()
        vw0, vw1, vw2, o0, o1, o2 = self.velocity()
        ww0, ww1, ww2 = wind_world
        a0, a1, a2 = vw0 - ww0, vw1 - ww1, vw2 - ww2
        # world -> body FLU (R^T a) -> FRD
        u = xm[0] * a0 + xm[3] * a1 + xm[6] * a2
        v = -(xm[1] * a0 + xm[4] * a1 + xm[7] * a2)
        w = -(xm[2] * a0 + xm[5] * a1 + xm[8] * a2)
        local = None
        if part_air is not None:
            # NED -> world NWU -> body FLU (R^T) -> FRD
            local = [(xm[0] * dn - xm[3] * de - xm[6] * dd, -(xm[1] * dn - xm[4] * de - xm[7] * dd),
                      -(xm[2] * dn - xm[5] * de - xm[8] * dd)) for dn, de, dd in part_air]
        rotor = self.helicopter.rotor
        if self.rotor_act is not None:
            rotor.dynamic_state = d.act[self.rotor_act].tolist()
        # the hub's height above the ground plane (MuJoCo world z up; the scene's ground is the plane z = 0)
        d.ctrl[self.ctrl] = self.helicopter.wrench(u, v, w, o0, -o1, -o2, self.controls.as_tuple(), local,
                                                   float(d.site_xpos[self.hub_sid, 2]))
        if self.rotor_act is not None:
            d.ctrl[self.rotor_ctrl] = rotor.dynamic_rate
            if rotor.hold_steady:  # the states at their equilibrium for this state of the aircraft (a trim)
                d.act[self.rotor_act] = rotor.dynamic_state
        return xm, (o0, o1, o2)

    def hold_rotor_states(self) -> None:
        """Hold its rotor's states (a dynamic inflow's, a flapping's) where they are (their rates zero: the
        rotor's loads are off or frozen); nothing with the quasi-steady rotor."""
        if self.rotor_ctrl is not None:
            self.data.ctrl[self.rotor_ctrl] = 0.0

    def flight_state(self, wind_ned: Sequence[float] = (0.0, 0.0, 0.0)) -> FlightState:
        """Its flight-mechanics state from ``qpos``/``qvel`` (current after a step); ``wind_ned``: the air's
        velocity, earth NED [m/s], for the airspeed."""
        d = self.data
        if self.mount == "free":
            # the same numbers as the general path below, without its array round trips: world (NWU) -> NED
            # and FLU -> FRD negate y and z, as frames.world_to_ned and flu_to_frd do
            a, b = self.qadr, self.vadr
            px, py, pz, *quat = d.qpos[a:a + 7].tolist()
            vx, vy, vz, ox, oy, oz = d.qvel[b:b + 6].tolist()
            rows = frames.mj_quat_to_dcm_rows(quat)
            r_fe = np.array(rows)
            v_e = np.array([vx, -vy, -vz])
            v_b = r_fe.T @ v_e
            air_b = r_fe.T @ (v_e - np.asarray(wind_ned))
            return FlightState(t=float(d.time), position=(px, -py, -pz), euler=frames.dcm_rows_to_euler(rows),
                               velocity_body=tuple(v_b.tolist()), rates=(ox, -oy, -oz),
                               velocity_earth=(vx, -vy, -vz), airspeed_body=tuple(air_b.tolist()))
        r_fe = frames.mj_xmat_to_dcm(d.xmat[self.bid])
        pos_w = d.xpos[self.bid]
        vw = d.qvel[self.vadr:self.vadr + 3] if self.mount == "translating" else np.zeros(3)
        phi, theta, psi = frames.dcm_to_euler(r_fe)
        pos = frames.world_to_ned(pos_w)
        v_e = frames.world_to_ned(vw)
        v_b = r_fe.T @ v_e
        air_b = r_fe.T @ (v_e - np.asarray(wind_ned))
        rates = frames.flu_to_frd(np.zeros(3))
        return FlightState(
            t=float(d.time), position=tuple(float(x) for x in pos), euler=(phi, theta, psi),
            velocity_body=tuple(float(x) for x in v_b), rates=tuple(float(x) for x in rates),
            velocity_earth=tuple(float(x) for x in v_e), airspeed_body=tuple(float(x) for x in air_b))


class LoadPart:
    """One load of a built rig, its model and its readers.

    Attributes:
        name, prefix: its name and its elements' name prefix (``""`` where the rig has one load).
        model: its :class:`~slung_mj.model.load.LoadModel`.
        sling, helicopter: its first suspension's sling and helicopter (the sling gives the load's velocity;
            a box's swivel ties it to that helicopter; under a spreader bar, the helicopter of the bar's first
            rope).
    """

    def __init__(self, name: str, prefix: str, load: LoadModel, sling: SlingBase, helicopter: HelicopterPart,
                 data: mujoco.MjData):
        self.name, self.prefix, self.model, self.sling, self.helicopter = name, prefix, load, sling, helicopter
        self.data = data

    def quaternion(self) -> np.ndarray:
        """Its attitude, MuJoCo world, quaternion w-x-y-z, shape (4,)."""
        return np.array(self.data.xquat[self.model.bid], dtype=float)

    def position(self) -> np.ndarray:
        """Its CG, earth NED [m], shape (3,)."""
        return frames.world_to_ned(self.data.xpos[self.model.bid])

    def apply(self, wind_world: Sequence[float], kinematics=None) -> None:
        """Write its drag (and a box's yaw link through the hook) for the air ``wind_world`` (MuJoCo world [m/s]);
        ``kinematics``: its helicopter's (rotation matrix, angular velocity) as
        :meth:`HelicopterPart.apply_wrench` returns them (None: read here)."""
        d, sling, load = self.data, self.sling, self.model
        air = None
        if load.has_drag:
            lv = sling.load_velocity(d)
            ww0, ww1, ww2 = wind_world
            air = (lv[0] - ww0, lv[1] - ww1, lv[2] - ww2)
        if kinematics is None:
            _, _, _, o0, o1, o2 = self.helicopter.velocity()
            kinematics = d.xmat[self.helicopter.bid].tolist(), (o0, o1, o2)
        load.apply(d, air, kinematics[0], kinematics[1], sling)


class SuspensionPart:
    """One suspension of a built rig: its sling from its helicopter's hook to its load, and its readers.

    Attributes:
        name, prefix: its name and its elements' name prefix (``""`` where the rig has one suspension).
        sling: its :class:`~slung_mj.model.sling.SlingModel`; helicopter, load: the parts it joins (helicopter
            None: the line from a spreader bar's lower lug, which holds no hook).
    """

    def __init__(self, name: str, prefix: str, sling: SlingBase, helicopter: HelicopterPart | None, load: LoadPart,
                 data: mujoco.MjData):
        self.name, self.prefix, self.sling, self.helicopter, self.load = name, prefix, sling, helicopter, load
        self.data = data

    def tension(self) -> float:
        """Tension at the hook [N] (>= 0)."""
        return self.sling.tension(self.data)

    def segment_tensions(self) -> np.ndarray:
        """Tension in each sling element, hook first [N], shape (N,) (a tendon: one value)."""
        return self.sling.segment_tensions(self.data)

    def hook_reaction(self) -> tuple[np.ndarray, np.ndarray]:
        """Force of the sling on its helicopter at the hook [N] and its moment about the CG [N m], body FRD.

        Tendon slings: tension along the sling (HALAS eq. 14).  Chain: the joint force MuJoCo computes
        between the helicopter and the first link (``cfrc_int``), so it includes the link's inertia.  The moment
        adds the yaw moment the hook carries (a box's: the rope's torsion, or a swivel's friction; it acts about
        world z, ``tau`` on the load and ``-tau`` on the helicopter).
        """
        d = self.data
        if self.helicopter is None:
            raise ValueError(f"suspension {self.name!r} hangs from a spreader bar, not from a hook")
        r_fe = frames.mj_xmat_to_dcm(d.xmat[self.helicopter.bid])
        if self.sling.tandem:  # two hooks: each one's force at its own arm
            f_hooks = [r_fe.T @ frames.world_to_ned(f) for f in self.sling.hook_forces(d)]
            f_body = np.sum(f_hooks, axis=0)
            moment = np.sum([np.cross(r, f) for r, f in zip(self.sling.hooks_frd, f_hooks, strict=True)], axis=0)
        else:
            f_world = self.sling.hook_force(d)
            f_body = r_fe.T @ frames.world_to_ned(f_world)
            (rx, ry, rz), (fx, fy, fz) = self.helicopter.config.hook_position, f_body.tolist()
            # r x F written out: the products and differences np.cross forms, without its array overhead
            moment = np.array([ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx])
        load = self.load.model
        if load._yaw_link and self.load.sling is self.sling:
            # -tau about world z (up) on the helicopter is +tau about NED z (down), in body axes
            moment = moment + r_fe.T @ np.array([0.0, 0.0, float(d.xfrc_applied[load.bid, 5])])
        return f_body, moment

    def leg_tensions(self) -> np.ndarray:
        """Tension in each leg [N], shape (legs,) (one rope: its tension at the hook)."""
        return self.sling.leg_tensions(self.data)

    def leg_points(self) -> np.ndarray:
        """A bridle's lines (main lines, then legs) as their two ends, top first, earth NED [m], shape
        (lines, 2, 3); (0, 2, 3) for one rope (its polyline is :meth:`sling_points`)."""
        pts = self.sling.leg_points(self.data)
        return frames.world_to_ned(pts.reshape(-1, 3)).reshape(pts.shape)

    def sling_points(self) -> np.ndarray:
        """The sling as a polyline from the hook to the load attachment, earth NED [m], shape (K, 3)."""
        d = self.data
        pts = [d.site_xpos[self.sling.hook_sid], *self.sling.points(d), d.site_xpos[self.sling.attach_sid]]
        return frames.world_to_ned(np.array(pts))


def make_parts(rig: RigSpec, model: mujoco.MjModel, data: mujoco.MjData, slings: Sequence[SlingBase],
               helicopters: Sequence[Helicopter] | None = None) -> tuple[tuple, tuple, tuple]:
    """The built parts of ``rig`` in ``model``/``data``: (helicopters, suspensions, loads), each a tuple of
    :class:`HelicopterPart`, :class:`SuspensionPart`, :class:`LoadPart` in the rig's order.  ``slings``: the
    bound slings of :func:`~slung_mj.model.rig.build_rig_model`; ``helicopters``: their rotor and airframe
    models (None: new ones)."""
    helis = tuple(HelicopterPart(h, rig.name("helicopter", i), rig.prefix("helicopter", i), model, data,
                                 None if helicopters is None else helicopters[i])
                  for i, h in enumerate(rig.helicopters))
    loads = []
    for j in range(len(rig.loads)):
        k = rig.holders(j)[0]
        loads.append(LoadPart(rig.name("load", j), rig.prefix("load", j), slings[k].load, slings[k],
                              helis[rig.top_helicopter(k)], data))
    suspensions = tuple(SuspensionPart(rig.name("suspension", k), rig.prefix("suspension", k), slings[k],
                                       helis[s.helicopter] if s.helicopter is not None else None, loads[s.load],
                                       data)
                        for k, s in enumerate(rig.suspensions))
    return helis, suspensions, tuple(loads)
