"""The autopilot's design: LQR state feedback on the linear model with the load, one design per airspeed.

Plant (per design speed, from :mod:`slung_mj.analysis.linearize` about a level trim at that airspeed):

* the helicopter and the load: the 13 states of Thanapalan and Zhang's form ``[u w q theta v p phi r psi
  theta_c phi_c theta_c_dot phi_c_dot]`` (the cable angles of HALAS eqs. 21-23), with the sling replaced for
  the design by a rigid one of the same length and the load by a point of the same mass (the elastic
  sling's bounce, at 1-2 Hz, lies above the loops' bandwidth); without a load, Padfield's 9 states;
* the held point's position error in the reference heading frame (x forward, y starboard, z down), whose
  rate is the linearised earth velocity of the CG (or, for load positioning, of the load);
* integrals of those position errors (no steady offset from a weight change, a load set down, a steady
  wind);
* first-order actuators ``delta_dot = (delta_c - delta) / tau`` on the four controls, so that the loops
  are designed, and their margins measured, with the actuators in them.

Each design solves the continuous algebraic Riccati equation (``scipy.linalg.solve_continuous_are``) with
Bryson's-rule weights (:data:`SCALES`, the largest acceptable deviation of each state and control).  The
SCAS of a classical design is the attitude and rate part of the gain (cyclics and pedal on p, q, r, phi,
theta), the outer loops its velocity, position, height and heading part, and the ALDS its cable-angle part
(HALAS's automatic load damping): the design without ALDS is made on the model with the load frozen (its
weight and inertia carried, the swing invisible) and flown with those columns zero.

Variants (:data:`VARIANTS`): ``position`` (hold a point, or a point moving at the reference velocity),
``velocity`` (ground-velocity, height and heading hold: no horizontal position feedback), ``load`` (ALPS:
hold the load over a point, the helicopter free to move), ``attitude`` (attitude command, attitude hold:
the attitude follows references, height and heading are held, the velocities loosely), each with ALDS,
and ``position-noalds``, ``velocity-noalds``, ``attitude-noalds`` without.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import solve_continuous_are

from ... import frames
from ...analysis.linearize import FLAP_STATES, INFLOW_STATES, linearize
from ...analysis.trim import trim
from ...config import Config, override
from ...model.sim import Simulator
from ...model.state import CONTROL_NAMES

if TYPE_CHECKING:
    from collections.abc import Sequence

HELI = ("u", "w", "q", "theta", "v", "p", "phi", "r", "psi")
CABLE = ("theta_c", "phi_c", "theta_c_dot", "phi_c_dot")
ACTUATORS = tuple(f"act_{n}" for n in CONTROL_NAMES)
VARIANTS = ("position", "velocity", "load", "attitude", "position-noalds", "velocity-noalds", "attitude-noalds")
#: Bryson's rule: the largest acceptable deviation of each state [SI] and of each control [rad]
SCALES = {"u": 1.0, "w": 0.5, "v": 1.0, "q": 0.15, "p": 0.15, "r": 0.1, "theta": 0.08, "phi": 0.08, "psi": 0.05,
          "theta_c": 0.05, "phi_c": 0.05, "theta_c_dot": 0.05, "phi_c_dot": 0.05,
          "x": 1.5, "y": 1.5, "z": 0.8, "int_x": 6.0, "int_y": 6.0, "int_z": 3.0,
          **{a: 1.0 for a in ACTUATORS},
          # the disc's tilt, fed back where the rotor's flapping is a state (flap_dynamics; blade flap sensors)
          **{s: 0.05 for s in FLAP_STATES}}
CONTROL_SCALES = (0.04, 0.04, 0.04, 0.08)
#: the position states of each variant: (names, which point: "cg" or "load" for x and y)
_POSITIONS = {"position": (("x", "y", "z"), "cg"), "velocity": (("x", "y", "z"), "cg"),
              "load": (("x", "y", "z"), "load"), "attitude": (("z",), "cg")}
#: the position errors whose integrals are states too
_INTEGRATED = {"position": ("x", "y", "z"), "velocity": ("z",), "load": ("x", "y", "z"), "attitude": ("z",)}
#: velocity hold: the horizontal position error (of a point moving at the commanded velocity, i.e. the
#: integral of the velocity error) is held loosely, so that a steady disturbance leaves no velocity error
VELOCITY_SCALES = {"x": 40.0, "y": 40.0}
#: attitude command (ACAH): the attitude is commanded, so the translational velocities are held loosely
ATTITUDE_SCALES = {"u": 5.0, "v": 3.0}


def design_config(cfg: Config) -> Config:
    """The design model of ``cfg``: its sling made rigid (same length) and its load a point (same mass and
    drag area), or ``cfg`` itself without a load.  A bridle becomes one rope from the hook to the load's CG
    (the pendulum of a bridle swinging as a rigid pyramid about its hook)."""
    if cfg.load.kind == "none":
        return cfg
    sets = ["sling.hoist=false", "sling.kind=rigid"]
    if cfg.sling.legs > 1:
        from ...model.load import make_load
        from ...model.sling import make_sling

        drop = make_sling(cfg, make_load(cfg)).pendulum_length()
        cfg = dataclasses.replace(cfg, sling=dataclasses.replace(cfg.sling, legs=1, length=drop),
                                  hook=dataclasses.replace(cfg.hook, count=1, positions=None),
                                  load=dataclasses.replace(cfg.load, attach_points=None))
    if cfg.load.kind != "point":
        sets += ["load.kind=point", f"load.mass={cfg.load.mass}"]
    return override(cfg, sets)


@dataclass
class Plant:
    """An augmented linear design model ``z_dot = A z + B delta_c``; ``states`` name the entries of z."""

    A: np.ndarray
    B: np.ndarray
    states: tuple[str, ...]


@dataclass
class DesignPoint:
    """One airspeed of the schedule: the trim, the gains of each variant and their closed-loop analysis.

    ``gains[variant]`` is K (4, n) on :attr:`states` (zero columns where the variant does not feed a state
    back); ``delta_c = u_trim - K (z - z_trim)``."""

    airspeed: float
    trim_controls: tuple[float, float, float, float]
    trim_attitude: tuple[float, float]  # (phi, theta) [rad]
    trim_velocity_body: tuple[float, float, float]  # (u, v, w) [m/s]
    trim_cable: tuple[float, float]  # (theta_c, phi_c) [rad]
    states: tuple[str, ...]
    gains: dict[str, np.ndarray]
    analysis: dict[str, dict] = field(default_factory=dict)
    pendulum_frequency: float | None = None  # closed-loop pendulum (no ALDS) [rad/s]
    pendulum_damping_open: float | None = None  # ... and its damping ratio
    #: the plant each variant's analysis closes the loop on, by base variant (a "-noalds" variant shares its
    #: base's): what a cached schedule is checked against (:func:`slung_mj.control.autopilot.schedule.verify`)
    plants: dict[str, Plant] = field(default_factory=dict)
    #: the disc's tilt (beta_1c, beta_1s) at the trim [rad], shaft axes of the rotor's sense, where the
    #: flapping is a state (flap_dynamics; else zeros)
    trim_flap: tuple[float, float] = (0.0, 0.0)


def _jacobian(f, x0: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """d f / d x at ``x0`` by central differences, shape (len(f(x0)), len(x0))."""
    n = len(x0)
    cols = []
    for j in range(n):
        dx = np.zeros(n)
        dx[j] = h
        cols.append((f(x0 + dx) - f(x0 - dx)) / (2 * h))
    return np.array(cols).T


def _velocity_rows(lm_states: Sequence[str], x0: np.ndarray, psi_ref: float) -> np.ndarray:
    """Jacobian (3, n) of the earth velocity of the CG in the reference heading frame, w.r.t. x."""
    idx = {n: i for i, n in enumerate(lm_states)}

    def vel(x):
        r_fe = frames.euler_to_dcm(x[idx["phi"]], x[idx["theta"]], x[idx["psi"]])
        v = r_fe @ np.array([x[idx["u"]], x[idx["v"]], x[idx["w"]]])
        c, s = math.cos(psi_ref), math.sin(psi_ref)
        return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]])

    return _jacobian(vel, x0)


def _load_offset_jacobian(lm_states: Sequence[str], x0: np.ndarray, psi_ref: float, hook: Sequence[float],
                          length: float) -> np.ndarray:
    """Jacobian (3, n) of the load's position relative to the CG, reference heading frame, w.r.t. x: the hook
    offset turned by the attitude plus the cable (HALAS eqs. 21-23 inverted) at the cable angles."""
    idx = {n: i for i, n in enumerate(lm_states)}

    def offset(x):
        r_fe = frames.euler_to_dcm(x[idx["phi"]], x[idx["theta"]], x[idx["psi"]])
        hook_e = r_fe @ np.asarray(hook, float)
        tx, ty = math.tan(x[idx["theta_c"]]), -math.tan(x[idx["phi_c"]])
        zc = length / math.sqrt(1.0 + tx * tx + ty * ty)
        dpsi = x[idx["psi"]] - psi_ref
        c, s = math.cos(dpsi), math.sin(dpsi)
        cable = np.array([c * zc * tx - s * zc * ty, s * zc * tx + c * zc * ty, zc])
        cr, sr = math.cos(psi_ref), math.sin(psi_ref)
        hook_h = np.array([cr * hook_e[0] + sr * hook_e[1], -sr * hook_e[0] + cr * hook_e[1], hook_e[2]])
        return hook_h + cable

    return _jacobian(offset, x0)


def augment(lm, variant: str, tau: float, hook=None, length: float | None = None) -> Plant:
    """The design plant of ``variant`` around the linear model ``lm`` (see the module docstring)."""
    base = variant.removesuffix("-noalds")
    pos_names, point = _POSITIONS[base]
    A, B = lm.A, lm.B
    n = A.shape[0]
    cv = _velocity_rows(lm.states, lm.x0, lm.trim.psi)
    rows_a, rows_b = [], []
    for name in pos_names:
        k = "xyz".index(name)
        ra, rb = cv[k].copy(), np.zeros(4)
        if point == "load" and name != "z":
            j = _load_offset_jacobian(lm.states, lm.x0, lm.trim.psi, hook, length)[k]
            ra = ra + j @ A
            rb = j @ B
        rows_a.append(ra)
        rows_b.append(rb)
    npos = len(pos_names)
    ints = _INTEGRATED[base]
    nint = len(ints)
    nz = n + npos + nint + 4
    Az = np.zeros((nz, nz))
    Bz = np.zeros((nz, 4))
    act = slice(n + npos + nint, nz)
    Az[:n, :n] = A
    Az[:n, act] = B
    for i in range(npos):
        Az[n + i, :n] = rows_a[i]
        Az[n + i, act] = rows_b[i]
    for k, name in enumerate(ints):
        Az[n + npos + k, n + pos_names.index(name)] = 1.0
    Az[act, act] = -np.eye(4) / tau
    Bz[act, :] = np.eye(4) / tau
    states = tuple(lm.states) + pos_names + tuple(f"int_{p}" for p in ints) + ACTUATORS
    return Plant(Az, Bz, states)


#: in forward flight (above 10 m/s) sideslip matters more than heading: a heading change is a turn, and the
#: nose should follow the flight path rather than lead it
FORWARD_SCALES = {"v": 0.5, "psi": 0.15}
FORWARD_SPEED = 10.0


def scales(speed: float, variant: str = "position") -> dict[str, float]:
    """The Bryson deviations at airspeed ``speed`` [m/s] for ``variant``."""
    out = SCALES | FORWARD_SCALES if speed > FORWARD_SPEED else dict(SCALES)
    if variant.startswith("attitude"):
        out |= ATTITUDE_SCALES
    if variant.startswith("velocity"):
        out |= VELOCITY_SCALES
    return out


def lqr(plant: Plant, speed: float = 0.0, variant: str = "position") -> np.ndarray:
    """K (4, n) minimising the integral of z' Q z + u' R u with Bryson's-rule Q and R (:func:`scales`)."""
    sc = scales(speed, variant)
    q = np.diag([1.0 / sc[s] ** 2 for s in plant.states])
    r = np.diag([1.0 / c**2 for c in CONTROL_SCALES])
    return riccati_gain(plant, q, r)


def riccati_gain(plant: Plant, q: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The LQR gain K = R^-1 B' P of ``plant`` for the weights ``q`` (n, n) and ``r`` (m, m), P from the
    continuous algebraic Riccati equation."""
    p = solve_continuous_are(plant.A, plant.B, q, r)
    return np.linalg.solve(r, plant.B.T @ p)


def expand(k: np.ndarray, states: Sequence[str], onto: Sequence[str]) -> np.ndarray:
    """The gain ``k`` on ``states`` as a gain on the state list ``onto`` (zero where ``states`` lacks one)."""
    out = np.zeros((k.shape[0], len(onto)))
    for j, s in enumerate(states):
        out[:, onto.index(s)] = k[:, j]
    return out


# -------------------------------------------------------------------------------------------- analysis

_GROUPS = {"surge": ("u", "x", "int_x"), "heave": ("w", "z", "int_z"), "pitch": ("q", "theta"),
           "sway": ("v", "y", "int_y"), "roll": ("p", "phi"), "yaw": ("r", "psi"),
           "longitudinal pendulum": ("theta_c", "theta_c_dot"), "lateral pendulum": ("phi_c", "phi_c_dot"),
           "actuator": ACTUATORS, "inflow": INFLOW_STATES, "flapping": FLAP_STATES}


#: deviations of similar significance, for naming modes (independent of the design weights)
_NAME_SCALES = {"u": 1.0, "w": 1.0, "v": 1.0, "q": 0.1, "p": 0.1, "r": 0.1, "theta": 0.05, "phi": 0.05,
                "psi": 0.05, "theta_c": 0.05, "phi_c": 0.05, "theta_c_dot": 0.05, "phi_c_dot": 0.05,
                "x": 1.0, "y": 1.0, "z": 1.0, "int_x": 5.0, "int_y": 5.0, "int_z": 5.0,
                **{s: 0.005 for s in INFLOW_STATES}, **{s: 0.01 for s in FLAP_STATES}}


def name_modes(a_cl: np.ndarray, states: Sequence[str]) -> list[tuple[complex, str, float]]:
    """The closed-loop modes: (eigenvalue, name, damping ratio) for each eigenvalue with Im >= 0.

    The eigenvectors' states are scaled by :data:`_NAME_SCALES`.  The longitudinal (lateral) pendulum is the
    mode with the largest share of its eigenvector in theta_c, theta_c_dot (phi_c, phi_c_dot); every other
    mode is named by the group of states with the largest share."""
    lam, vec = np.linalg.eig(a_cl)
    scale = np.array([_NAME_SCALES.get(s, 0.05) for s in states])
    keep = [k for k in range(len(lam)) if lam[k].imag >= -1e-9]
    shares = []
    for k in keep:
        w = np.abs(vec[:, k]) / scale
        w2 = w**2 / np.sum(w**2)
        shares.append({g: float(np.sum(w2[[states.index(s) for s in members if s in states]]))
                       for g, members in _GROUPS.items()})
    names = [max((g for g in sh if not g.endswith("pendulum")), key=sh.get) for sh in shares]
    for g in ("longitudinal pendulum", "lateral pendulum"):
        if any(s[g] > 0 for s in shares):
            best = max(range(len(keep)), key=lambda i, g=g: shares[i][g])
            if not names[best].endswith("pendulum"):
                names[best] = g
    out = []
    for i, k in enumerate(keep):
        zeta = -lam[k].real / abs(lam[k]) if abs(lam[k]) > 0 else 1.0
        out.append((complex(lam[k]), names[i], float(zeta)))
    return sorted(out, key=lambda m: m[0].real, reverse=True)


def loop_margins(plant: Plant, k: np.ndarray, delay: float = 0.0,
                 names: Sequence[str] = CONTROL_NAMES) -> list[dict]:
    """Gain and phase margins of each control loop broken at the actuator command, the others closed:
    ``L_i(s) = K_i (s I - A + B K - B_i K_i)^-1 B_i e^(-s delay)``.  The gain margin is the smallest distance
    in dB to instability, upward or downward (LQR loops can be conditionally stable).  ``names``: the loops, one
    per column of ``plant.B``."""
    a, b = plant.A, plant.B
    a_cl = a - b @ k
    w = np.logspace(-3, 3, 6000)
    out = []
    for i, name in enumerate(names):
        ai = a_cl + np.outer(b[:, i], k[i])
        lam, vec = np.linalg.eig(ai)
        left = k[i] @ vec
        right = np.linalg.solve(vec, b[:, i])
        lw = (left * right)[None, :] / (1j * w[:, None] - lam[None, :])
        loop = lw.sum(axis=1) * np.exp(-1j * w * delay)
        mag = np.abs(loop)
        phase = np.unwrap(np.angle(loop))
        pm = math.inf
        for j in np.where(np.diff(np.sign(mag - 1.0)) != 0)[0]:
            t = (1.0 - mag[j]) / (mag[j + 1] - mag[j])
            ph = math.degrees(phase[j] + t * (phase[j + 1] - phase[j]))
            pm = min(pm, (ph + 360.0) % 360.0 - 180.0)  # 180 deg + the phase, wrapped to [-180, 180)
        gm = math.inf
        # phase crossovers: Im(L) = 0 with Re(L) < 0
        re, im = loop.real, loop.imag
        for j in np.where(np.diff(np.sign(im)) != 0)[0]:
            t = -im[j] / (im[j + 1] - im[j])
            r_ = re[j] + t * (re[j + 1] - re[j])
            if r_ < 0:
                gm = min(gm, abs(20 * math.log10(abs(r_))))
        out.append({"loop": name, "gain_margin_db": gm, "phase_margin_deg": pm})
    return out


def analyse(plant: Plant, k: np.ndarray, delay: float = 0.0) -> dict:
    """Closed-loop eigenvalues with names, minimum damping ratio, pendulum damping ratio, loop margins."""
    a_cl = plant.A - plant.B @ k
    modes = name_modes(a_cl, plant.states)
    pend = [z for _, n, z in modes if n.endswith("pendulum")]
    return {"eigenvalues": [[m[0].real, m[0].imag] for m in modes], "names": [m[1] for m in modes],
            "damping": [m[2] for m in modes], "min_damping": min(m[2] for m in modes),
            "stable": bool(max(m[0].real for m in modes) < 0),
            "pendulum_damping": min(pend) if pend else None, "margins": loop_margins(plant, k, delay)}


# -------------------------------------------------------------------------------------------- a design point


def _linear(cfg: Config, speed: float, freeze_load: bool):
    sim = Simulator(cfg, altitude=400.0)
    try:
        tp = trim(sim, airspeed=speed, position=(0.0, 0.0, -400.0))
        has_load = sim.sling is not None
        model = "helicopter" if (freeze_load or not has_load) else "slung"
        lm = linearize(sim, tp, model=model, freeze_load=freeze_load and has_load)
        length = sim.sling_state().length if has_load else None
        return lm, tp, length
    finally:
        sim.close()


def _design_variants(lm, frozen, tau: float, hook, length: float | None, speed: float, *,
                     has_load: bool) -> tuple[dict, dict, tuple[str, ...]]:
    """The LQR design of every variant at airspeed ``speed`` [m/s].

    ``lm`` is the linear model with the load swinging, ``frozen`` with it frozen (its weight and inertia
    carried); ``tau`` [s] the actuator lag, ``hook`` and ``length`` [m] the sling's geometry.  A variant
    with ALDS is designed on the full plant; one without (and every variant without a load) on the frozen
    model's, so that its gain has no cable-angle columns; either with a dynamic inflow's states eliminated (their
    quasi-steady reduction: only the analysis plants keep them) and a flapping's kept (the gains feed back the
    disc's tilt).  Returns ``(gains, plants, states)``: each
    variant's gain K with the states it is on, each variant's full plant (what its analysis closes the
    loop on), and the longest state list of the full plants (the one every gain is expanded onto)."""
    full_states = None
    gains, plants = {}, {}
    # the design models: a dynamic inflow's states eliminated (themselves without one)
    lm_design, frozen_design = lm.quasi_steady(INFLOW_STATES), frozen.quasi_steady(INFLOW_STATES)
    for variant in VARIANTS:
        base = variant.removesuffix("-noalds")
        if variant == "load" and not has_load:
            continue
        plant_full = augment(lm, base, tau, hook, length)
        if full_states is None or len(plant_full.states) > len(full_states):
            full_states = plant_full.states
        if variant.endswith("-noalds") or not has_load:
            plant_design = augment(frozen_design, base, tau, hook, length)
        else:
            plant_design = plant_full if lm_design is lm else augment(lm_design, base, tau, hook, length)
        k = lqr(plant_design, speed, variant)
        gains[variant] = (k, plant_design.states)
        plants[variant] = plant_full
    return gains, plants, full_states


def _pendulum_without_alds(analysis: dict) -> tuple[float, float] | None:
    """The least-damped oscillatory pendulum mode of a closed-loop analysis (the position variant's without
    ALDS): ``(|lambda| [rad/s], damping ratio)``, or None when no pendulum mode oscillates."""
    pend = [(complex(*e), z) for e, n, z in zip(analysis["eigenvalues"], analysis["names"], analysis["damping"],
                                                strict=True) if n.endswith("pendulum") and e[1] > 1e-6]
    if not pend:
        return None
    lam, z = min(pend, key=lambda p: p[1])
    return abs(lam), z


def design_point(cfg: Config, speed: float, delay: float = 0.0) -> DesignPoint:
    """Trim, linearise and design every variant at airspeed ``speed`` [m/s] (``cfg`` as flown: the design
    model is :func:`design_config` of it).

    With a dynamic inflow (``airframe.main_rotor.dynamic_inflow``) the gains are designed on the linear models
    with its states eliminated (:meth:`~slung_mj.analysis.linearize.LinearModel.quasi_steady`: the autopilot
    cannot measure the inflow), and every analysis closes the loop on the model with them;
    ``margins_quasi_steady`` keeps each loop's margins without them, so that the difference is the phase (and
    gain) the inflow's lag costs.  With the flapping's dynamics (``flap_dynamics``) the disc's tilt is a state
    of the design too, fed back as blade flap sensors measure it: designed without it, the disc's lag near the
    cyclic loops' crossover cost them 40-58 deg of phase margin."""
    dcfg = design_config(cfg)
    ap = cfg.autopilot
    has_load = dcfg.load.kind != "none"
    lm, tp, length = _linear(dcfg, speed, freeze_load=False)
    hook = dcfg.hook_position
    frozen = _linear(dcfg, speed, freeze_load=True)[0] if has_load else lm
    gains, plants, full_states = _design_variants(lm, frozen, ap.actuator_lag, hook, length, speed,
                                                  has_load=has_load)
    # one state list for every variant: the position variant's (the load variant has the same names)
    states = full_states
    out_gains = {v: expand(k, s, states) for v, (k, s) in gains.items()}
    analysis = {}
    lm_quasi = lm.quasi_steady(INFLOW_STATES)
    for variant, plant in plants.items():
        analysis[variant] = analyse(plant, out_gains[variant][:, [states.index(s) for s in plant.states]], delay)
        if lm_quasi is not lm:
            quasi = augment(lm_quasi, variant.removesuffix("-noalds"), ap.actuator_lag, hook, length)
            k = out_gains[variant][:, [states.index(s) for s in quasi.states]]
            analysis[variant]["margins_quasi_steady"] = loop_margins(quasi, k, delay)
    cable = (tp.cable_angle_long, tp.cable_angle_lat) if has_load else (0.0, 0.0)
    point = DesignPoint(airspeed=speed, trim_controls=tp.controls.as_tuple(), trim_attitude=(tp.phi, tp.theta),
                        trim_velocity_body=tp.velocity_body,
                        trim_cable=tuple(0.0 if not math.isfinite(c) else float(c) for c in cable),
                        states=states, gains=out_gains, analysis=analysis,
                        plants={v: p for v, p in plants.items() if not v.endswith("-noalds")},
                        trim_flap=tuple(float(lm.x0[lm.states.index(s)]) if s in lm.states else 0.0
                                        for s in FLAP_STATES))
    if has_load:
        pendulum = _pendulum_without_alds(analysis["position-noalds"])
        if pendulum is not None:
            point.pendulum_frequency, point.pendulum_damping_open = pendulum
    return point
