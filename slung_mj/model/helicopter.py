"""The helicopter: its MJCF sized from the airframe data, and the wrench of its rotors and airframe.

Compiled twin: ``slung_mj/model/_hotpath.c`` repeats Helicopter.wrench expression by expression, in Python's
order of evaluation (its wrench). A change here is made there too, in the same order, or
``tests/model/test_hotpath.py`` fails; a parameter it reads is a field of ``_hotpath_fields.h``. A change that moves
the numbers on purpose: re-record the golden runs with ``python tests/golden/golden.py --write`` and say so in
the commit.

The body is ``mjcf/helicopter.xml``: one free body whose rotor and airframe loads are 14 ``motor``
actuators (main-rotor hub force and moment in shaft axes, tail-rotor thrust and torque, fuselage and
empennage force and moment at the CG in FRD).  :class:`Helicopter` computes the actuator values from the
body's velocity relative to the air and its rates (Padfield 2007, ch. 3), in plain floats: the hot path.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from ..config import Airframe, Config
from . import names
from .aero.airframe import AirframeAero
from .aero.rotor import MainRotorModel, TailRotorModel
from .state import RotorState

if TYPE_CHECKING:
    from collections.abc import Sequence

MOUNTS = ("free", "fixed", "translating")


def frd_to_flu(v: Sequence[float]) -> list[float]:
    """Body FRD vector -> MuJoCo body FLU, as a list (for ``MjSpec`` fields)."""
    return [float(v[0]), -float(v[1]), -float(v[2])]


def shaft_site_quat(shaft_tilt: float) -> np.ndarray:
    """Quaternion of the hub site: shaft axes (FRD tilted forward by ``shaft_tilt``) in the FLU body frame."""
    c, s = math.cos(shaft_tilt), math.sin(shaft_tilt)
    r_shaft_frd = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])  # columns: shaft axes in FRD
    flip = np.diag([1.0, -1.0, -1.0])
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(flip @ r_shaft_frd, dtype=float).reshape(9))
    return q


def size_helicopter(spec: mujoco.MjSpec, cfg: Config, mount: str, position_world: Sequence[float],
                    prefix: str = "") -> None:
    """Mass, inertia, mount, sites and geoms of the helicopter in ``spec`` from the airframe data.

    Args:
        mount: ``free`` (6-DOF flight), ``fixed`` (welded to the world) or ``translating`` (3 slide joints).
        position_world: initial CG position, MuJoCo world (x north, y west, z up) [m].
        prefix: the helicopter's name prefix (``names.PART_PREFIX``: a rig of several; its elements, keyframe
            included, are those of ``mjcf/helicopter.xml`` with it), ``""`` in the default rig.
    """
    if mount not in MOUNTS:
        raise ValueError(f"mount = {mount!r}: allowed {', '.join(MOUNTS)}")
    af = cfg.airframe
    heli = spec.body(prefix + names.HELICOPTER)
    heli.pos = list(position_world)
    # mass and full inertia about the CG; FRD -> FLU flips the sign of the xz tensor element twice,
    # so MuJoCo's fullinertia "ixx iyy izz ixy ixz iyz" takes +Ixz (tensor element -Ixz in FRD).
    heli.mass = af.mass
    heli.ipos = [0.0, 0.0, 0.0]
    heli.fullinertia = [af.Ixx, af.Iyy, af.Izz, 0.0, af.Ixz, 0.0]
    heli.explicitinertial = True
    joint = heli.first_joint()
    hover = spec.key(prefix + names.KEY_HOVER)
    hover.qpos = [*position_world, 1.0, 0.0, 0.0, 0.0] if mount == "free" else []  # [] pads with qpos0
    if mount != "free":
        spec.delete(joint)
        if mount == "translating":
            for axis, a in (((1, 0, 0), "x"), ((0, 1, 0), "y"), ((0, 0, 1), "z")):
                heli.add_joint(name=prefix + names.HELICOPTER_SLIDE.format(axis=a), type=mujoco.mjtJoint.mjJNT_SLIDE,
                               axis=list(axis))
    _size_geoms(spec, cfg, prefix)
    spec.site(prefix + names.HOOK).pos = frd_to_flu(cfg.hook_position)


def add_rotor_states(spec: mujoco.MjSpec, rotor, prefix: str = "") -> None:
    """The main rotor's states (``names.rotor_actuators(rotor)``: its dynamic inflow's three, its flapping's two)
    in ``spec``: integrator actuators on the hub site with zero gain (no force), so that MuJoCo integrates them
    with the rest of the state and ``mjd_transitionFD`` sees them; the force callback writes their rates into
    ``ctrl``.  ``rotor``: the ``MainRotor`` configuration."""
    for name in names.rotor_actuators(rotor):
        spec.add_actuator(name=prefix + name, trntype=mujoco.mjtTrn.mjTRN_SITE, target=prefix + names.MAIN_HUB,
                          dyntype=mujoco.mjtDyn.mjDYN_INTEGRATOR, gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                          gainprm=[0.0] * 10, biastype=mujoco.mjtBias.mjBIAS_NONE, gear=[0.0] * 6,
                          ctrllimited=mujoco.mjtLimited.mjLIMITED_FALSE, actlimited=mujoco.mjtLimited.mjLIMITED_FALSE)


def _size_geoms(spec: mujoco.MjSpec, cfg: Config, prefix: str) -> None:
    af = cfg.airframe
    g = af.geometry
    mr, tr = af.main_rotor, af.tail_rotor
    hub = frd_to_flu(mr.hub_position)
    tail = frd_to_flu(tr.hub_position)
    spec.site(prefix + names.MAIN_HUB).pos = hub
    spec.site(prefix + names.MAIN_HUB).quat = shaft_site_quat(mr.shaft_tilt)
    spec.site(prefix + names.TAIL_HUB).pos = tail

    def geom(name: str) -> mujoco.MjsGeom:
        return spec.geom(prefix + name)

    geom("cabin").size = [g.fuselage_length / 2, g.fuselage_width / 2, g.fuselage_height / 2]
    geom("cabin").pos = [0.1 * g.fuselage_length, 0.0, 0.0]
    geom("canopy").size = [0.22 * g.fuselage_length, 0.42 * g.fuselage_width, 0.36 * g.fuselage_height]
    geom("canopy").pos = [0.38 * g.fuselage_length, 0.0, 0.06 * g.fuselage_height]
    geom("cabin_collision").size = [0.42 * g.fuselage_length, 0.42 * g.fuselage_width, 0.35 * g.fuselage_height]
    geom("cabin_collision").pos = [0.1 * g.fuselage_length, 0.0, 0.05 * g.fuselage_height]
    boom_start = [-0.3 * g.fuselage_length, 0.0, 0.2 * g.fuselage_height]
    geom("tail_boom").fromto = boom_start + [tail[0], 0.0, tail[2] - 0.3]
    geom("tail_boom").size = [0.06 * g.fuselage_height + 0.05, 0, 0]
    fin = next((s for s in af.surfaces if abs(s.roll_angle) > 0.7), None)
    if fin is not None:
        geom("fin").pos = frd_to_flu(fin.position)
        h = max(0.3, math.sqrt(fin.area))
        geom("fin").size = [max(0.5 * fin.area / h, 0.01), 0.03, 0.5 * h]  # drawn even when its area is 0
    tps = [s for s in af.surfaces if abs(s.roll_angle) <= 0.7]
    if tps:
        span = 2 * max(abs(s.position[1]) for s in tps) + 0.4
        area = sum(s.area for s in tps)
        geom("tailplane").pos = [tps[0].position[0], 0.0, -tps[0].position[2]]
        geom("tailplane").size = [max(0.5 * area / span * (2 if len(tps) == 1 else 1), 0.01), span / 2, 0.02]
    mast_h = hub[2] - 0.35 * g.fuselage_height
    geom("mast").pos = [hub[0], 0.0, 0.35 * g.fuselage_height + mast_h / 2]
    geom("mast").size = [0.12, max(mast_h / 2, 0.05), 0]
    geom("main_rotor_disc").pos = hub
    geom("main_rotor_disc").size = [mr.radius, 0.02, 0]
    geom("tail_rotor_disc").pos = tail
    geom("tail_rotor_disc").size = [tr.radius, 0.01, 0]
    zs = -g.skid_height
    for name, y in (("skid_left", g.skid_track / 2), ("skid_right", -g.skid_track / 2)):
        geom(name).fromto = [g.skid_length / 2, y, zs, -g.skid_length / 2, y, zs]


def engine_power(airframe: Airframe, main: float, tail: float) -> float:
    """Engine power [W] for the main- and tail-rotor shaft powers ``main``, ``tail`` [W]: through the
    transmission (``airframe.transmission_efficiency``), plus the accessories (``airframe.accessory_power``)."""
    return (main + tail) / airframe.transmission_efficiency + airframe.accessory_power


class Helicopter:
    """Main rotor, tail rotor and airframe aerodynamics: the 14 helicopter actuator values.

    Attributes:
        rotor, tail, airframe_aero: the models (``slung_mj.model.aero``), holding their last evaluation.
        control_min, control_max: the control travel [rad], Padfield's order and signs.
    """

    def __init__(self, config: Config):
        af, env = config.airframe, config.environment
        self.rotor = MainRotorModel(af.main_rotor, env.air_density, env.speed_of_sound)
        self.tail = TailRotorModel(af.tail_rotor, env.air_density)
        self.airframe_aero = AirframeAero(af, env.air_density)
        lo, hi = af.controls.as_arrays()
        self.control_min = tuple(lo)
        self.control_max = tuple(hi)
        mr = af.main_rotor
        self._hub = tuple(mr.hub_position)
        self._tail = tuple(af.tail_rotor.hub_position)
        self._parts = {"rotor": self._hub, "tail": self._tail, "fuselage": tuple(af.fuselage.position),
                       **{sf.name: tuple(sf.position) for sf in af.surfaces}}
        self._cs = (math.cos(mr.shaft_tilt), math.sin(mr.shaft_tilt))
        # shaft-axes roll rate seen by the rotor: cos(gamma_s) p + sin(gamma_s) r, or p as in Helisim
        self._rate_c = math.cos(mr.shaft_tilt) if mr.shaft_rate_coupling else 1.0
        self._rate_tilt = math.sin(mr.shaft_tilt) if mr.shaft_rate_coupling else 0.0
        self._tail_q = af.tail_rotor.pitch_rate_coupling
        # Helisim's yaw arm of the lateral hub force, h_R sin(gamma_s), less the arm x_hub that the hub site gives
        self._yaw_arm = (-mr.hub_position[2] * math.sin(mr.shaft_tilt) - mr.hub_position[0]) if mr.helisim_yaw_arm \
            else 0.0

    def part_positions(self) -> dict[str, tuple[float, float, float]]:
        """Body positions (FRD [m], from the CG) of the parts that see their own air: the main-rotor hub, the
        tail rotor, the fuselage reference point, then each surface by name (the order of ``local_air``)."""
        return self._parts

    def wrench(self, u: float, v: float, w: float, p: float, q: float, r: float, controls: Sequence[float],
               local_air: Sequence[Sequence[float]] | None = None, hub_height: float = math.inf) -> tuple:
        """The 14 actuator values (``names.HELICOPTER_ACTUATORS``) for the airspeed and rates of the CG.

        Args:
            u, v, w: velocity of the CG relative to the air, body FRD [m/s].
            p, q, r: body rates, FRD [rad/s].
            controls: (theta_0, theta_1s, theta_1c, theta_0t) [rad].
            local_air: optional air velocity at each part of :meth:`part_positions` relative to the air at the
                CG, body FRD [m/s] (gusts and turbulence seen at the part's own place); None: the same air.
            hub_height: the main-rotor hub's height above the ground [m] (its ground effect; infinite: none).
        """
        th0, th1s, th1c, th0t = controls
        # main rotor: hub velocity = V + omega x r_hub (minus the air's own motion there), then to shaft axes
        hx, hy, hz = self._hub
        uh = u + q * hz - r * hy
        vh = v + r * hx - p * hz
        wh = w + p * hy - q * hx
        if local_air is not None:
            da = local_air[0]
            uh, vh, wh = uh - da[0], vh - da[1], wh - da[2]
        c, s = self._cs
        f = self.rotor.compute(c * uh + s * wh, vh, -s * uh + c * wh, self._rate_c * p + self._rate_tilt * r, q,
                               th0, th1s, th1c, hub_height)
        if self._yaw_arm:
            dn = self._yaw_arm * f[1]  # extra body yaw moment, put into shaft axes (s dn, 0, c dn)
            f = (f[0], f[1], f[2], f[3] + s * dn, f[4], f[5] + c * dn)
        # tail rotor
        tx, ty, tz = self._tail
        ut = u + q * tz - r * ty if self._tail_q else u - r * ty
        vt, wt = v + r * tx - p * tz, w + p * ty - q * tx
        if local_air is not None:
            da = local_air[1]
            ut, vt, wt = ut - da[0], vt - da[1], wt - da[2]
        tt, tq = self.tail.compute(ut, vt, wt, th0t)
        af = self.airframe_aero.compute(u, v, w, p, q, r, None if local_air is None else local_air[2:])
        return (*f, tt, tq, *af)

    def rotor_state(self) -> RotorState:
        """Main- and tail-rotor quantities of the last evaluation."""
        mr, tr = self.rotor, self.tail
        return RotorState(mr.thrust, mr.ct, mr.inflow, mr.induced_velocity, mr.beta_0, mr.beta_1c, mr.beta_1s,
                          mr.advance_ratio, mr.power, mr.induced_power, mr.profile_power, mr.torque,
                          tr.thrust, tr.power, mr.vortex_ring, mr.ground_factor)
