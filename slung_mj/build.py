"""Configuration -> MjModel: the helicopter MJCF sized from the airframe, plus sling and load.

All model element names live here (:class:`Names`), so nothing else hard-codes them.

Sling models
------------
* ``rigid``: a spatial tendon hook -> load with an upper length limit L_0 and
  no lower one, i.e. an inextensible rope that goes slack in compression.
  Tension is the limit constraint force.
* ``elastic``: the same tendon, its tension written every step by the force
  callback as a tendon actuator: HALAS eqs. 14-20,
  ``F = c dL + d dLdot`` for ``dL > 0``, else 0, with ``d = 2 D sqrt(c m_L)``
  (eq. 18) and additionally ``F >= 0`` (a rope cannot push).
* ``chain``: N capsule links from the hook, each hung on a universal joint
  (a ball joint: free bending) and a slide joint along the link with a
  tension-only spring ``N EA / L_0`` (a fixed tendon with a dead band below the
  natural length: a shortened link is slack) and damping ``N d`` (N springs in
  series make the whole sling's c and d).  The link mass is ``mu L_0 / N``,
  after Cao's lumped-mass flexible sling (vibration seed, sec. 3.1).

Contact bits: 1 ground, 2 helicopter, 4 load, 8 sling.  The load touches the
ground and the helicopter; the sling touches only the ground.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from .config import Config

# mjcf/ is installed as the data package slung_mj.mjcf (see pyproject.toml)
try:
    from importlib.resources import files as _files

    MJCF_DIR = Path(str(_files("slung_mj.mjcf")))
except ModuleNotFoundError:
    MJCF_DIR = Path(__file__).resolve().parent.parent / "mjcf"
if not (MJCF_DIR / "scene.xml").exists():
    MJCF_DIR = Path(__file__).resolve().parent.parent / "mjcf"

MOUNTS = ("free", "fixed", "translating")


@dataclass(frozen=True)
class Names:
    helicopter: str = "helicopter"
    load: str = "load"
    hook: str = "hook"
    load_attach: str = "load_attach"
    main_hub: str = "main_rotor_hub"
    tail_hub: str = "tail_rotor_hub"
    cg: str = "cg"
    sling: str = "sling"
    sling_actuator: str = "sling_tension"
    sling_limit_sensor: str = "sling_limit_force"
    segment: str = "sling_{i}"


NAMES = Names()


def _frd(v) -> list[float]:
    """Body FRD vector -> MuJoCo body FLU."""
    return [float(v[0]), -float(v[1]), -float(v[2])]


def _quat_from_mat(r: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(r, dtype=float).reshape(9))
    return q


def shaft_site_quat(shaft_tilt: float) -> np.ndarray:
    """Quaternion of the hub site: shaft axes (FRD tilted forward by ``shaft_tilt``) in the FLU body frame."""
    c, s = math.cos(shaft_tilt), math.sin(shaft_tilt)
    r_shaft_frd = np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])  # columns: shaft axes in FRD
    flip = np.diag([1.0, -1.0, -1.0])
    return _quat_from_mat(flip @ r_shaft_frd)


def chain_timestep(cfg: Config) -> float:
    """Stable step for the chain's axial springs (explicit in MuJoCo): base / ceil(base omega_max).

    omega_max ~ 2 sqrt(k_s / m_s) is the highest axial mode of N equal masses on
    springs of stiffness k_s = N EA / L.
    """
    s = cfg.sling
    n = s.segments
    k_s = n * s.axial_stiffness / s.length
    m_s = max(s.mass_per_length * s.length / n, 1e-3)
    omega_max = 2.0 * math.sqrt(k_s / m_s)
    # semi-implicit Euler is stable below omega dt = 2; 1 leaves margin for the bending coupling.  The step
    # divides the configured one exactly, so control and log ticks stay on the same clock.
    base = cfg.physics.timestep
    return base / math.ceil(base * omega_max)


def build_spec(cfg: Config, *, mount: str = "free", position_world=(0.0, 0.0, 20.0)) -> mujoco.MjSpec:
    """The MjSpec of the whole scene for ``cfg``.

    Args:
        cfg: validated configuration.
        mount: ``free`` (6-DOF flight), ``fixed`` (helicopter welded to the world:
            fixed-hook tests) or ``translating`` (3 slide joints: attitude held).
        position_world: initial CG position in the MuJoCo world (x north, y west, z up) [m].
    """
    if mount not in MOUNTS:
        raise ValueError(f"mount = {mount!r}: allowed {', '.join(MOUNTS)}")
    af = cfg.airframe
    spec = mujoco.MjSpec.from_file(str(MJCF_DIR / "scene.xml"))
    spec.option.timestep = chain_timestep(cfg) if (cfg.sling.kind == "chain" and cfg.load.kind != "none") else cfg.physics.timestep
    spec.option.integrator = {"euler": mujoco.mjtIntegrator.mjINT_EULER,
                              "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
                              "rk4": mujoco.mjtIntegrator.mjINT_RK4}[cfg.physics.integrator]
    spec.option.gravity = [0.0, 0.0, -cfg.environment.gravity]

    heli = spec.body(NAMES.helicopter)
    heli.pos = list(position_world)
    # mass and full inertia about the CG; FRD -> FLU flips the sign of the xz tensor element twice,
    # so MuJoCo's fullinertia "ixx iyy izz ixy ixz iyz" takes +Ixz (tensor element -Ixz in FRD).
    heli.mass = af.mass
    heli.ipos = [0.0, 0.0, 0.0]
    heli.fullinertia = [af.Ixx, af.Iyy, af.Izz, 0.0, af.Ixz, 0.0]
    heli.explicitinertial = True
    joint = heli.first_joint()
    if mount != "free":
        spec.delete(joint)
        if mount == "translating":
            for axis, name in (((1, 0, 0), "x"), ((0, 1, 0), "y"), ((0, 0, 1), "z")):
                heli.add_joint(name=f"helicopter_{name}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
    _size_helicopter(spec, cfg)
    spec.site(NAMES.hook).pos = _frd(cfg.hook_position)
    _add_sling_and_load(spec, cfg)
    return spec


def build_model(cfg: Config, **kwargs) -> mujoco.MjModel:
    """Compile the scene for ``cfg`` (see :func:`build_spec`)."""
    spec = build_spec(cfg, **kwargs)
    # The compiler runs mj_forward on MjData of its own, which a Python mjcb_control cannot be
    # handed (the bindings raise); the global hook is lifted for the duration of the compile.
    callback = mujoco.get_mjcb_control()
    mujoco.set_mjcb_control(None)
    try:
        return spec.compile()
    finally:
        mujoco.set_mjcb_control(callback)


def _size_helicopter(spec: mujoco.MjSpec, cfg: Config) -> None:
    af = cfg.airframe
    g = af.geometry
    mr, tr = af.main_rotor, af.tail_rotor
    hub = _frd(mr.hub_position)
    tail = _frd(tr.hub_position)
    spec.site(NAMES.main_hub).pos = hub
    spec.site(NAMES.main_hub).quat = shaft_site_quat(mr.shaft_tilt)
    spec.site(NAMES.tail_hub).pos = tail
    geom = spec.geom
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
        geom("fin").pos = _frd(fin.position)
        h = max(0.3, math.sqrt(fin.area))
        geom("fin").size = [0.5 * fin.area / h, 0.03, 0.5 * h]
    tps = [s for s in af.surfaces if abs(s.roll_angle) <= 0.7]
    if tps:
        span = 2 * max(abs(s.position[1]) for s in tps) + 0.4
        area = sum(s.area for s in tps)
        geom("tailplane").pos = [tps[0].position[0], 0.0, -tps[0].position[2]]
        geom("tailplane").size = [0.5 * area / span * (2 if len(tps) == 1 else 1), span / 2, 0.02]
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


def _add_load_geoms(body, cfg: Config, attach_at_top: bool) -> None:
    """Geoms, inertia and the attachment site of the load; body origin = load CG."""
    ld = cfg.load
    if ld.kind == "box":
        lx, ly, lz = ld.size
        body.add_geom(name="load", type=mujoco.mjtGeom.mjGEOM_BOX, size=[lx / 2, ly / 2, lz / 2],
                      material="load", group=1, contype=4, conaffinity=3, density=0, friction=[0.8, 0.01, 0.001],
                      solref=[0.01, 1])
        body.mass = ld.mass
        body.inertia = [ld.mass / 12 * (ly**2 + lz**2), ld.mass / 12 * (lx**2 + lz**2), ld.mass / 12 * (lx**2 + ly**2)]
        body.ipos = [0, 0, 0]
        body.explicitinertial = True
        body.add_site(name=NAMES.load_attach, pos=[0, 0, lz / 2 if attach_at_top else 0], size=[0.06, 0, 0])
    else:
        r = ld.size[0] / 4
        body.add_geom(name="load", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[r, 0, 0], material="load", group=1,
                      contype=4, conaffinity=3, density=0, friction=[0.8, 0.01, 0.001], solref=[0.01, 1])
        body.mass = ld.mass
        # a uniform sphere; on a chain it turns on a ball joint at its centre, so its rotational
        # inertia stays out of the swing (it behaves as a point mass) but it rolls properly on the ground
        body.inertia = [0.4 * ld.mass * r * r] * 3
        body.ipos = [0, 0, 0]
        body.explicitinertial = True
        body.add_site(name=NAMES.load_attach, pos=[0, 0, 0], size=[0.06, 0, 0])


def _add_sling_and_load(spec: mujoco.MjSpec, cfg: Config) -> None:
    ld, sl = cfg.load, cfg.sling
    if ld.kind == "none":
        return
    hook_w = np.array(spec.body(NAMES.helicopter).pos) + np.array(_frd(cfg.hook_position))
    if sl.kind in ("rigid", "elastic"):
        drop = sl.length + (ld.size[2] / 2 if ld.kind == "box" else 0.0)
        body = spec.worldbody.add_body(name=NAMES.load, pos=list(hook_w - [0, 0, drop]))
        if ld.kind == "box":
            body.add_freejoint(name=NAMES.load)
        else:
            # a point mass has three translational DOF and nothing else (HALAS appendix)
            for axis, name in (((1, 0, 0), "x"), ((0, 1, 0), "y"), ((0, 0, 1), "z")):
                body.add_joint(name=f"load_{name}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=list(axis))
        _add_load_geoms(body, cfg, attach_at_top=True)
        # the drawn width is at least 4 cm, so that the rope shows in a video of a 15 m sling
        ten = spec.add_tendon(name=NAMES.sling, width=max(sl.diameter / 2, 0.04), material="rope", group=1)
        ten.wrap_site(NAMES.hook)
        ten.wrap_site(NAMES.load_attach)
        if sl.kind == "rigid":
            ten.limited = mujoco.mjtLimited.mjLIMITED_TRUE
            ten.range = [0.0, sl.length]
            # stiff, critically damped limit: an inextensible rope (stretch ~1e-4 L under 1 g)
            ten.solref_limit = [max(2 * spec.option.timestep, 0.004), 1.0]
            ten.solimp_limit = [0.99, 0.999, 0.001, 0.5, 2]
            # active from 2 mm before the length limit: the equilibrium sits inside the band, so the force is
            # smooth under the small perturbations of a linearisation (effective length L - 2 mm)
            ten.margin = 0.002
            spec.add_sensor(name=NAMES.sling_limit_sensor, type=mujoco.mjtSensor.mjSENS_TENDONLIMITFRC,
                            objtype=mujoco.mjtObj.mjOBJ_TENDON, objname=NAMES.sling)
        else:
            # tension written by the force callback (HALAS eqs. 14-20); gear -1: positive control = tension
            spec.add_actuator(name=NAMES.sling_actuator, trntype=mujoco.mjtTrn.mjTRN_TENDON, target=NAMES.sling,
                              gear=[-1, 0, 0, 0, 0, 0])
        return
    # chain
    n = sl.segments
    ls = sl.length / n
    k_s = n * sl.axial_stiffness / sl.length
    d_s = n * 2.0 * sl.damping_ratio * math.sqrt(sl.stiffness * (ld.mass + sl.mass_per_length * sl.length))
    parent = spec.body(NAMES.helicopter)
    pos = _frd(cfg.hook_position)
    # Bending is a ball joint (a pair of hinges would lock at a 90 deg bend, where a whipped slack chain
    # goes).  Its third DOF, spin about the link's own axis, has almost no inertia (m r^2 / 2); a small
    # armature, 1e-3 of the link's swing inertia, keeps the mass matrix well conditioned and moves the
    # swing modes by < 1e-5.
    link_inertia = max(sl.mass_per_length * ls, 1e-4) * ls * ls / 3  # about its top [kg m^2]
    armature = 1e-3 * link_inertia
    # rope bending damping: zeta of a free link's swing, c = 2 zeta I omega, omega = sqrt(3 g / (2 l))
    bend_damping = 2 * sl.bend_damping_ratio * link_inertia * math.sqrt(1.5 * cfg.environment.gravity / ls)
    for i in range(n):
        b = parent.add_body(name=NAMES.segment.format(i=i), pos=pos)
        b.add_joint(name=f"sling_{i}_bend", type=mujoco.mjtJoint.mjJNT_BALL, armature=armature, damping=bend_damping)
        b.add_joint(name=f"sling_{i}_stretch", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, -1],
                    damping=d_s, range=[-0.5 * ls, 0.5 * ls], limited=mujoco.mjtLimited.mjLIMITED_TRUE)
        # tension-only axial spring: a fixed tendon on the slide with a dead band below the natural length,
        # so a shortened (slack) link carries no force; the damping is the joint's (implicit in MuJoCo)
        ax = spec.add_tendon(name=f"sling_{i}_axial", stiffness=k_s, springlength=[-0.5 * ls, 0.0])
        ax.wrap_joint(f"sling_{i}_stretch", 1.0)
        b.add_geom(name=f"sling_{i}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[sl.diameter / 2, 0, 0],
                   fromto=[0, 0, 0, 0, 0, -ls], material="rope", group=1, contype=8, conaffinity=1,
                   mass=max(sl.mass_per_length * ls, 1e-4))
        parent = b
        pos = [0, 0, -ls]
    if ld.kind == "box":
        body = parent.add_body(name=NAMES.load, pos=[0, 0, -ls - ld.size[2] / 2])
        body.add_joint(name="load_swing", type=mujoco.mjtJoint.mjJNT_BALL, pos=[0, 0, ld.size[2] / 2])
    else:
        body = parent.add_body(name=NAMES.load, pos=[0, 0, -ls])
        body.add_joint(name="load_swing", type=mujoco.mjtJoint.mjJNT_BALL)
    _add_load_geoms(body, cfg, attach_at_top=True)
