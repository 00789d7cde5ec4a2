"""The analytic side of the sling vibration study: closed forms and small eigenproblems, no simulation.

Seed Table 1 (:class:`SeedParameters`, :func:`table1`), the single-DOF responses (:class:`SDOF`,
:func:`free_response`, :func:`harmonic_response`, :func:`step_response`, :func:`seed_formula_notes`),
the continuum rod with a tip mass and the equivalent masses, the chain's lumped axial model, the hanging
chain / taut string / compound pendulum / N-link transverse models, the four response cases with their
slack check and reference models, the materials table and the two-DOF heave-bounce frequencies.

Conventions: SI units throughout.  ``x`` is the load's displacement DOWNWARD from its static
equilibrium on the sling (extra stretch) [m]; forces on the load are positive downward [N].
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import brentq
from scipy.special import jv, yv

from ...units import G0

G = G0  #: standard gravity [m/s^2] (the configuration's default); the default of the ``g`` arguments


# ============================================================================ seed parameters (Table 1)


@dataclass(frozen=True)
class SeedParameters:
    """The seed's Table 1 inputs (SI).

    cable_mass m [kg], load_mass M [kg], diameter D [m], length L [m], youngs_modulus E [Pa],
    damping_ratio zeta [-], excitation omega [rad/s], force F0 [N], x0 [m], xdot0 [m/s].
    """

    cable_mass: float = 80.0
    load_mass: float = 2000.0
    diameter: float = 0.038
    length: float = 10.0
    youngs_modulus: float = 2.1e11
    damping_ratio: float = 0.5
    excitation: float = 70.0
    force: float = 2000.0
    x0: float = 0.25
    xdot0: float = 0.0

    @property
    def area(self) -> float:
        """Cross-section A = pi D^2 / 4 [m^2] (a solid bar: the seed uses the full circle)."""
        return math.pi / 4.0 * self.diameter**2

    @property
    def axial_stiffness(self) -> float:
        """EA [N]."""
        return self.youngs_modulus * self.area

    @property
    def stiffness(self) -> float:
        """k = EA / L [N/m] (Table 1)."""
        return self.axial_stiffness / self.length

    @property
    def mass_per_length(self) -> float:
        """mu = m / L [kg/m]."""
        return self.cable_mass / self.length

    @property
    def equivalent_mass_seed(self) -> float:
        """The seed's m_eq = M + (33/140) m [kg] (the transverse cantilever-beam coefficient)."""
        return self.load_mass + 33.0 / 140.0 * self.cable_mass


SEED = SeedParameters()

#: Table 1 as printed in the seed: (name, formula, printed value, unit)
SEED_TABLE1_PRINTED = (
    ("cable_mass", "N/A", 80.0, "kg"),
    ("load_mass", "N/A", 2000.0, "kg"),
    ("equivalent_mass", "M + (33/140) m", 2019.0, "kg"),
    ("cable_diameter", "N/A", 0.038, "m"),
    ("cable_length", "N/A", 10.0, "m"),
    ("cross_section_area", "pi D^2 / 4", 1.134e-3, "m^2"),
    ("youngs_modulus", "N/A", 2.1e11, "Pa"),
    ("cable_stiffness", "k = EA / L", 2.3814e7, "N/m"),
    ("natural_frequency", "sqrt(k / m_eq)", 108.6, "rad/s"),
    ("damping_ratio", "c / c_c", 0.5, "-"),
    ("damped_frequency", "sqrt(1 - zeta^2) omega_n", 94.05, "rad/s"),
    ("excitation_frequency", "N/A", 70.0, "rad/s"),
    ("frequency_ratio", "r = omega / omega_n", 0.64, "-"),
    ("force", "N/A", 2000.0, "N"),
    ("static_deflection", "F0 / k", 8.399e-5, "m"),
)


def table1(p: SeedParameters = SEED) -> list[dict]:
    """Table 1 recomputed from its inputs, next to the seed's printed values.

    Returns rows ``{parameter, formula, seed, computed, unit, rel_diff}`` (rel_diff = computed/seed - 1).
    """
    wn = math.sqrt(p.stiffness / p.equivalent_mass_seed)
    computed = {
        "cable_mass": p.cable_mass, "load_mass": p.load_mass, "equivalent_mass": p.equivalent_mass_seed,
        "cable_diameter": p.diameter, "cable_length": p.length, "cross_section_area": p.area,
        "youngs_modulus": p.youngs_modulus, "cable_stiffness": p.stiffness, "natural_frequency": wn,
        "damping_ratio": p.damping_ratio, "damped_frequency": wn * math.sqrt(1 - p.damping_ratio**2),
        "excitation_frequency": p.excitation, "frequency_ratio": p.excitation / wn, "force": p.force,
        "static_deflection": p.force / p.stiffness,
    }
    return [{"parameter": name, "formula": formula, "seed": printed, "computed": computed[name], "unit": unit,
             "rel_diff": computed[name] / printed - 1.0} for name, formula, printed, unit in SEED_TABLE1_PRINTED]


# ============================================================================ single-DOF analytic responses


@dataclass(frozen=True)
class SDOF:
    """m x'' + c x' + k x = F(t): mass m [kg], stiffness k [N/m], damping ratio zeta [-] (< 1)."""

    mass: float
    stiffness: float
    zeta: float

    @property
    def omega_n(self) -> float:
        """omega_n = sqrt(k / m) [rad/s]."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def omega_d(self) -> float:
        """omega_d = omega_n sqrt(1 - zeta^2) [rad/s] (Table 1)."""
        return self.omega_n * math.sqrt(1.0 - self.zeta**2)

    @property
    def damping(self) -> float:
        """c = 2 zeta sqrt(k m) [N s/m] (zeta = c / c_c)."""
        return 2.0 * self.zeta * math.sqrt(self.stiffness * self.mass)


def free_response(t, s: SDOF, x0: float, v0: float = 0.0):
    """Free response from x(0) = x0 [m], x'(0) = v0 [m/s]; returns (x [m], x' [m/s]) at times t [s].

    Textbook form (e.g. Rao, Mechanical Vibrations, sec. 2.6), underdamped:
    ``x = exp(-zeta wn t) (x0 cos wd t + (v0 + zeta wn x0) / wd sin wd t)``
    ``  = X0 exp(-zeta wn t) cos(wd t - phi)``,
    ``X0 = sqrt(x0^2 + ((v0 + zeta wn x0) / wd)^2)``, ``tan phi = (v0 + zeta wn x0) / (wd x0)``;
    for zeta = 0 this is seed eq. (1) with X0 = sqrt(x0^2 + (v0 / wn)^2), tan phi = -v0 / (wn x0)
    in the seed's ``cos(wn t + phi)`` form.
    """
    t = np.asarray(t, float)
    sig, wd = s.zeta * s.omega_n, s.omega_d
    a, b = x0, (v0 + sig * x0) / wd
    e, c, sn = np.exp(-sig * t), np.cos(wd * t), np.sin(wd * t)
    x = e * (a * c + b * sn)
    v = e * ((wd * b - sig * a) * c - (sig * b + wd * a) * sn)
    return x, v


def harmonic_amplitude_phase(s: SDOF, f0: float, omega: float) -> tuple[float, float]:
    """Steady state of F0 sin(omega t): x_p = X sin(omega t - phi); returns (X [m], phi [rad]).

    ``X = (F0/k) / sqrt((1 - r^2)^2 + (2 zeta r)^2)`` (seed eq. 3.3, correct), and
    ``phi = atan2(2 zeta r, 1 - r^2)`` (the seed's eq. 3.4 prints the tangent, not the angle).
    """
    r = omega / s.omega_n
    amp = f0 / s.stiffness / math.sqrt((1 - r * r) ** 2 + (2 * s.zeta * r) ** 2)
    return amp, math.atan2(2 * s.zeta * r, 1 - r * r)


def harmonic_response(t, s: SDOF, f0: float, omega: float, x0: float = 0.0, v0: float = 0.0):
    """Complete response to F(t) = F0 sin(omega t) [N] from x0, v0: returns (x, x').

    x = x_h + x_p (seed eq. 3 form): x_p = X sin(omega t - phi); the transient x_h is the free
    response from ``x0 - x_p(0)``, ``v0 - x_p'(0)`` -- the seed's eqs. 3.1-3.2 take the transient's
    amplitude and phase from x0, v0 alone, which is only right when the particular solution
    starts at rest at zero.
    """
    t = np.asarray(t, float)
    amp, phi = harmonic_amplitude_phase(s, f0, omega)
    xp, vp = amp * np.sin(omega * t - phi), amp * omega * np.cos(omega * t - phi)
    xh, vh = free_response(t, s, x0 + amp * math.sin(phi), v0 - amp * omega * math.cos(phi))
    return xh + xp, vh + vp


def step_response(t, s: SDOF, f0: float, x0: float = 0.0, v0: float = 0.0):
    """Response to a step force F0 [N] applied at t = 0 from x0, v0: returns (x, x').

    With x0 = v0 = 0 this equals seed eq. 4 (:func:`seed_step_response`).
    """
    dst = f0 / s.stiffness
    xh, vh = free_response(t, s, x0 - dst, v0)
    return dst + xh, vh


def seed_step_response(t, s: SDOF, f0: float):
    """Seed eq. 4 as printed (correct, zero initial conditions):
    ``x = d_st [1 - exp(-zeta wn t) cos(wd t - phi0) / sqrt(1 - zeta^2)]``, ``tan phi0 = zeta / sqrt(1 - zeta^2)``."""
    t = np.asarray(t, float)
    z = s.zeta
    phi0 = math.atan(z / math.sqrt(1 - z * z))
    return f0 / s.stiffness * (1 - np.exp(-z * s.omega_n * t) * np.cos(s.omega_d * t - phi0) / math.sqrt(1 - z * z))


def seed_formula_notes(p: SeedParameters = SEED) -> list[dict]:
    """The seed's printed amplitude/phase formulas checked against the textbook ones, at Table 1 values.

    Each entry: equation, printed form, correct form, the value each gives (SI), and a comment.
    """
    s = SDOF(p.equivalent_mass_seed, p.stiffness, p.damping_ratio)
    wn, wd, z, x0, v0 = s.omega_n, s.omega_d, s.zeta, p.x0, p.xdot0
    sig = z * wn
    r = p.excitation / wn
    amp, phi = harmonic_amplitude_phase(s, p.force, p.excitation)
    # the seed's eq. 3 forcing is F0 cos(omega t): x_p = X cos(omega t - phi), x_p(0) = X cos phi,
    # x_p'(0) = X omega sin phi; the transient starts from what is left of x0, xdot0
    xh0, vh0 = x0 - amp * math.cos(phi), v0 - amp * p.excitation * math.sin(phi)
    phi0 = math.atan(z / math.sqrt(1 - z * z))
    notes = (
        ("1.1", "X0 = [x0 + (x0/wn)^2]^(1/2)", "X0 = sqrt(x0^2 + (xdot0/wn)^2)",
         math.sqrt(x0 + (x0 / wn) ** 2), math.hypot(x0, v0 / wn), "m",
         "printed form adds m and m^2 (lost square and dot): 0.5 m for x0 = 0.25 m"),
        ("1.2", "phi = atan(x0 wn / x0)", "tan(phi) = -xdot0 / (wn x0) for x = X0 cos(wn t + phi)",
         math.atan(wn), math.atan2(-v0, wn * x0) + 0.0, "rad",
         "printed form is atan(wn), not dimensionless; the phase is 0 for a release from rest"),
        ("2.1", "X0 = [x0^2 wn^2 + xdot0^2 + 2 zeta x0 xdot0]^(1/2) / wd",
         "X0 = sqrt(x0^2 wn^2 + xdot0^2 + 2 zeta wn x0 xdot0) / wd = sqrt(x0^2 + ((xdot0 + zeta wn x0) / wd)^2)",
         math.sqrt(x0**2 * wn**2 + v0**2 + 2 * z * x0 * v0) / wd, math.hypot(x0, (v0 + sig * x0) / wd), "m",
         "the cross term lacks omega_n (no effect for xdot0 = 0)"),
        ("2.2", "phi = atan(x0 wd / (x0 + zeta wn x0))",
         "tan(phi) = x0 wd / (xdot0 + zeta wn x0) for x = X0 exp(-zeta wn t) sin(wd t + phi)",
         math.atan(x0 * wd / (x0 + sig * x0)), math.atan2(x0 * wd, v0 + sig * x0), "rad",
         "the first denominator term should be xdot0 (lost dot); the printed form is not dimensionless"),
        ("3.1-3.2", "transient X0, phi0 from x0, xdot0; tan(phi0) = x0 wn / (xdot0 + zeta wn x0)",
         "transient from x0' = x0 - x_p(0), xdot0' = xdot0 - xdot_p(0); tan(phi0) = (xdot0' + zeta wn x0') / (wd x0')",
         math.atan2(x0 * wn, v0 + sig * x0), math.atan2(vh0 + sig * xh0, wd * xh0), "rad",
         "printed phase is inverted and uses wn for wd; the particular solution's initial values are left out"),
        ("3.3", "X = d_st / sqrt((1 - r^2)^2 + (2 zeta r)^2)", "same",
         p.force / p.stiffness / math.sqrt((1 - r * r) ** 2 + (2 * z * r) ** 2), amp, "m", "correct"),
        ("3.4", "phi = 2 zeta r / (1 - r^2)", "phi = atan2(2 zeta r, 1 - r^2)",
         2 * z * r / (1 - r * r), phi, "rad", "the printed value is tan(phi), not phi"),
        ("4, 4.1",
         "x = d_st [1 - exp(-zeta wn t) cos(wd t - phi0) / sqrt(1 - zeta^2)], tan(phi0) = zeta / sqrt(1 - zeta^2)",
         "same, for x0 = xdot0 = 0 (add the free response for other initial conditions)", phi0, phi0, "rad",
         "correct for zero initial conditions; the text says E1-E2 (x0 = 0.25 m) still apply, which eq. 4 ignores"),
        ("Table 1, m_eq", "m_eq = M + (33/140) m",
         "axial rod: M + m/3 (Rayleigh); exactly k / omega_1^2 with beta tan(beta) = m / M",
         p.equivalent_mass_seed, equivalent_mass_continuum(p.cable_mass, p.load_mass), "kg",
         "33/140 is the coefficient of a cantilever beam in bending, not of a cable in tension"),
    )
    keys = ("eq", "printed", "correct", "seed_value", "correct_value", "unit", "comment")
    return [dict(zip(keys, n, strict=True)) for n in notes]


# ============================================================================ continuum and discrete sling models


def rod_tip_mass_roots(mass_ratio: float, n: int = 1) -> np.ndarray:
    """The first n roots beta_j of ``beta tan(beta) = mass_ratio`` (fixed-free rod with a tip mass).

    mass_ratio = m / M (rod mass over tip mass) [-]; the j-th root lies in ((j-1) pi, (j-1/2) pi).
    """
    f = lambda b: b * math.tan(b) - mass_ratio  # noqa: E731
    return np.array([brentq(f, j * math.pi + 1e-12, (j + 0.5) * math.pi - 1e-12, xtol=1e-15) for j in range(n)])


def rod_tip_mass_omega(EA: float, length: float, rod_mass: float, tip_mass: float, n: int = 1) -> np.ndarray:
    """Axial natural frequencies [rad/s] of a fixed-free elastic rod (EA [N], length [m], mass [kg]) with a
    tip mass [kg]: ``omega_j = beta_j sqrt(EA / (m L))``, ``beta tan(beta) = m / M``."""
    return rod_tip_mass_roots(rod_mass / tip_mass, n) * math.sqrt(EA / (rod_mass * length))


def equivalent_mass_continuum(rod_mass: float, tip_mass: float) -> float:
    """m_eq = k / omega_1^2 = m / beta_1^2 [kg]: the mass that, on k = EA/L, gives the rod's first frequency."""
    return rod_mass / rod_tip_mass_roots(rod_mass / tip_mass)[0] ** 2


def equivalent_mass_rayleigh(rod_mass: float, tip_mass: float) -> float:
    """Rayleigh's estimate with a linear (static) stretch shape: M + m/3 [kg]."""
    return tip_mass + rod_mass / 3.0


def chain_axial_omega(EA: float, length: float, rod_mass: float, tip_mass: float, segments: int) -> np.ndarray:
    """Axial frequencies [rad/s] of the ``chain`` sling's lumped model, ascending.

    N springs ``k_s = N EA / L`` in series from the hook; each link (mass m / N) rides rigidly below its
    spring and the load below the last one (slung_mj.model.sling.chain: the link's slide joint is at its top), so the
    mass matrix is ``diag(m/N, ..., m/N + M)``.  Lumping the whole link below its spring gives the tip
    m/N instead of the consistent m/(2N), so the chain converges to the rod at first order in 1/N.
    """
    n = segments
    ks, ms = n * EA / length, rod_mass / n
    k = np.zeros((n, n))
    for j in range(n):
        k[j, j] += ks
        if j:
            k[j - 1, j - 1] += ks
            k[j - 1, j] -= ks
            k[j, j - 1] -= ks
    m = np.diag(np.full(n, ms))
    m[-1, -1] += tip_mass
    return np.sqrt(eigh(k, m, eigvals_only=True))


def hanging_chain_omega(length: float, mu: float, tip_mass: float, g: float = G, n: int = 3) -> np.ndarray:
    """Transverse frequencies [rad/s] of an inextensible hanging chain (mu [kg/m], length [m]) with a tip mass.

    Tension T = mu g z with z = L - s + M/mu (s down from the hook).  ``mu y_tt = (T y_s)_s`` gives
    ``z Y'' + Y' + (omega^2/g) Y = 0``, so ``Y = A J0(u) + B Y0(u)``, ``u = 2 omega sqrt(z/g)``.
    Hook (z_t = L + M/mu): Y = 0.  Tip mass (z_b = M/mu): ``-M omega^2 Y = M g Y_z``, i.e.
    ``A J2(u_b) + B Y2(u_b) = 0``.  Frequency equation: ``J0(u_t) Y2(u_b) - Y0(u_t) J2(u_b) = 0``.
    """
    zb, zt = tip_mass / mu, length + tip_mass / mu

    def f(w):
        ub, ut = 2 * w * np.sqrt(zb / g), 2 * w * np.sqrt(zt / g)
        return jv(0, ut) * yv(2, ub) - yv(0, ut) * jv(2, ub)

    roots: list[float] = []
    dw = 0.002 * math.sqrt(g / length)  # resolves the pendulum root; string modes are spaced much wider
    lo = 1e-3
    while len(roots) < n:
        w = lo + dw * np.arange(20001)
        fw = f(w)
        for i in np.where(np.sign(fw[:-1]) * np.sign(fw[1:]) < 0)[0]:
            roots.append(brentq(f, w[i], w[i + 1], xtol=1e-13))
        lo = w[-1]
    return np.array(roots[:n])


def taut_string_omega(length: float, mu: float, tip_mass: float, g: float = G, n: int = 3) -> np.ndarray:
    """Taut string with a tip mass under a uniform tension T = g (M + m/2) (the mean tension) [rad/s].

    ``y = sin(kappa s)``, tip ``M omega^2 y = T y_s`` gives ``beta tan(beta) = m / M`` with beta = kappa L
    -- the same equation as the axial rod: the first root is the pendulum mode, the others string modes.
    """
    m = mu * length
    tension = g * (tip_mass + m / 2)
    return rod_tip_mass_roots(m / tip_mass, n) / length * math.sqrt(tension / mu)


def compound_pendulum_omega(length: float, rod_mass: float, tip_mass: float, g: float = G) -> float:
    """Rigid uniform rod (mass m) with a tip mass M swinging about the hook [rad/s]:
    ``omega^2 = g (M + m/2) / (L (M + m/3))``."""
    return math.sqrt(g * (tip_mass + rod_mass / 2) / (length * (tip_mass + rod_mass / 3)))


def capsule_inertia(mass: float, length: float, radius: float) -> float:
    """Moment of inertia [kg m^2] of a solid capsule (cylinder of ``length`` plus two hemispherical caps of
    ``radius``, uniform density) about a transverse axis through its centre: cylinder
    ``m_c (l^2/12 + r^2/4)`` plus each cap ``(83/320) m_h r^2 + m_h (l/2 + 3r/8)^2``."""
    vol_c, vol_h = math.pi * radius**2 * length, 4.0 / 3.0 * math.pi * radius**3
    m_c = mass * vol_c / (vol_c + vol_h)
    m_h = mass - m_c  # both caps
    return m_c * (length**2 / 12 + radius**2 / 4) + m_h * (83 / 320 * radius**2 + (length / 2 + 3 * radius / 8) ** 2)


def chain_planar_modes(length: float, mu: float, tip_mass: float, segments: int, *, radius: float = 0.0,
                       EA: float | None = None, g: float = G) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Small planar swings of N rigid uniform links (the ``chain`` sling's geometry) with a point tip mass.

    Coordinates: absolute link angles theta_j.  Link j pivots at the bottom of link j-1; its mass
    m_s = mu L / N sits at c_j = q_j + l/2 below the pivot and the next pivot at l_j = q_j + l, where q_j
    is the static stretch of its spring (``g (M + m_s (N - j)) / k_s`` with ``k_s = N EA / L``; 0 when
    EA is None).  Link inertia about its centre: a solid capsule of radius r (cylinder of length l with
    hemispherical caps, mass in proportion to volume), plus the build's armature, 1e-3 of m_s l^2 / 3
    (on the relative joint angle in MuJoCo; here on the absolute angle: a 1e-3 effect on a small term).
    The load turns on a frictionless ball joint at its centre, so its own rotational inertia stays out.
    Returns (omega [rad/s] ascending, mode shapes [theta per column], mass matrix).
    """
    n = segments
    ls = length / n
    ms = mu * ls
    if EA is None:
        q = np.zeros(n)
    else:
        ks = n * EA / length
        q = g * (tip_mass + ms * (n - np.arange(n))) / ks
    lj, cj = ls + q, q + ls / 2
    inertia = capsule_inertia(ms, ls, radius) + 1e-3 * ms * ls**2 / 3
    mm = np.diag(np.full(n, inertia))
    for i in range(n):  # link i's centre: x = sum_{j<i} l_j theta_j + c_i theta_i
        jac = np.zeros(n)
        jac[:i] = lj[:i]
        jac[i] = cj[i]
        mm += ms * np.outer(jac, jac)
    mm += tip_mass * np.outer(lj, lj)  # the load at the bottom of the last link
    kk = np.diag(g * (lj * (tip_mass + ms * (n - 1 - np.arange(n))) + ms * cj))
    w2, vecs = eigh(kk, mm)
    return np.sqrt(w2), vecs, mm


# ============================================================================ the four response cases


CASES = ("undamped_free", "damped_free", "damped_harmonic", "damped_step")


@dataclass(frozen=True)
class Case:
    """One response case as the seed states it (before taut-regime scaling): zeta [-], x0 [m], v0 [m/s],
    force kind ('none', 'harmonic' = F0 sin(omega t), 'step'), F0 [N], omega [rad/s], duration [s]."""

    name: str
    zeta: float
    x0: float
    v0: float
    force: str
    f0: float
    omega: float
    duration: float


def seed_cases(p: SeedParameters = SEED) -> list[Case]:
    """The four responses: free ones from the seed's x0 = 0.25 m (E1, E2); the forced ones from rest at the
    static equilibrium (eq. 4 is the zero-initial-condition step response; Fig. 6 shows the harmonic
    steady state), F0 = 2000 N, omega = 70 rad/s."""
    return [
        Case("undamped_free", 0.0, p.x0, p.xdot0, "none", 0.0, 0.0, 0.30),
        Case("damped_free", p.damping_ratio, p.x0, p.xdot0, "none", 0.0, 0.0, 0.15),
        Case("damped_harmonic", p.damping_ratio, 0.0, 0.0, "harmonic", p.force, p.excitation, 0.45),
        Case("damped_step", p.damping_ratio, 0.0, 0.0, "step", p.force, 0.0, 0.15),
    ]


def case_response(t, s: SDOF, case: Case, scale: float = 1.0):
    """Analytic (x, x') of ``case`` on ``s`` with initial conditions and force multiplied by ``scale``."""
    x0, v0, f0 = scale * case.x0, scale * case.v0, scale * case.f0
    if case.force == "harmonic":
        return harmonic_response(t, s, f0, case.omega, x0, v0)
    if case.force == "step":
        return step_response(t, s, f0, x0, v0)
    return free_response(t, s, x0, v0)


def case_force(case: Case, scale: float = 1.0) -> Callable[[float], float] | None:
    """The case's downward force on the load F(t) [N], scaled."""
    f0 = scale * case.f0
    if case.force == "harmonic":
        return lambda t: f0 * math.sin(case.omega * t)
    if case.force == "step":
        return lambda t: f0
    return None


def slack_check(p: SeedParameters, case: Case, s: SDOF, load_mass: float, g: float = G) -> dict:
    """Tension at the load in the linear solution, ``T = M g + k x + c x'`` [N] (massless sling), over the
    case's duration: its minimum, whether it goes negative (a rope would go slack), and the scale on
    (x0, x0', F0) that keeps ``T >= M g / 2``."""
    t = np.linspace(0.0, case.duration, 20001)
    x, v = case_response(t, s, case)
    dT = s.stiffness * x + s.damping * v
    weight = load_mass * g
    worst = float(-dT.min())
    scale = 1.0 if worst <= 0.5 * weight else 0.5 * weight / worst
    return {"min_tension_linear": weight + float(dT.min()), "weight": weight, "goes_slack": bool(weight + dT.min() < 0),
            "slack_limit_x0": weight / s.stiffness, "scale": scale}


def analytic_model(distributed_mass: bool, zeta: float, p: SeedParameters = SEED,
                   segments: int | None = None) -> SDOF:
    """The single-DOF reference for a sling model.

    A massless sling (the elastic tendon): m_eq = M, zeta = D (HALAS d = 2 D sqrt(c M)).
    Distributed mass (the chain): m_eq = k / omega_1^2 from beta tan(beta) = m/M; the chain's link dampers
    ``N d`` with ``d = 2 D sqrt(c (M + m))`` are stiffness-proportional (C = (d/c) K), so mode 1 has
    ``zeta_1 = D sqrt((M + m) / m_eq)``.  With ``segments``, the chain's own N-link first mode
    (:func:`chain_axial_omega`) instead of the continuum: the discretisation's share of the error.
    """
    k = p.stiffness
    if not distributed_mass:
        return SDOF(p.load_mass, k, zeta)
    if segments is None:
        meq = equivalent_mass_continuum(p.cable_mass, p.load_mass)
    else:
        meq = k / chain_axial_omega(p.axial_stiffness, p.length, p.cable_mass, p.load_mass, segments)[0] ** 2
    return SDOF(meq, k, zeta * math.sqrt((p.load_mass + p.cable_mass) / meq))


# ============================================================================ materials


#: Typical sling ropes (not one product; order-of-magnitude values from catalogue tables).
#: Steel: 6x36 WS IWRC, grade 1770 -- mass ~0.0041 d^2 kg/m (d in mm) and minimum breaking force
#: ~0.66 d^2 kN as in EN 12385-4 tables and manufacturers' catalogues (e.g. Bridon-Bekaert, WireCo);
#: metallic area ~0.58 of pi d^2 / 4 and rope modulus ~100 GPa on that area (K. Feyrer, Wire Ropes,
#: 2nd ed., Springer 2015; Wire Rope Technical Board, Wire Rope Users Manual).
#: HMPE: 12-strand Dyneema (SK75/SK78) rope -- mass, breaking load and ~1 % strain at a quarter of the
#: breaking load as in manufacturers' data sheets (e.g. Samson AmSteel-Blue, Lankhorst/Marlow); the
#: 16 mm set is this repository's default longline (slung_mj.config).  Typical values only.
MATERIALS = (
    {"name": "steel 6x36 IWRC 16 mm", "material": "steel wire rope", "diameter": 0.016, "mass_per_length": 1.05,
     "EA": 100e9 * 0.58 * math.pi / 4 * 0.016**2, "breaking_force": 169e3},
    {"name": "steel 6x36 IWRC 38 mm", "material": "steel wire rope", "diameter": 0.038, "mass_per_length": 5.92,
     "EA": 100e9 * 0.58 * math.pi / 4 * 0.038**2, "breaking_force": 953e3},
    {"name": "HMPE 12-strand 16 mm", "material": "HMPE fibre rope", "diameter": 0.016, "mass_per_length": 0.17,
     "EA": 6.5e6, "breaking_force": 245e3},
    {"name": "HMPE 12-strand 24 mm", "material": "HMPE fibre rope", "diameter": 0.024, "mass_per_length": 0.37,
     "EA": 14e6, "breaking_force": 520e3},
    {"name": "seed: solid steel bar 38 mm", "material": "seed Table 1 (E = 210 GPa on the full circle)",
     "diameter": 0.038, "mass_per_length": 8.0, "EA": SEED.axial_stiffness, "breaking_force": float("nan")},
)


def materials_table(length: float = SEED.length, load_mass: float = SEED.load_mass, zeta: float = SEED.damping_ratio,
                    g: float = G) -> list[dict]:
    """Bounce and swing of each material in :data:`MATERIALS` for the seed's sling length and load.

    Columns (SI): k = EA/L, static stretch M g / k (also the largest free amplitude before the rope goes
    slack), strain, safety factor (breaking force / M g), omega_n massless sqrt(k/M), omega_n continuum
    (beta tan beta), m_eq, bounce frequency [Hz], omega_d at zeta, pendulum and first string mode of the
    hanging chain with the load, and the force amplitude ratio of the seed's 70 rad/s excitation.
    """
    rows = []
    for mat in MATERIALS:
        k = mat["EA"] / length
        m = mat["mass_per_length"] * length
        wn0 = math.sqrt(k / load_mass)
        wn = rod_tip_mass_omega(mat["EA"], length, m, load_mass)[0]
        tr = hanging_chain_omega(length, mat["mass_per_length"], load_mass, g, n=2)
        r = SEED.excitation / wn
        rows.append({
            **{key: mat[key] for key in ("name", "material", "diameter", "mass_per_length", "EA", "breaking_force")},
            "length": length, "sling_mass": m, "load_mass": load_mass, "k": k, "static_stretch": load_mass * g / k,
            "static_strain": load_mass * g / mat["EA"], "safety_factor": mat["breaking_force"] / (load_mass * g),
            "omega_n_massless": wn0, "omega_n_continuum": wn, "equivalent_mass": k / wn**2,
            "bounce_hz": wn / (2 * math.pi), "omega_d": wn * math.sqrt(1 - zeta**2),
            "omega_pendulum": float(tr[0]), "omega_string_1": float(tr[1]),
            "r_at_70": r, "dynamic_amplification_at_70": 1 / math.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2),
        })
    return rows


# ============================================================================ two degrees of freedom


def two_dof_heave(m_h: float, m_l: float, k: float) -> np.ndarray:
    """Heave/bounce frequencies [rad/s] of helicopter m_h and load m_l on a spring k [N/m] with the thrust
    held at the total weight: ``M = diag(m_h, m_l)``, ``K = k [[1, -1], [-1, 1]]`` -> 0 (rigid heave)
    and ``sqrt(k (1/m_h + 1/m_l))`` (bounce)."""
    w2 = eigh(k * np.array([[1.0, -1.0], [-1.0, 1.0]]), np.diag([m_h, m_l]), eigvals_only=True)
    w2[np.abs(w2) < 1e-12 * np.max(np.abs(w2))] = 0.0  # the rigid mode, exactly 0 up to rounding
    return np.sqrt(np.clip(w2, 0.0, None))
