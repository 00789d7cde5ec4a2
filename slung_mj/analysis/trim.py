"""Trim: steady straight flight (0-140 kt, climb/descent, sideslip) and steady coordinated turns,
for the helicopter alone or with its slung load at equilibrium.

Unknowns: ``theta_0, theta_1s, theta_1c, theta_0t, phi, theta`` plus the sling/load configuration:

* tendon slings: the load's position (and, for the box, its pitch and roll), with the residual that the
  load moves with the helicopter: zero acceleration in straight flight, the co-rotating centripetal
  acceleration in a turn;
* chain: every link's swing (two angles) and stretch, and the box's swing, with the residual that all
  the chain's joint accelerations vanish (its coordinates are relative to the helicopter, so in a
  steady state they stay constant).

Residuals for the helicopter: the rates of change of its body-axes velocities and rates (zero in any
steady flight: in a turn the body sees constant u v w p q r).  Everything comes from the full MuJoCo
model with the rotor callback (``mj_forward``); :func:`scipy.optimize.root` (MINPACK hybrd) solves it.
The load starts from its analytic equilibrium (gravity + drag + centripetal force along the cable).

Heading axes: the velocity is given by airspeed V, climb rate (vertical speed, up positive) and
sideslip beta (velocity to the right of the nose positive); the flight path is along the heading plus
the sideslip.  Air-relative: with a steady wind the ground track differs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from .. import frames
from ..config import Config, ConfigError, make_config, override
from ..model import names
from ..model.helicopter import engine_power
from ..model.sim import Simulator
from ..model.state import CONTROL_NAMES, PilotControls
from ..units import KNOT

if TYPE_CHECKING:
    from collections.abc import Sequence

G_MAX_SPEED = 140 * KNOT * 1.05  # the data cover 0-140 kt
#: the fastest steady turn trimmed [rad/s] (20 deg/s; a rate-one turn is 3 deg/s)
MAX_TURN_RATE = math.radians(20.0)
#: height of the CG [m] at which the trim, linearize and validate commands trim: the load clears the ground
FLIGHT_ALTITUDE = 400.0


class TrimError(RuntimeError):
    """No trim: the message names the limit hit (control travel, power, or no convergence)."""


@dataclass(frozen=True)
class TrimPoint:
    """A trimmed flight condition.  SI; angles [rad]; body FRD; Euler 3-2-1."""

    controls: PilotControls
    phi: float
    theta: float
    psi: float
    airspeed: float  # [m/s]
    climb_rate: float  # [m/s], up positive
    sideslip: float  # [rad]
    turn_rate: float  # [rad/s], psi-dot
    velocity_body: tuple[float, float, float]
    rates: tuple[float, float, float]
    position: tuple[float, float, float]  # NED [m]
    thrust: float  # main rotor [N]
    power: float  # main rotor shaft power [W]
    tail_power: float  # [W]
    residual: float  # max |residual|
    sling: np.ndarray = field(default_factory=lambda: np.zeros(0))  # the sling/load unknowns at trim
    sling_reference: np.ndarray | None = None  # the cable direction (NED) the sling unknowns are measured from
    cable_angle_long: float = float("nan")
    cable_angle_lat: float = float("nan")
    tension: float = float("nan")
    power_accessory: float = 0.0  # [W], the accessories' share of the engine power
    power_total: float = float("nan")  # [W], engine power: (main + tail) / transmission efficiency + accessories
    #: the main rotor's shaft power in its parts [W] (:func:`main_rotor_power_budget`), summing to ``power``
    power_main_induced: float = float("nan")
    power_main_profile: float = float("nan")
    power_main_parasite: float = float("nan")
    power_main_climb: float = float("nan")

    @property
    def total_power(self) -> float:
        """Main- plus tail-rotor shaft power [W] (before the transmission: see ``power_total``)."""
        return self.power + self.tail_power

    def as_dict(self) -> dict:
        """The scalar fields, JSON-ready (SI, angles [rad]): the four controls by name, the attitude, powers,
        thrust, the flight condition, cable angles, tension and the residual.  ``power`` and ``tail_power`` are
        the rotors' shaft powers (also as ``power_main``, ``power_tail``); ``power_total`` is the engine power
        with the transmission loss and ``power_accessory``."""
        c = self.controls
        return {"theta_0": c.theta_0, "theta_1s": c.theta_1s, "theta_1c": c.theta_1c, "theta_0t": c.theta_0t,
                "phi": self.phi, "theta": self.theta, "psi": self.psi, "power": self.power,
                "tail_power": self.tail_power, "power_main": self.power, "power_tail": self.tail_power,
                "power_accessory": self.power_accessory, "power_total": self.power_total,
                **{k: getattr(self, k) for k in POWER_PARTS},
                "thrust": self.thrust, "airspeed": self.airspeed,
                "climb_rate": self.climb_rate, "sideslip": self.sideslip, "turn_rate": self.turn_rate,
                "cable_angle_long": self.cable_angle_long, "cable_angle_lat": self.cable_angle_lat,
                "tension": self.tension, "residual": self.residual}


#: kept for the hover-only API of the first release
HoverTrim = TrimPoint

#: the parts of the main rotor's shaft power, as TrimPoint's fields and ``trim --json``'s keys
POWER_PARTS = ("power_main_induced", "power_main_profile", "power_main_parasite", "power_main_climb")


def main_rotor_power_budget(part, rotor, climb_rate: float) -> dict[str, float]:
    """The main rotor's shaft power [W] in its parts, from the last force evaluation (keys :data:`POWER_PARTS`).

    The rotor model's power is an energy balance (:mod:`slung_mj.model.aero.rotor`): induced ``kappa T v_i``,
    profile (the blade sections' drag, radial flow and compressibility included: its torque and its H-force's
    work) and the work rate of the rotor's force on the aircraft, ``F . V``.  That last term is split with the
    earth's vertical: ``climb`` is the force's upward component times the climb rate (``W V_c`` in a steady
    climb), ``parasite`` the rest, the propulsive power that overcomes the drag of the airframe (and of a
    load).  The four sum to the shaft power.

    Args:
        part: the helicopter's :class:`~slung_mj.model.parts.HelicopterPart` (its main rotor's force).
        rotor: its :class:`~slung_mj.model.state.RotorState` of the same evaluation.
        climb_rate: the speed up through the air [m/s].
    """
    work = rotor.power - rotor.induced_power - rotor.profile_power
    climb = float(part.main_rotor_force_world()[2]) * climb_rate
    return {"power_main_induced": rotor.induced_power, "power_main_profile": rotor.profile_power,
            "power_main_parasite": work - climb, "power_main_climb": climb}


def steady_kinematics(phi: float, theta: float, psi: float, airspeed: float, climb_rate: float, sideslip: float,
                      turn_rate: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Body-axes velocity and rates of a steady (turning) flight condition.

    Returns ``(v_body (3,), rates (3,), v_earth (3,))``; rates from the 3-2-1 kinematics with
    ``phidot = thetadot = 0``, ``psidot = turn_rate``.
    """
    if abs(climb_rate) > airspeed + 1e-12:
        raise TrimError(f"climb rate {climb_rate:g} m/s exceeds the airspeed {airspeed:g} m/s")
    vh = math.sqrt(max(airspeed**2 - climb_rate**2, 0.0))
    track = psi + sideslip
    v_e = np.array([vh * math.cos(track), vh * math.sin(track), -climb_rate])
    r_fe = frames.euler_to_dcm(phi, theta, psi)
    v_b = r_fe.T @ v_e
    rates = np.array([-turn_rate * math.sin(theta), turn_rate * math.sin(phi) * math.cos(theta),
                      turn_rate * math.cos(phi) * math.cos(theta)])
    return v_b, rates, v_e


def _body_derivatives(sim: Simulator, v_b, rates) -> np.ndarray:
    """[udot vdot wdot pdot qdot rdot] of the helicopter, body FRD, from the current mj_forward."""
    r_fe = frames.mj_quat_to_dcm(sim.named.qpos[names.HELICOPTER][3:7])
    a_e, pqr_dot = sim.body_accelerations()
    vdot = r_fe.T @ a_e - np.cross(rates, v_b)
    return np.concatenate([vdot, pqr_dot])


def set_steady_state(sim: Simulator, controls: Sequence[float] | np.ndarray, phi: float, theta: float, *, psi: float,
                     airspeed: float, climb_rate: float, sideslip: float, turn_rate: float, position: Sequence[float],
                     sling_x: np.ndarray, sling_reference: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Put ``sim`` in the steady condition (helicopter, then sling/load, a dynamic inflow at its equilibrium) and
    run mj_forward.

    Args:
        sling_x, sling_reference: the sling's trim unknowns and the reference cable direction (NED) they
            are measured from (:meth:`~slung_mj.model.sling.SlingModel.trim_guess`).
    Returns the body-axes ground velocity and the rates, (v_b, rates).
    """
    _, rates, v_e = steady_kinematics(phi, theta, psi, airspeed, climb_rate, sideslip, turn_rate)
    sim.set_controls(controls, check=False)
    r_fe = frames.euler_to_dcm(phi, theta, psi)
    # the world wind is steady: the ground velocity of the CG is the air velocity plus the wind
    v_e_ground = v_e + np.asarray(sim.config.wind.velocity)
    v_b = r_fe.T @ v_e_ground
    sim.set_state(position=position, euler=(phi, theta, psi), velocity_body=tuple(v_b), rates=tuple(rates),
                  hang_load=False, forward=False)
    if sim.sling is not None:
        sim.sling.trim_apply(sim.data, np.asarray(sling_x, float), sling_reference, v_e_ground, turn_rate, r_fe)
    sim.forward_steady_inflow()
    return v_b, rates


def _air_relative(sim: Simulator, ground_velocity: Sequence[float], psi: float) -> tuple[float, float, float]:
    """The air-relative condition of flying at ``ground_velocity`` (earth NED [m/s]) through the configuration's
    steady wind at heading ``psi`` [rad]: ``(airspeed [m/s], climb rate [m/s] up positive, sideslip [rad])``;
    the sideslip is 0 when the air velocity is vertical (it has no direction in the horizontal plane)."""
    v_air = np.asarray(ground_velocity, float) - np.asarray(sim.config.wind.velocity, float)
    airspeed = float(np.linalg.norm(v_air))
    climb_rate = float(-v_air[2])
    vh = math.hypot(v_air[0], v_air[1])
    sideslip = frames.wrap_angle(math.atan2(v_air[1], v_air[0]) - psi) if vh > 1e-9 else 0.0
    return airspeed, climb_rate, sideslip


def _check_condition(airspeed: float, climb_rate: float, sideslip: float, turn_rate: float, psi: float, *,
                     free_track: bool) -> None:
    """ConfigError unless the flight condition is finite and inside the range trimmed: airspeed and climb rate
    [m/s] within the data's 140 kt, turn rate [rad/s] within ``MAX_TURN_RATE``, and sideslip [rad] within
    45 deg unless it follows from a ground velocity (``free_track``: hovering or flying sideways in wind)."""
    for name, v in (("airspeed", airspeed), ("climb_rate", climb_rate), ("sideslip", sideslip),
                    ("turn_rate", turn_rate), ("psi", psi)):
        if not math.isfinite(v):
            raise ConfigError(f"{name} = {v}: must be finite")
    if airspeed < 0 or airspeed > G_MAX_SPEED:
        raise ConfigError(f"airspeed = {airspeed:g} m/s: allowed 0 to {G_MAX_SPEED:.1f} m/s (140 kt, the data's range)")
    if abs(climb_rate) > G_MAX_SPEED:
        raise ConfigError(f"climb_rate = {climb_rate:g} m/s: allowed -{G_MAX_SPEED:.1f} to {G_MAX_SPEED:.1f} m/s")
    if abs(turn_rate) > MAX_TURN_RATE:
        raise ConfigError(f"turn_rate = {math.degrees(turn_rate):g} deg/s: allowed -{math.degrees(MAX_TURN_RATE):.0f} "
                         f"to {math.degrees(MAX_TURN_RATE):.0f} deg/s")
    if abs(sideslip) > math.radians(45) and not free_track:
        raise ConfigError(f"sideslip = {math.degrees(sideslip):g} deg: allowed -45 to 45 deg")


def _initial_guess(sim: Simulator, speed: float, climb_rate: float, sideslip: float, turn_rate: float,
                   psi: float) -> tuple[np.ndarray, np.ndarray | None]:
    """The solver's starting point and the sling's reference cable direction (NED, None without a sling).

    The controls start near a hover (collective 0.2 rad, a little forward cyclic and nose-down pitch
    growing with ``speed`` [m/s]), the bank at the coordinated-turn angle atan(V psi-dot / g), and the sling
    at its analytic equilibrium in the flight's air velocity plus the steady wind."""
    sling = sim.sling
    v_e0 = steady_kinematics(0.0, 0.0, psi, speed, climb_rate, sideslip, turn_rate)[2]
    if sling is not None:
        xs0, reference = sling.trim_guess(v_e0 + np.asarray(sim.config.wind.velocity), turn_rate, psi)
    else:
        xs0, reference = np.zeros(0), None
    g = sim.config.environment.gravity
    bank = math.atan2(turn_rate * speed, g)
    x0 = np.concatenate([[0.2, -0.01 * speed / 10, 0.0, 0.05, bank, -0.002 * speed], xs0])
    return x0, reference


def _residual_function(sim: Simulator, condition: dict, reference: np.ndarray | None):
    """The trim residual as a function of the unknowns ``x`` (four controls [rad], phi, theta [rad], then the
    sling's): the helicopter's body-axes accelerations [m/s^2, rad/s^2], then the sling's residuals.
    ``condition``: the keyword arguments of :func:`set_steady_state` that stay fixed (psi, airspeed,
    climb_rate, sideslip, turn_rate, position)."""
    sling = sim.sling
    turn_rate = condition["turn_rate"]

    def fun(x):
        # probes far outside any physical range (the solver's early steps) are held at +-1.5 rad, so that the
        # model is never handed a meaningless blade pitch; every real trim lies well inside this box
        x = np.concatenate([np.clip(x[:6], -1.5, 1.5), x[6:]])
        v_b, rates = set_steady_state(sim, x[:4], x[4], x[5], **condition, sling_x=x[6:], sling_reference=reference)
        r = _body_derivatives(sim, v_b, rates)
        if sling is None:
            return np.concatenate([r, np.zeros(0)])
        return np.concatenate([r, sling.trim_residual(sim.data, turn_rate)])

    return fun


def _converged(res: np.ndarray, n_body: int = 6) -> bool:
    """Whether the residual is a trim: finite, the helicopters' (the first ``n_body``: six a helicopter) within
    3e-5 m/s^2 or rad/s^2 and the sling's and load's within 1e-3."""
    # helicopter: 3e-5 m/s^2 or rad/s^2 (3e-6 g: a chain with a box load leaves a round-off floor of 1.4e-5,
    # where every solver stops); sling and load DOFs (light chain links amplify round-off): 1e-3
    return bool(np.all(np.isfinite(res)) and np.max(np.abs(res[:n_body])) < 3e-5 and (
        len(res) == n_body or np.max(np.abs(res[n_body:])) < 1e-3))


def _solve(fun, x0: np.ndarray, tol: float, n_body: int = 6):
    """Solve ``fun(x) = 0`` from ``x0``: MINPACK hybrd, once more from its answer if that is not a trim, then
    Levenberg-Marquardt from there if still not (:func:`_converged` with ``n_body`` helicopter residuals).
    Returns the last ``(solution, residual)``."""
    from scipy.optimize import root  # here, not at import: scipy.optimize costs 0.4 s, a cached trim none

    sol = root(fun, x0, method="hybr", options={"xtol": tol, "maxfev": 400 * (len(x0) + 1)})
    res = fun(sol.x)
    if not _converged(res, n_body):
        # a second start from the first answer often finishes the job (hybrd restarts its Jacobian)
        sol = root(fun, sol.x if np.all(np.isfinite(sol.x)) else x0, method="hybr", options={"xtol": tol})
        res = fun(sol.x)
    if not _converged(res, n_body) and np.all(np.isfinite(sol.x)):
        # hybrd can stall near the answer when the chain's light links make the Jacobian ill-conditioned;
        # Levenberg-Marquardt (MINPACK lmdif) from there finishes it
        sol = root(fun, sol.x, method="lm", options={"xtol": tol, "ftol": 1e-14})
        res = fun(sol.x)
    return sol, res


def _settled(sim: Simulator, fun, x: np.ndarray) -> np.ndarray:
    """``fun(x)`` with the rotors' inflow iterations started from their first warm starts, not from the solver's
    last evaluation: the answer's residual and state are then the same whether it was solved now or read from
    the trim cache."""
    sim.reset_inflow()
    return fun(x)


def _check_solution(sim: Simulator, sol, res: np.ndarray, speed: float) -> float:
    """The largest |residual| of the answer; TrimError if it did not converge, needs a control outside its
    travel, or an attitude outside the steady-flight envelope (|phi| > 75 deg, |theta| > 60 deg)."""
    err = float(np.max(np.abs(res))) if np.all(np.isfinite(res)) else float("inf")
    if not np.all(np.isfinite(sol.x)) or not _converged(res):
        hint = sim.sling.trim_hint() if sim.sling is not None else None
        why = " ".join(str(sol.message).split())  # SciPy's message breaks its lines: the reason is one line
        if not np.all(np.isfinite(res)):
            why = f"a residual is not finite (the state or a force went to NaN or infinity); {why}"
        raise TrimError(f"trim did not converge at V = {speed:.1f} m/s (max residual {err:.2e}): {why}"
                        + (f"; {hint}" if hint else ""))
    check_limits(sol.x[:6], sim.control_min, sim.control_max, speed)
    return err


def check_limits(x: Sequence[float], control_min: Sequence[float], control_max: Sequence[float], speed: float,
                 who: str = "") -> None:
    """TrimError if the trim ``x`` (four controls [rad], phi, theta [rad]) needs a control outside its travel
    ``[control_min, control_max]`` [rad] or an attitude outside the steady-flight envelope (|phi| > 75 deg,
    |theta| > 60 deg); ``who``: the helicopter, named at the message's start (a formation's)."""
    head = f"{who}: " if who else ""
    for name, v, a, b in zip(CONTROL_NAMES, x[:4], control_min, control_max, strict=True):
        if v < a or v > b:
            raise TrimError(f"{head}trim at V = {speed:.1f} m/s needs {name} = {math.degrees(v):.2f} deg, outside "
                            f"its travel [{math.degrees(a):.1f}, {math.degrees(b):.1f}] deg: control limit")
    if abs(x[4]) > math.radians(75) or abs(x[5]) > math.radians(60):
        raise TrimError(f"{head}trim at V = {speed:.1f} m/s needs an attitude of phi = {math.degrees(x[4]):.1f}, "
                        f"theta = {math.degrees(x[5]):.1f} deg: outside the steady-flight envelope")


def engine_power_needed(af, rotor, speed: float, who: str = "") -> float:
    """The engine power [W] the trimmed rotors need (shaft powers through the transmission, plus the
    accessories, of airframe ``af``); TrimError if it is more than its installed power.  ``rotor``: its
    :class:`~slung_mj.model.state.RotorState`; ``who`` as :func:`check_limits`'s."""
    available = af.installed_power
    need = engine_power(af, rotor.power, rotor.tail_power)
    if need > available:
        raise TrimError(f"{f'{who}: ' if who else ''}trim at V = {speed:.1f} m/s needs {need / 1e3:.0f} kW of "
                        f"engine power (rotors, "
                        f"transmission loss and accessories), more than the {available / 1e3:.0f} kW installed "
                        f"(airframe.installed_power), short by {(need - available) / 1e3:.0f} kW: power limit")
    return need


def trim(sim: Simulator, *, airspeed: float = 0.0, climb_rate: float = 0.0, sideslip: float = 0.0,
         turn_rate: float = 0.0, psi: float = 0.0, position: Sequence[float] = (0.0, 0.0, -300.0), tol: float = 1e-10,
         ground_velocity: Sequence[float] | None = None, cache: bool = False) -> TrimPoint:
    """Trim ``sim`` (free mount) in a steady flight condition and leave it there.

    Args:
        airspeed: true airspeed V [m/s] (0 to about 72 m/s = 140 kt).
        climb_rate: vertical speed [m/s], up positive (|climb_rate| <= V, or any value in hover-climb).
        sideslip: beta [rad], velocity to the right of the nose positive.
        turn_rate: psi-dot [rad/s], coordinated turn (positive = to the right).
        psi: heading [rad].
        position: CG in earth axes NED [m]; high enough that the load clears the ground.
        ground_velocity: instead of airspeed, climb rate and sideslip: the velocity over the ground, earth
            NED [m/s]; with a steady wind the air-relative condition follows (e.g. (0, 0, 0): hover over a
            point in wind, flying sideways or backwards through the air as the wind requires).
        cache: read the answer from the trim cache where it holds this trim, and keep it there
            (:mod:`slung_mj.analysis.trim_cache`: the command line's runs start without importing
            ``scipy.optimize``); the trim is the same either way.
    Raises:
        TrimError: naming the limit hit: a control at its travel, the installed power
        (``airframe.installed_power``), or no convergence.
    """
    if sim.mount != "free":
        raise ValueError("trim needs a free-flying helicopter (mount='free')")
    free_track = ground_velocity is not None
    if free_track:
        airspeed, climb_rate, sideslip = _air_relative(sim, ground_velocity, psi)
    _check_condition(airspeed, climb_rate, sideslip, turn_rate, psi, free_track=free_track)
    # a hover-climb may give |climb_rate| above the airspeed (0): the speed through the air is then |climb_rate|
    speed = max(airspeed, abs(climb_rate))
    x0, reference = _initial_guess(sim, speed, climb_rate, sideslip, turn_rate, psi)
    condition = dict(psi=psi, airspeed=speed, climb_rate=climb_rate, sideslip=sideslip, turn_rate=turn_rate,
                     position=position)
    fun = _residual_function(sim, condition, reference)
    name = sol = None
    if cache:
        from ..config import to_dict
        from . import trim_cache

        name = trim_cache.key(to_dict(sim.config), condition, x0, reference, tol)
        sol = trim_cache.read(name, len(x0))
    res = _settled(sim, fun, sol.x) if sol is not None else None
    if sol is None or not _converged(res):  # none cached, or the physics in hand is not the one that solved it
        sol, _ = _solve(fun, x0, tol)
        res = _settled(sim, fun, sol.x)
        if name is not None and _converged(res):
            trim_cache.write(name, sol.x)
    err = _check_solution(sim, sol, res, speed)
    v_b, rates = set_steady_state(sim, sol.x[:4], sol.x[4], sol.x[5], **condition, sling_x=sol.x[6:],
                                  sling_reference=reference)
    r = sim.rotor_state()
    need = engine_power_needed(sim.config.airframe, r, speed)
    ss = sim.sling_state()
    c = PilotControls(*(float(v) for v in sol.x[:4]))
    return TrimPoint(controls=c, phi=float(sol.x[4]), theta=float(sol.x[5]), psi=psi, airspeed=speed,
                     climb_rate=climb_rate, sideslip=sideslip, turn_rate=turn_rate,
                     velocity_body=tuple(float(v) for v in v_b), rates=tuple(float(v) for v in rates),
                     position=tuple(position), thrust=r.thrust, power=r.power, tail_power=r.tail_power,
                     residual=err, sling=sol.x[6:].copy(), sling_reference=reference,
                     cable_angle_long=ss.cable_angle_long, cable_angle_lat=ss.cable_angle_lat,
                     tension=ss.tension if len(x0) > 6 else float("nan"),
                     power_accessory=sim.config.airframe.accessory_power, power_total=need,
                     **main_rotor_power_budget(sim.helicopters[0], r, climb_rate))


def hover_trim(sim: Simulator, *, position: Sequence[float] = (0.0, 0.0, -30.0), psi: float = 0.0,
               tol: float = 1e-10) -> TrimPoint:
    """Steady hover with the load hanging in equilibrium; leaves the simulator there (see :func:`trim`)."""
    return trim(sim, airspeed=0.0, psi=psi, position=position, tol=tol)


def flight_config(assignments: Sequence[str] = ()) -> Config:
    """The configuration of the trim, linearize and stability commands: the Bo105 without a load
    (``load.kind=none``), then ``assignments`` (``key=value``, as ``--set`` takes them)."""
    cfg = override(make_config("bo105"), ["load.kind=none"])
    return override(cfg, list(assignments)) if assignments else cfg


def trim_condition(config: Config, *, airspeed: float = 0.0, climb_rate: float = 0.0, sideslip: float = 0.0,
                   turn_rate: float = 0.0, altitude: float = FLIGHT_ALTITUDE) -> tuple[Simulator, TrimPoint]:
    """A new free-flying simulator of ``config`` trimmed in the condition, at ``altitude`` [m] (see :func:`trim`).

    Returns ``(sim, trim point)``; the caller closes the simulator.
    """
    sim = Simulator(config, altitude=altitude)
    try:
        tp = trim(sim, airspeed=airspeed, climb_rate=climb_rate, sideslip=sideslip, turn_rate=turn_rate,
                  position=(0.0, 0.0, -altitude))
    except BaseException:
        sim.close()
        raise
    return sim, tp
