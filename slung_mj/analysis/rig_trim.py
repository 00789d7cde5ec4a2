"""Trim of a formation: several helicopters carrying one point load on a rope from each (twin lift), in steady
straight flight (hover, or forward flight along the formation's heading, north).

The formation's geometry is given (``rig.separation``, ``rig.formation``): each helicopter's CG is held where the
formation puts it, and all bodies move together at the flight's ground velocity.  Unknowns: each helicopter's
``theta_0, theta_1s, theta_1c, theta_0t, phi, theta`` (heading north), then each load's position (earth NED [m]),
a spreader bar's with its attitude (a rotation vector from level, MuJoCo world [rad]).  Residuals: each
helicopter's body-axes accelerations (its six ``udot vdot wdot pdot qdot rdot``, zero in steady straight flight)
and each load's acceleration (the point load's three slide joints', the bar's six), all from the whole rig's
MuJoCo model with
every helicopter's rotor model (:class:`~slung_mj.model.rig.Rig`, ``mj_forward``); :func:`scipy.optimize.root`
(MINPACK hybrd) solves them, as the single helicopter's trim (:mod:`slung_mj.analysis.trim`) does.

Each rope's angle follows from the load's position: abreast, the ropes form a V below the formation, and each
helicopter banks away from the other to carry its rope's inward pull (Li, Horn and Langelaan's coordinated
transport; the CH-54 twin-lift demonstrations flew it with a spreader bar instead).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from .. import frames
from ..config import Config, ConfigError
from ..model.rig import Rig, RigSpec
from ..model.sling.base import cable_angles
from ..model.state import PilotControls
from .trim import (
    FLIGHT_ALTITUDE,
    TrimError,
    TrimPoint,
    _check_condition,
    _converged,
    check_limits,
    engine_power_needed,
    main_rotor_power_budget,
)
from .trim import _solve as _solve_root

__all__ = ["RigTrim", "set_rig_state", "trim_rig", "rig_trim_condition"]


@dataclass(frozen=True)
class RigTrim:
    """A trimmed formation.  SI; angles [rad]; body FRD; earth NED; Euler 3-2-1.

    Attributes:
        helicopters: each helicopter's trim, in the rig's order (its ``tension`` and cable angles are its own
            rope's, measured from its hook in its heading axes).
        names: their names (``helicopter_1``, ...).
        load_position: the load's CG, earth NED [m].
        load_weight: m g [N].
        airspeed: [m/s], along the heading (north).
        separation: the distance between the first two helicopters' CGs [m].
        residual: max |residual| of the whole rig.
    """

    helicopters: tuple[TrimPoint, ...]
    names: tuple[str, ...]
    load_position: tuple[float, float, float]
    load_weight: float
    airspeed: float
    separation: float
    residual: float

    @property
    def tensions(self) -> tuple[float, ...]:
        """Each rope's tension [N], in the rig's order."""
        return tuple(h.tension for h in self.helicopters)

    def as_dict(self) -> dict:
        """JSON-ready: ``helicopters`` (each one's :meth:`TrimPoint.as_dict` with its ``name``), ``load_position``
        (NED [m]), ``load_weight`` [N], ``tensions`` [N], ``airspeed`` [m/s], ``separation`` [m], ``residual``."""
        return {"helicopters": [{"name": n, **h.as_dict()} for n, h in zip(self.names, self.helicopters, strict=True)],
                "load_position": list(self.load_position), "load_weight": self.load_weight,
                "tensions": list(self.tensions), "airspeed": self.airspeed, "separation": self.separation,
                "residual": self.residual}


def _load_sizes(rig: Rig) -> list[int]:
    """Each load's number of trim unknowns: its position, and a spreader bar's attitude."""
    return [6 if ld.model.has_attitude else 3 for ld in rig.loads]


def set_rig_state(rig: Rig, x: np.ndarray, velocity_ned: np.ndarray, positions_ned: np.ndarray,
                  psi: float = 0.0) -> None:
    """Put ``rig`` in the steady state ``x`` (the trim's unknowns, see the module docstring) moving at
    ``velocity_ned`` (earth NED [m/s], every body), each helicopter's CG at ``positions_ned[i]`` (NED [m]) and
    heading ``psi`` [rad] (a spreader bar's attitude turned with it); then ``mj_forward`` (a dynamic inflow at its
    equilibrium)."""
    m, d = rig.model, rig.data
    v_w = frames.ned_to_world(velocity_ned)
    for i, h in enumerate(rig.helicopters):
        c = x[6 * i:6 * i + 6]
        h.controls = PilotControls(*(float(v) for v in c[:4]))  # not clipped: the trim reports a control limit
        a, b = h.qadr, h.vadr
        d.qpos[a:a + 3] = frames.ned_to_world(positions_ned[i])
        d.qpos[a + 3:a + 7] = frames.dcm_to_mj_quat(frames.euler_to_dcm(c[4], c[5], psi))
        d.qvel[b:b + 3] = v_w
        d.qvel[b + 3:b + 6] = 0.0
    i = 6 * len(rig.helicopters)
    heading = np.array([math.cos(psi / 2), 0.0, 0.0, -math.sin(psi / 2)])  # about world z (up): -psi
    for ld, n in zip(rig.loads, _load_sizes(rig), strict=True):
        sl = ld.sling  # its joints, at its first rope's addresses
        pos = frames.ned_to_world(x[i:i + 3])
        if n == 6:  # a free body: its CG, its attitude (level and unturned, then the rotation vector)
            d.qpos[sl.qadr:sl.qadr + 3] = pos
            tilt = np.zeros(4)
            mujoco.mju_axisAngle2Quat(tilt, *_axis_angle(x[i + 3:i + 6]))
            quat = np.zeros(4)
            mujoco.mju_mulQuat(quat, heading, tilt)
            d.qpos[sl.qadr + 3:sl.qadr + 7] = quat
            d.qvel[sl.vadr + 3:sl.vadr + 6] = 0.0
        else:  # three slides from the body's own position
            d.qpos[sl.qadr:sl.qadr + 3] = pos - m.body_pos[sl.load.bid]
        d.qvel[sl.vadr:sl.vadr + 3] = v_w
        i += n
    rig.forward_steady_inflow()


def _axis_angle(rotvec: np.ndarray) -> tuple[np.ndarray, float]:
    """A rotation vector [rad] as (unit axis, angle) for ``mju_axisAngle2Quat`` (any axis for none)."""
    angle = float(np.linalg.norm(rotvec))
    return (np.asarray(rotvec, float) / angle if angle > 0 else np.array([0.0, 0.0, 1.0])), angle


def _residual(rig: Rig) -> np.ndarray:
    """Each helicopter's body-axes accelerations (u v w p q r dot, straight flight: no rates), then each load's
    accelerations (its joints': world linear, a free body's angular in its own axes) [m/s^2, rad/s^2]."""
    d = rig.data
    out = []
    for h in rig.helicopters:
        r_fe = frames.mj_quat_to_dcm(d.qpos[h.qadr + 3:h.qadr + 7])
        a = d.qacc[h.vadr:h.vadr + 6]
        out += [r_fe.T @ frames.world_to_ned(a[:3]), frames.flu_to_frd(a[3:])]
    for ld, n in zip(rig.loads, _load_sizes(rig), strict=True):
        va = ld.sling.vadr
        out.append(d.qacc[va:va + n])
    return np.concatenate(out)


def _guess(rig: Rig, config: Config, positions_ned: np.ndarray) -> np.ndarray:
    """The hover's starting point: each helicopter near a hover (as the single trim starts), banked away from the
    others by its rope's angle; the load below the middle of the formation, each rope stretched by its share of
    the weight (with a spreader bar: the bar below the middle, level, its ropes reaching its lugs, and the load
    on its line below the bar)."""
    centre = positions_ned.mean(axis=0)
    sl, hook = config.sling, np.asarray(config.hook_position)
    bar = config.rig.spreader_bar
    g = config.environment.gravity
    carried = config.load.mass + (bar.mass if bar.length > 0 else 0.0)
    # each rope's reach sideways, towards the middle (> 0) or outwards (< 0, a bar longer than the separation)
    reach = float(np.linalg.norm(positions_ned[0, :2] - centre[:2])) - bar.length / 2
    length = sl.length
    if sl.kind == "elastic":  # the formation's ropes are elastic (Config refuses others)
        vert = math.sqrt(length * length - reach * reach)
        length += carried * g / len(positions_ned) * length / vert / sl.stiffness  # its share along it, T / k
    drop = math.sqrt(length * length - reach * reach)
    x = []
    for p in positions_ned:
        side = p - centre
        # roll away from the load's side (the rope pulls the hook inwards): phi ~ atan(lateral / vertical share)
        phi = math.copysign(math.atan2(reach, drop) * 0.5, side[1]) if abs(side[1]) > 1e-9 else 0.0
        x += [0.2, 0.0, 0.0, 0.05, phi, 0.0]
    below = centre + np.array([0.0, 0.0, hook[2] + drop])  # where the ropes end
    if bar.length == 0:
        return np.concatenate([x, below])
    axis = below + [0.0, 0.0, bar.lug_height]
    line = bar.line_length + config.load.mass * g / (sl.axial_stiffness / bar.line_length)
    load = axis + [0.0, 0.0, bar.lug_height + line]
    return np.concatenate([x, load, axis, np.zeros(3)])  # the loads in the rig's order: the load, then the bar


def trim_rig(rig: Rig, *, airspeed: float = 0.0, altitude: float = FLIGHT_ALTITUDE, tol: float = 1e-10) -> RigTrim:
    """Trim the formation ``rig`` (built by :meth:`RigSpec.formation` from its configuration) in steady straight
    flight heading north at ``airspeed`` [m/s] (through the configuration's steady wind), the middle of the
    formation at ``altitude`` [m]; leave it there.

    Raises:
        TrimError: no convergence, a control outside its travel, an attitude outside the steady-flight envelope,
            or a helicopter needing more than its installed power (naming which).
    """
    config = rig.spec.config
    _check_condition(airspeed, 0.0, 0.0, 0.0, 0.0, free_track=False)
    wind = np.asarray(config.wind.velocity, float)
    v_ned = np.array([airspeed, 0.0, 0.0]) + wind
    positions = np.array([frames.world_to_ned(h.position_world) for h in rig.spec.helicopters])
    positions[:, 2] += -altitude - positions[:, 2].mean()
    x, err = _solve(rig, _guess(rig, config, positions), wind, positions, tol, 0.0)
    # from the hover up to the airspeed in steps of at most SPEED_STEP, each trim starting from the last (the
    # load's drag swings the ropes' plane back, far from any guess made in the hover's geometry); a step that
    # does not converge is halved, down to MIN_SPEED_STEP
    v, step = 0.0, SPEED_STEP
    while v < airspeed:
        nxt = min(v + step, airspeed)
        try:
            x, err = _solve(rig, x, np.array([nxt, 0.0, 0.0]) + wind, positions, tol, nxt)
        except TrimError:
            if step <= MIN_SPEED_STEP:
                raise
            step /= 2
            continue
        v = nxt
    return _result(rig, x, v_ned, positions, airspeed, err)


#: the largest and smallest airspeed steps [m/s] between the trims a forward-flight formation trim marches through
SPEED_STEP, MIN_SPEED_STEP = 5.0, 0.3


def _solve(rig: Rig, x0: np.ndarray, v_ned: np.ndarray, positions: np.ndarray, tol: float,
           airspeed: float) -> tuple[np.ndarray, float]:
    """The formation's trim at the ground velocity ``v_ned`` (earth NED [m/s]) from ``x0``: (unknowns, max
    |residual|); TrimError if it does not converge."""
    n = len(rig.helicopters)
    # the solver's unknowns are shifted so that its difference steps (each unknown's size times 1.5e-8) are
    # neither coarse nor lost in round-off: the loads' positions from the formation's middle (a position hundreds
    # of metres up steps too coarsely for a stiff line), a bar's rotation vector from -1 rad (near zero, its steps
    # would be 1e-12 rad and its column of the Jacobian noise)
    shift = np.zeros_like(x0)
    i = 6 * n
    for size in _load_sizes(rig):
        shift[i:i + 3] = positions.mean(axis=0)
        shift[i + 3:i + size] = -1.0
        i += size

    def fun(xr):
        x = xr + shift
        # probes far outside any physical range are held at +-1.5 rad (as the single trim's)
        x = np.concatenate([np.clip(x[:6 * n], -1.5, 1.5), x[6 * n:]])
        set_rig_state(rig, x, v_ned, positions)
        return _residual(rig)

    sol, res = _solve_root(fun, x0 - shift, tol, 6 * n)
    err = float(np.max(np.abs(res))) if np.all(np.isfinite(res)) else float("inf")
    if not np.all(np.isfinite(sol.x)) or not _converged(res, 6 * n):
        why = " ".join(str(sol.message).split())
        raise TrimError(f"formation trim did not converge at V = {airspeed:.1f} m/s (max residual {err:.2e}): {why}")
    return sol.x + shift, err


def _result(rig: Rig, x: np.ndarray, v_ned: np.ndarray, positions: np.ndarray, airspeed: float,
            err: float) -> RigTrim:
    """Check each helicopter's controls, attitude and power at the solution ``x`` and collect the trim."""
    set_rig_state(rig, x, v_ned, positions)
    config, d = rig.spec.config, rig.data
    res = _residual(rig)
    points = []
    for i, (h, s) in enumerate(zip(rig.helicopters, rig.ropes, strict=True)):
        c = x[6 * i:6 * i + 6]
        check_limits(c, h.helicopter.control_min, h.helicopter.control_max, airspeed, h.name)
        r = h.helicopter.rotor_state()
        af = h.config.airframe
        need = engine_power_needed(af, r, airspeed, h.name)
        hook = frames.world_to_ned(d.site_xpos[h.hook_sid])
        attach = frames.world_to_ned(d.site_xpos[s.sling.attach_sid])
        th_c, ph_c = cable_angles(attach - hook, 0.0)[:2]
        r_fe = frames.euler_to_dcm(c[4], c[5], 0.0)
        points.append(TrimPoint(
            controls=PilotControls(*(float(v) for v in c[:4])), phi=float(c[4]), theta=float(c[5]), psi=0.0,
            airspeed=airspeed, climb_rate=0.0, sideslip=0.0, turn_rate=0.0,
            velocity_body=tuple(float(v) for v in r_fe.T @ v_ned), rates=(0.0, 0.0, 0.0),
            position=tuple(float(v) for v in positions[i]), thrust=r.thrust, power=r.power, tail_power=r.tail_power,
            residual=float(np.max(np.abs(res[6 * i:6 * i + 6]))), cable_angle_long=float(th_c),
            cable_angle_lat=float(ph_c), tension=float(s.tension()), power_accessory=af.accessory_power,
            power_total=need, **main_rotor_power_budget(h, r, 0.0)))
    load = x[6 * len(points):6 * len(points) + 3]  # the load's: the first of the rig's loads
    return RigTrim(helicopters=tuple(points), names=tuple(h.name for h in rig.helicopters),
                   load_position=tuple(float(v) for v in load),
                   load_weight=config.load.mass * config.environment.gravity, airspeed=airspeed,
                   separation=float(np.linalg.norm(positions[0] - positions[1])), residual=err)


def rig_trim_condition(config: Config, *, airspeed: float = 0.0,
                       altitude: float = FLIGHT_ALTITUDE) -> tuple[Rig, RigTrim]:
    """A new formation of ``config`` (``rig.helicopters`` > 1) trimmed at ``airspeed`` [m/s], the middle of the
    formation at ``altitude`` [m].  Returns ``(rig, trim)``; the caller closes the rig.

    Raises:
        ConfigError: a configuration of one helicopter.
    """
    if config.rig.helicopters < 2:
        raise ConfigError(f"rig.helicopters = {config.rig.helicopters}: a formation has two or more helicopters")
    rig = Rig(RigSpec.formation(config, altitude=altitude))
    try:
        return rig, trim_rig(rig, airspeed=airspeed, altitude=altitude)
    except BaseException:
        rig.close()
        raise
