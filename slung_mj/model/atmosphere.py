"""The air the helicopter flies through: steady wind, discrete 1-cos gusts and Dryden turbulence, seen by
each aerodynamic part at its own place.

**Dryden turbulence** (MIL-F-8785C, sec. 3.7, and MIL-HDBK-1797, low altitude, h < 1000 ft), with the
airspeed V through the field and h in feet::

    L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2                     [ft]
    sigma_w = 0.1 W_20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4
    Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
    Phi_v(w) = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v w / V)^2) / (1 + (L_v w / V)^2)^2   (and w alike)

(one-sided PSDs in rad/s, ``int_0^inf Phi = sigma^2``), W_20 the wind speed at 20 ft: light 15 kt, moderate
30 kt, severe 45 kt (MIL-F-8785C Fig. 11).  Each component is the output of its shaping filter
``sigma sqrt(2T) / (1 + T s)`` (u) or ``sigma sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2`` (v, w), T = L / V,
driven by unit white noise and discretised exactly at the physics step (the covariance of the sampled
state from Van Loan's matrix exponential), so the samples have the continuous model's variance and
autocorrelation at any step.  u lies along the mean flight path (the airspeed's direction, or the wind's in
hover), v across it, w down.  V is fixed for a run: the flight's airspeed, at least ``MIN_SPEED`` (in hover
the field is carried past by the wind).

**Where the air acts (frozen field, Taylor's hypothesis).**  The gusts and the turbulence are a field fixed
in the air mass and carried past the helicopter at V: a part ``d`` metres further back along the path sees
what the leading part saw ``d / V`` earlier.  The parts: the main-rotor hub, the tail rotor, the fuselage
reference point, each tailplane half and the fin.  The load, 15-50 m below, sits in another layer of the
field: its turbulence is ``rho`` times the helicopter's (delayed) plus ``sqrt(1 - rho^2)`` times an
independent Dryden series with the same spectrum, ``rho = exp(-dz / L_w)`` (an exponential coherence, our
approximation; it keeps the Dryden spectrum and variance at the load).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..config import Config
from ..units import FOOT, KNOT

#: W_20 of the named intensities [m/s] (MIL-F-8785C Fig. 11: light 15 kt, moderate 30 kt, severe 45 kt)
LEVELS = {"light": 15.0 * KNOT, "moderate": 30.0 * KNOT, "severe": 45.0 * KNOT}
#: the speed through the field at least [m/s] (hover: carried past by the wind)
MIN_SPEED = 5.0
#: the low-altitude model's lowest height [ft]
MIN_HEIGHT_FT = 10.0


@dataclass(frozen=True)
class DrydenParameters:
    """Intensities [m/s] and scale lengths [m] of u, v, w at one height."""

    sigma: tuple[float, float, float]
    length: tuple[float, float, float]


def dryden_low_altitude(height: float, w20: float) -> DrydenParameters:
    """MIL-F-8785C low-altitude Dryden parameters at ``height`` [m] above the ground for the wind speed
    ``w20`` [m/s] at 20 ft."""
    h = max(height / FOOT, MIN_HEIGHT_FT)
    d = 0.177 + 0.000823 * h
    lw = h * FOOT
    luv = h / d**1.2 * FOOT
    sw = 0.1 * w20
    suv = sw / d**0.4
    return DrydenParameters((suv, suv, sw), (luv, luv, lw))


def shaping_filter(sigma: float, length: float, speed: float, second_order: bool):
    """(A, B, C) of the Dryden shaping filter for unit-intensity white noise (see the module docstring)."""
    t = length / speed
    if not second_order:
        return np.array([[-1.0 / t]]), np.array([[sigma * math.sqrt(2.0 * t) / t]]), np.array([[1.0]])
    k = sigma * math.sqrt(t)
    a = np.array([[0.0, 1.0], [-1.0 / t**2, -2.0 / t]])
    b = np.array([[0.0], [1.0]])
    c = np.array([[k / t**2, k * math.sqrt(3.0) / t]])
    return a, b, c


def discretise(a: np.ndarray, b: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, chol(Q_d)) of ``x' = A x + B n``, n unit white noise, sampled every ``dt`` (Van Loan)."""
    from scipy.linalg import expm  # here, not at import: what needs no turbulence loads no scipy.linalg

    n = a.shape[0]
    m = np.zeros((2 * n, 2 * n))
    m[:n, :n] = -a
    m[:n, n:] = b @ b.T
    m[n:, n:] = a.T
    e = expm(m * dt)
    phi = e[n:, n:].T
    q = phi @ e[:n, n:]
    q = 0.5 * (q + q.T)
    return phi, np.linalg.cholesky(q + 1e-300 * np.eye(n))


def dryden_psd(omega: np.ndarray, sigma: float, length: float, speed: float, second_order: bool) -> np.ndarray:
    """The analytic one-sided Dryden PSD [(m/s)^2 / (rad/s)] at ``omega`` [rad/s]."""
    x = length * np.asarray(omega) / speed
    if not second_order:
        return sigma**2 * 2.0 * length / (math.pi * speed) / (1.0 + x * x)
    return sigma**2 * length / (math.pi * speed) * (1.0 + 3.0 * x * x) / (1.0 + x * x) ** 2


class DrydenGenerator:
    """Three Dryden components (u, v, w) [m/s] sampled every ``dt``, from a seeded generator.

    Starts in the stationary distribution (the state drawn from the Lyapunov covariance: no transient).
    The step is plain float arithmetic (it runs every physics step)."""

    def __init__(self, params: DrydenParameters, speed: float, dt: float, seed: int | np.random.Generator):
        from scipy.linalg import solve_continuous_lyapunov

        self.rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
        self.filters = []
        for i, second in enumerate((False, True, True)):
            a, b, c = shaping_filter(params.sigma[i], params.length[i], speed, second)
            phi, chol = discretise(a, b, dt)
            p = solve_continuous_lyapunov(a, -b @ b.T)
            x0 = np.linalg.cholesky(0.5 * (p + p.T)) @ self.rng.standard_normal(a.shape[0])
            self.filters.append((phi.tolist(), chol.tolist(), c.ravel().tolist(), x0.tolist()))
        self._x = [f[3] for f in self.filters]
        self._noise = np.zeros(0)
        self._i = 0

    def _normal(self) -> float:
        # draws in blocks: one call to the generator per 4096 numbers
        if self._i >= len(self._noise):
            self._noise = self.rng.standard_normal(4096)
            self._i = 0
        v = self._noise[self._i]
        self._i += 1
        return float(v)

    def step(self) -> tuple[float, float, float]:
        """The next sample (u, v, w) [m/s]."""
        out = []
        for k, (phi, chol, c, _) in enumerate(self.filters):
            x = self._x[k]
            if len(x) == 1:
                x = [phi[0][0] * x[0] + chol[0][0] * self._normal()]
                out.append(c[0] * x[0])
            else:
                n0, n1 = self._normal(), self._normal()
                x = [phi[0][0] * x[0] + phi[0][1] * x[1] + chol[0][0] * n0,
                     phi[1][0] * x[0] + phi[1][1] * x[1] + chol[1][0] * n0 + chol[1][1] * n1]
                out.append(c[0] * x[0] + c[1] * x[1])
            self._x[k] = x
        return out[0], out[1], out[2]

    def series(self, n: int) -> np.ndarray:
        """``n`` samples, shape (n, 3)."""
        return np.array([self.step() for _ in range(n)])


@dataclass(frozen=True)
class Gust:
    """A discrete 1-cos gust in time: the air's velocity rises to ``amplitude`` [m/s] along ``direction``
    (NED, normalised) and back over ``duration`` [s] from ``start`` [s]."""

    start: float
    duration: float
    amplitude: float
    direction: tuple[float, float, float] = (0.0, 1.0, 0.0)

    @classmethod
    def from_wind(cls, wind, speed: float | None = None) -> Gust:
        """The configuration's gust (``wind.gust_*``); ``speed`` [m/s] through the air turns ``gust_length``
        into a duration."""
        duration = wind.gust_length / speed if (wind.gust_length > 0 and speed) else wind.gust_duration
        return cls(wind.gust_start, duration, wind.gust_amplitude, tuple(wind.gust_direction))

    def at(self, t: float) -> tuple[float, float, float]:
        """The gust's air velocity [m/s], NED, at time t [s]."""
        if self.amplitude == 0.0 or not (self.start <= t <= self.start + self.duration):
            return (0.0, 0.0, 0.0)
        g = 0.5 * self.amplitude * (1.0 - math.cos(2.0 * math.pi * (t - self.start) / self.duration))
        n = math.sqrt(sum(c * c for c in self.direction)) or 1.0
        return tuple(g * c / n for c in self.direction)


class AirField:
    """The air's velocity (NED [m/s]) at the CG, at each aerodynamic part and at the load, over time.

    Args:
        cfg: the configuration (``wind``: steady wind, gust, turbulence; ``seed``).
        dt: the physics step [s].
        height: the flight's height above the ground [m] (sets the Dryden parameters).
        airspeed: the flight's airspeed [m/s] and ``heading`` [rad]: the direction and speed through the field.
        part_offsets: along-path distances of the parts behind the leading part are computed from these body
            positions (FRD [m]): name -> position.
        gusts: extra ``t -> NED`` gust functions (a scenario's), frozen in the field like the configured one.
        load_depth: the load's depth below the CG [m] (its layer of the field).
    """

    def __init__(self, cfg: Config, dt: float, height: float, airspeed: float, heading: float,
                 part_offsets: dict[str, Sequence[float]], gusts: Sequence = (), load_depth: float | None = None):
        w = cfg.wind
        self.steady = np.asarray(w.velocity, dtype=float)
        self.dt = dt
        self.gusts = list(gusts)
        # speed and direction through the field: the airspeed (forward flight), or the wind's (hover)
        wind_h = math.hypot(self.steady[0], self.steady[1])
        if airspeed > wind_h:
            self.speed, chi = airspeed, heading
        else:
            self.speed, chi = wind_h, math.atan2(-self.steady[1], -self.steady[0]) if wind_h > 0 else heading
        self.speed = max(self.speed, MIN_SPEED)
        self.chi = chi
        if w.gust_amplitude > 0:
            self.gusts.append(Gust.from_wind(w, self.speed).at)
        c, s = math.cos(chi), math.sin(chi)
        self._path = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # (u, v, w) of the path -> NED
        # along-path offsets: a part ahead of the CG by x sees the field x / V earlier (body x along the path)
        xs = {name: float(p[0]) for name, p in part_offsets.items()}
        lead = max([0.0, *xs.values()])
        self.delays = {name: (lead - x) / self.speed if w.frozen_field else 0.0 for name, x in xs.items()}
        self.delays["cg"] = lead / self.speed if w.frozen_field else 0.0
        self.turbulence = None
        self.load_mix = None
        w20 = LEVELS.get(w.intensity, w.speed_20ft) if w.turbulence == "dryden" else 0.0
        if w20 > 0.0:  # turbulence of zero intensity is calm air (and its covariance has no Cholesky factor)
            self.params = dryden_low_altitude(height, w20)
            ss = np.random.SeedSequence(cfg.seed)
            heli_seed, load_seed = ss.spawn(2)
            self.turbulence = DrydenGenerator(self.params, self.speed, dt, np.random.default_rng(heli_seed))
            if load_depth is not None:
                rho = math.exp(-abs(load_depth) / self.params.length[2])
                self.load_mix = (rho, math.sqrt(1.0 - rho * rho),
                                 DrydenGenerator(self.params, self.speed, dt, np.random.default_rng(load_seed)))
        # the leading part's samples, one per step: turbulence and gusts apart (the load decorrelates the
        # turbulence only: a discrete gust is one large eddy)
        self._turb: list[np.ndarray] = []
        self._gust: list[np.ndarray] = []
        self._n_hist = int(math.ceil(max(self.delays.values(), default=0.0) / dt)) + 3
        self._load_indep = np.zeros(3)

    def advance(self, t: float) -> None:
        """Generate the field's sample at sim time ``t`` [s] (call once per physics step, in order)."""
        turb = self._path @ np.array(self.turbulence.step()) if self.turbulence is not None else np.zeros(3)
        gust = np.zeros(3)
        for g in self.gusts:
            gust += np.asarray(g(t))
        self._turb.append(turb)
        self._gust.append(gust)
        if len(self._turb) > self._n_hist:
            del self._turb[0]
            del self._gust[0]
        if self.load_mix is not None:
            self._load_indep = self._path @ np.array(self.load_mix[2].step())

    @staticmethod
    def _delayed(buf: list[np.ndarray], steps: float) -> np.ndarray:
        """The sample ``steps`` physics steps ago (linear interpolation; the oldest kept at the start)."""
        if not buf:
            return np.zeros(3)
        i = int(math.floor(steps))
        f = steps - i
        n = len(buf)
        a = buf[max(0, n - 1 - i)]
        b = buf[max(0, n - 2 - i)]
        return a + f * (b - a)

    def at(self, part: str) -> np.ndarray:
        """The air's velocity [m/s], NED, at ``part`` (``cg``, a part's name, or ``load``) now."""
        key = "cg" if part == "load" else part
        steps = self.delays[key] / self.dt
        turb = self._delayed(self._turb, steps)
        gust = self._delayed(self._gust, steps)
        if part == "load" and self.load_mix is not None:
            rho, rest, _ = self.load_mix
            turb = rho * turb + rest * self._load_indep
        return self.steady + turb + gust
