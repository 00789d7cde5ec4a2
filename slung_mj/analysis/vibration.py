"""Axial ("bounce") and transverse vibration of the sling, after the vibration seed paper.

The seed ("Mathematical modeling and vibrational analysis of helicopter sling-load mechanism",
sec. 4, Table 1, eqs. 1-4) models the load on a steel cable as a single-degree-of-freedom
spring-mass-damper, ``m_eq x'' + c x' + k x = F(t)``, with ``k = EA / L`` and
``m_eq = M + (33/140) m``, and gives four responses: undamped free, damped free, damped under a
harmonic force and damped under a step force.  This module

1. reproduces Table 1 (:func:`table1`);
2. writes the four responses in their textbook forms (:func:`free_response`,
   :func:`harmonic_response`, :func:`step_response`; the seed's printed amplitude and phase
   formulas are checked in :func:`seed_formula_notes`) and compares them with MuJoCo runs of a
   load on the ``elastic`` (massless tendon) and ``chain`` (distributed mass) slings with the hook
   fixed, in the taut regime (a rope cannot push; the seed's x0 = 0.25 m would make it slack);
3. checks the equivalent mass against the continuum fixed-free rod with a tip mass
   (``beta tan beta = m / M``), Rayleigh's ``M + m/3`` and the chain sling as N grows;
4. compares the chain's transverse modes (pendulum and string modes) with the hanging chain with a
   tip mass (Bessel functions), the taut string with a tip mass and an N-link pendulum model;
5. tabulates two sling materials (steel wire rope, HMPE fibre rope), two sizes each;
6. checks the helicopter-heave / load-bounce two-degree-of-freedom system.

:func:`run_study` does all of it and returns a JSON-serialisable dict; with ``out_dir`` it also
writes CSV tables, ``vibration.json`` and PNG plots.

Conventions: SI units throughout.  ``x`` is the load's displacement DOWNWARD from its static
equilibrium on the sling (extra stretch) [m]; forces on the load are positive downward [N].
MuJoCo's world is z-up, so ``x = z_eq - z`` and a downward force is ``xfrc_applied[..., 2] = -F``.
"""
from __future__ import annotations

import csv
import json
import math
import sys
import time
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import mujoco
import numpy as np
from scipy.linalg import eig, eigh
from scipy.optimize import OptimizeWarning, brentq, curve_fit
from scipy.special import jv, yv

from ..config import Load, Physics, Sling, load_airframe, make_config
from ..sim import Simulator

G = 9.80665  #: standard gravity [m/s^2] (the configuration's default)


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
    return [dict(zip(keys, n)) for n in notes]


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
    spring and the load below the last one (slung_mj.build: the link's slide joint is at its top), so the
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


# ============================================================================ MuJoCo rigs and measurement


_AIRFRAMES: dict = {}


def _airframe(name: str):
    if name not in _AIRFRAMES:
        _AIRFRAMES[name] = load_airframe(name)
    return _AIRFRAMES[name]


def make_rig(kind: str, *, EA: float, length: float, mu: float, load_mass: float, damping_ratio: float,
             segments: int = 16, timestep: float = 5e-5, bend_damping_ratio: float = 0.1, diameter: float = 0.038,
             mount: str = "fixed", airframe: str = "bo105") -> Simulator:
    """A hook rig: the helicopter welded to the world (``mount="fixed"``) or on three slides
    (``"translating"``), no aerodynamics, a point load on an ``elastic`` or ``chain`` sling, no load drag
    (``load.drag_area = 0``, so the force callback writes nothing into the load's ``xfrc_applied``; the
    swivel torque is for box loads only), hung in static equilibrium 40 m above the ground.

    EA [N], length [m], mu [kg/m] (chain only), load_mass [kg], damping_ratio D (HALAS eq. 18),
    timestep [s] (the chain's own step is chosen by slung_mj.build.chain_timestep, at most this).
    """
    cfg = make_config(
        _airframe(airframe),
        sling=Sling(kind=kind, length=length, mass_per_length=mu, axial_stiffness=EA, damping_ratio=damping_ratio,
                    segments=segments, bend_damping_ratio=bend_damping_ratio, diameter=diameter),
        load=Load(kind="point", mass=load_mass, drag_area=0.0),
        physics=Physics(timestep=timestep))
    sim = Simulator(cfg, mount=mount, aero=False, altitude=40.0)
    sim.set_state(position=(0.0, 0.0, -40.0))
    return sim


def _load_z_adr(sim: Simulator) -> tuple[int, int]:
    """(qpos, dof) address of the point load's vertical slide on a tendon sling."""
    m = sim.model
    jnt = m.body_jntadr[sim.load_bid] + 2
    return int(m.jnt_qposadr[jnt]), int(m.jnt_dofadr[jnt])


def displace_load(sim: Simulator, x0: float, v0: float = 0.0, shape: Callable[[np.ndarray], np.ndarray] | None = None):
    """Move the load x0 [m] down (and give it v0 [m/s] down) from the static equilibrium.

    Tendon slings: the load's vertical slide.  Chain: each link's stretch, so that the link bottoms
    move as ``x0 shape(xi) / shape(1)`` with xi = (j + 1)/N (default shape: the rod's first axial mode
    sin(beta_1 xi), beta tan beta = m/M), and velocities in proportion.
    """
    m, d = sim.model, sim.data
    if sim.sling_kind == "chain":
        cfg = sim.config
        n = cfg.sling.segments
        if shape is None:
            beta = rod_tip_mass_roots(cfg.sling.mass / cfg.load.mass)[0]
            shape = lambda xi: np.sin(beta * xi)  # noqa: E731
        xi = np.arange(1, n + 1) / n
        u = shape(xi) / shape(np.array([1.0]))[0]
        du = np.diff(np.concatenate([[0.0], u]))
        for i in range(n):
            j = m.joint(f"sling_{i}_stretch")
            d.qpos[j.qposadr[0]] += x0 * du[i]
            d.qvel[j.dofadr[0]] += v0 * du[i]
    else:
        qa, va = _load_z_adr(sim)
        d.qpos[qa] -= x0
        d.qvel[va] -= v0
    sim.forward()


def simulate_load(sim: Simulator, duration: float, force: Callable[[float], float] | None = None, *,
                  z_eq: float | None = None) -> dict:
    """Step ``sim`` for ``duration`` [s]; before each step apply the downward force ``force(t)`` [N] on the
    load through ``data.xfrc_applied`` (t from the start of this call).

    Returns arrays ``t`` [s], ``x`` (down from ``z_eq``, default: the load's height now) [m] and
    ``tension`` [N] (tendon tension; chain: the smallest link tension) at t = 0 and after each step.
    """
    m, d = sim.model, sim.data
    lb = sim.load_bid
    z0 = float(d.xpos[lb][2]) if z_eq is None else z_eq
    n = int(round(duration / sim.timestep))
    t = np.empty(n + 1)
    x = np.empty(n + 1)
    ten = np.empty(n + 1)
    chain = sim.sling_kind == "chain"
    t_start = d.time
    if force is not None:
        d.xfrc_applied[lb, 2] = -force(0.0)
        sim.forward()

    def tension():
        return float(np.min(sim.segment_tensions())) if chain else float(sim.tension)

    t[0], x[0], ten[0] = 0.0, z0 - d.xpos[lb][2], tension()
    for k in range(n):
        if force is not None:
            d.xfrc_applied[lb, 2] = -force(d.time - t_start)
        mujoco.mj_step(m, d)
        t[k + 1], x[k + 1], ten[k + 1] = d.time - t_start, z0 - d.xpos[lb][2], tension()
    d.xfrc_applied[lb, :] = 0.0
    return {"t": t, "x": x, "tension": ten}


def _crossing_frequency(t: np.ndarray, y: np.ndarray, subtract_mean: bool = True) -> float:
    """Frequency [rad/s] from the mean spacing of zero crossings (both directions) of y (minus its mean)."""
    y = y - np.mean(y) if subtract_mean else y
    idx = np.where(np.sign(y[:-1]) * np.sign(y[1:]) < 0)[0]
    if len(idx) < 2:
        raise ValueError("fewer than two zero crossings: no oscillation to measure")
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return math.pi / float(np.mean(np.diff(tc)))


def fit_damped_oscillation(t: np.ndarray, y: np.ndarray, *, with_offset: bool = True) -> dict:
    """Least-squares fit of ``y = exp(-sigma t) (a cos wd t + b sin wd t) + c`` (scipy curve_fit).

    The start value of wd comes from the data's zero crossings.  Returns omega_d, sigma [1/s],
    omega_n = sqrt(wd^2 + sigma^2) [rad/s], zeta = sigma / omega_n, and the rms residual relative to
    max |y|.
    """
    wd0 = _crossing_frequency(t, y, subtract_mean=with_offset)
    scale = float(np.max(np.abs(y))) or 1.0
    yy = y / scale

    def model(tt, a, b, sig, wd, c):
        return np.exp(-sig * tt) * (a * np.cos(wd * tt) + b * np.sin(wd * tt)) + (c if with_offset else 0.0)

    with warnings.catch_warnings():  # the parameter covariance is not used
        warnings.simplefilter("ignore", OptimizeWarning)
        p, _ = curve_fit(model, t, yy, p0=(yy[0], 0.0, 0.0, wd0, 0.0), maxfev=20000)
    a, b, sig, wd, c = p
    res = float(np.sqrt(np.mean((model(t, *p) - yy) ** 2)))
    wn = math.hypot(wd, sig)
    return {"omega_d": float(abs(wd)), "sigma": float(sig), "omega_n": wn, "zeta": float(sig / wn),
            "rms_residual": res}


def measure_bounce_omega(kind: str, *, EA: float, length: float, mu: float, load_mass: float, segments: int = 16,
                         periods: float = 4.0, amplitude: float | None = None) -> dict:
    """Undamped free bounce of a point load (D = 0) on a fixed hook: the measured omega_n [rad/s].

    The load starts ``amplitude`` [m] below equilibrium (default: a quarter of the slack limit
    ``M g / k``, so the sling stays taut), the chain in the rod's first mode shape; the frequency is a
    fit over ``periods`` periods of the expected frequency.  Returns omega, the fit residual, the
    smallest tension [N] and the run's step [s] and wall time [s].
    """
    k = EA / length
    amp = 0.25 * load_mass * G / k if amplitude is None else amplitude
    guess = rod_tip_mass_omega(EA, length, mu * length, load_mass)[0] if kind == "chain" else math.sqrt(k / load_mass)
    t0 = time.perf_counter()
    with make_rig(kind, EA=EA, length=length, mu=mu, load_mass=load_mass, damping_ratio=0.0,
                  segments=segments) as sim:
        z_eq = float(sim.data.xpos[sim.load_bid][2])
        displace_load(sim, amp)
        run = simulate_load(sim, periods * 2 * math.pi / guess, z_eq=z_eq)
        dt = sim.timestep
    fit = fit_damped_oscillation(run["t"], run["x"])
    return {"omega": fit["omega_n"], "fit_rms_residual": fit["rms_residual"],
            "min_tension": float(run["tension"].min()),
            "timestep": dt, "wall_s": time.perf_counter() - t0}


# ============================================================================ the four responses, simulated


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


def simulate_case(kind: str, case: Case, scale: float, p: SeedParameters = SEED, segments: int = 32,
                  timestep: float | None = None) -> dict:
    """MuJoCo run of ``case`` (x0, x0', F0 times ``scale``) on the ``kind`` sling with the seed's cable.

    Default step: 1e-5 s for the tendon; for the chain 5e-5 s, which build.chain_timestep divides further
    (2.5e-5 s for N = 32).  MuJoCo's semi-implicit Euler started from x'(0) puts an O(omega dt / 2) phase
    offset on the response (0.05 % of the amplitude for the tendon, 0.14 % for the chain here).
    """
    t0 = time.perf_counter()
    if timestep is None:
        timestep = 1e-5 if kind == "elastic" else 5e-5
    with make_rig(kind, EA=p.axial_stiffness, length=p.length, mu=p.mass_per_length, load_mass=p.load_mass,
                  damping_ratio=case.zeta, segments=segments, diameter=p.diameter, timestep=timestep) as sim:
        z_eq = float(sim.data.xpos[sim.load_bid][2])
        if case.x0 or case.v0:
            displace_load(sim, scale * case.x0, scale * case.v0)
        run = simulate_load(sim, case.duration, case_force(case, scale), z_eq=z_eq)
        run["timestep"] = sim.timestep
    run["wall_s"] = time.perf_counter() - t0
    return run


def analytic_model(kind: str, zeta: float, p: SeedParameters = SEED, segments: int | None = None) -> SDOF:
    """The single-DOF reference for a sling model.

    ``elastic``: massless sling, m_eq = M, zeta = D (HALAS d = 2 D sqrt(c M)).
    ``chain``: distributed mass, m_eq = k / omega_1^2 from beta tan(beta) = m/M; the chain's link dampers
    ``N d`` with ``d = 2 D sqrt(c (M + m))`` are stiffness-proportional (C = (d/c) K), so mode 1 has
    ``zeta_1 = D sqrt((M + m) / m_eq)``.  With ``segments``, the chain's own N-link first mode
    (:func:`chain_axial_omega`) instead of the continuum: the discretisation's share of the error.
    """
    k = p.stiffness
    if kind == "elastic":
        return SDOF(p.load_mass, k, zeta)
    if segments is None:
        meq = equivalent_mass_continuum(p.cable_mass, p.load_mass)
    else:
        meq = k / chain_axial_omega(p.axial_stiffness, p.length, p.cable_mass, p.load_mass, segments)[0] ** 2
    return SDOF(meq, k, zeta * math.sqrt((p.load_mass + p.cable_mass) / meq))


# ============================================================================ transverse modes of the chain


def chain_transverse_linearized(n: int, *, EA: float, length: float, mu: float, load_mass: float,
                                diameter: float = 0.038, n_modes: int = 3) -> dict:
    """The chain rig's planar (x-z) swing frequencies from MuJoCo's own linearisation.

    ``mujoco.mjd_transitionFD`` of the undamped rig at its vertical equilibrium gives the one-step
    transition matrix; the sub-block of the links' y-rotations (positions and velocities) is the x-z
    swing, which decouples from the y-z swing, the axial stretch and the link spin at the vertical
    equilibrium (the largest coupling entry is reported).  Frequencies: |Im log(lambda)| / dt.
    """
    with make_rig("chain", EA=EA, length=length, mu=mu, load_mass=load_mass, damping_ratio=0.0, segments=n,
                  bend_damping_ratio=0.0, diameter=diameter, timestep=2e-3) as sim:
        m, d = sim.model, sim.data
        nx = 2 * m.nv + m.na
        a = np.zeros((nx, nx))
        mujoco.mjd_transitionFD(m, d, 1e-6, True, a, None, None, None)
        dt = sim.timestep
        # the links' and the load's rotations about y (the load's ball joint is at its centre: its absolute
        # rotation is a free, zero-frequency mode, but its relative angle couples to the links' swing)
        idx = [int(m.joint(f"sling_{i}_bend").dofadr[0]) + 1 for i in range(n)]
        idx.append(int(m.joint("load_swing").dofadr[0]) + 1)
    sel = idx + [m.nv + i for i in idx]
    rest = [i for i in range(nx) if i not in sel]
    sub = a[np.ix_(sel, sel)]
    coupling = float(np.abs(a[np.ix_(sel, rest)]).max() + np.abs(a[np.ix_(rest, sel)]).max())
    lam = eig(sub, right=False)
    w = np.sort(np.abs(np.log(lam.astype(complex)).imag) / dt)
    w = w[w > 1e-2][::2]  # drop the load's free rotation; one of each conjugate pair
    return {"omega": w[:n_modes].tolist(), "timestep": dt, "max_coupling": coupling}


def chain_transverse_measured(n: int, mode: int, *, EA: float, length: float, mu: float, load_mass: float,
                              diameter: float = 0.038, periods: float = 2.0, amplitude: float = 0.02) -> dict:
    """A time-domain swing of the chain rig started in mode ``mode`` (0 = pendulum) of the N-link model
    (:func:`chain_planar_modes`), the load ``amplitude`` [m] aside (scaled to the largest link angle for
    string modes); the frequency [rad/s] is fitted to the modal coordinate ``phi^T M theta(t)``, with
    theta the links' absolute angles read from MuJoCo's link orientations."""
    w_an, vecs, mm = chain_planar_modes(length, mu, load_mass, n, radius=diameter / 2, EA=EA)
    phi = vecs[:, mode]
    theta0 = amplitude / length * phi / np.max(np.abs(phi))
    t_start = time.perf_counter()
    with make_rig("chain", EA=EA, length=length, mu=mu, load_mass=load_mass, damping_ratio=0.0, segments=n,
                  bend_damping_ratio=0.0, diameter=diameter, timestep=2e-3) as sim:
        m, d = sim.model, sim.data
        prev = 0.0
        for i in range(n):
            adr = m.joint(f"sling_{i}_bend").qposadr[0]
            rel = theta0[i] - prev  # ball joints are relative to the parent link
            # a rotation about +y turns the link's downward axis towards -x: theta (toward +x) = -rotation
            d.qpos[adr:adr + 4] = (math.cos(-rel / 2), 0.0, math.sin(-rel / 2), 0.0)
            prev = theta0[i]
        sim.forward()
        bids = [m.body(f"sling_{i}").id for i in range(n)]
        duration = periods * 2 * math.pi / w_an[mode]
        steps = int(round(duration / sim.timestep))
        every = max(1, steps // 4000)
        ts, eta = [], []
        for k in range(steps + 1):
            if k % every == 0:
                ax = d.xmat[bids].reshape(n, 3, 3)[:, :, 2]  # link z axes (the link points along -z)
                theta = np.arctan2(-ax[:, 0], ax[:, 2])
                ts.append(d.time)
                eta.append(phi @ mm @ theta)
            mujoco.mj_step(m, d)
        dt = sim.timestep
    fit = fit_damped_oscillation(np.array(ts) - ts[0], np.array(eta))
    return {"omega": fit["omega_n"], "analytic_n_link": float(w_an[mode]), "fit_rms_residual": fit["rms_residual"],
            "timestep": dt, "wall_s": time.perf_counter() - t_start}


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


def simulate_two_dof(airframe: str, *, EA: float, length: float, load_mass: float, damping_ratio: float = 0.0,
                     periods: float = 6.0, timestep: float = 1e-5, g: float = G) -> dict:
    """Helicopter on three slides (attitude held), thrust = total weight (``applied_wrench`` Z = -(m_H + m_L) g,
    FRD: negative Z is up), load on the elastic sling displaced a quarter of its slack limit down.

    Returns the fitted bounce omega_n [rad/s] and zeta of the hook-to-load stretch, the analytic
    values (zeta_2dof = D sqrt(1 + m_L / m_H) since the HALAS damper d = 2 D sqrt(c m_L) acts on the
    reduced mass), and the largest drift of the system's centre of mass [m] (the rigid mode at 0).
    """
    k = EA / length
    m_h = _airframe(airframe).mass
    w_an = two_dof_heave(m_h, load_mass, k)
    t0 = time.perf_counter()
    with make_rig("elastic", EA=EA, length=length, mu=0.0, load_mass=load_mass, damping_ratio=damping_ratio,
                  mount="translating", airframe=airframe, timestep=timestep) as sim:
        sim.applied_wrench = (0.0, 0.0, -(m_h + load_mass) * g, 0.0, 0.0, 0.0)
        m, d = sim.model, sim.data
        displace_load(sim, 0.25 * load_mass * g / k)
        n = int(round(periods * 2 * math.pi / w_an[1] / sim.timestep))
        t, rel, cg = np.empty(n + 1), np.empty(n + 1), np.empty(n + 1)
        for i in range(n + 1):
            zh, zk, zl = d.xpos[sim.hid][2], d.site_xpos[sim.hook_sid][2], d.xpos[sim.load_bid][2]
            t[i], rel[i], cg[i] = d.time, zk - zl, (m_h * zh + load_mass * zl) / (m_h + load_mass)
            if i < n:
                mujoco.mj_step(m, d)
    fit = fit_damped_oscillation(t - t[0], rel - (length + load_mass * g / k), with_offset=False)
    return {"airframe": airframe, "m_h": m_h, "m_l": load_mass, "k": k, "damping_ratio_D": damping_ratio,
            "omega_rigid_analytic": float(w_an[0]), "omega_bounce_analytic": float(w_an[1]),
            "omega_bounce_sim": fit["omega_n"], "rel_error": fit["omega_n"] / w_an[1] - 1.0,
            "zeta_analytic": damping_ratio * math.sqrt(1 + load_mass / m_h), "zeta_sim": fit["zeta"],
            "cg_drift": float(np.max(np.abs(cg - cg[0]))), "stretch_amplitude": 0.25 * load_mass * g / k,
            "t": t - t[0], "stretch": rel - (length + load_mass * g / k), "wall_s": time.perf_counter() - t0}


# ============================================================================ the study


def _summary(out: dict, n: int) -> str:
    """One line for a terminal."""
    wn, me, eqm = out["omega_n"], out["max_errors"], out["equivalent_mass"]["rows"][0]
    return (f"omega_n: Table 1 {wn['table1_seed_m_eq']:.2f} rad/s; tendon {wn['elastic_analytic_sqrt_k_over_M']:.2f} "
            f"(sim {wn['elastic_sim']:.2f}); chain rod {wn['chain_analytic_continuum']:.2f} "
            f"(sim N={n} {wn[f'chain_sim_N{n}']:.2f}). max error tendon {100 * max(me['elastic'].values()):.2f} %, "
            f"chain {100 * max(me['chain'].values()):.2f} %. m_eq: rod {eqm['m_eq_continuum']:.1f} kg, "
            f"Rayleigh {eqm['m_eq_rayleigh']:.1f}, seed {eqm['m_eq_seed_33_140']:.1f}. Seed x0 = "
            f"{out['slack']['seed_x0']} m is {out['slack']['seed_x0_over_static_stretch']:.0f}x the static stretch: "
            "the rope goes slack (simulated in the taut regime).")


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    return obj


def _write_csv(path: Path, rows: list[dict]) -> None:
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in keys})


def _study_responses(p: SeedParameters, n: int, log) -> tuple[dict, dict]:
    """Stage 2: the slack check and the four responses on both slings; returns (sections, plot data)."""
    k, M = p.stiffness, p.load_mass
    seed_model = SDOF(p.equivalent_mass_seed, k, p.damping_ratio)
    cases = seed_cases(p)
    refs = {kind: {c.name: analytic_model(kind, c.zeta, p) for c in cases} for kind in ("elastic", "chain")}
    slack = {c.name: slack_check(p, c, refs["elastic"][c.name], M) for c in cases}
    # the harmonic case with the seed's E1 initial displacement as well (eq. 3 with x0 = 0.25 m)
    harm_e1 = Case("damped_harmonic_x0", p.damping_ratio, p.x0, p.xdot0, "harmonic", p.force, p.excitation, 0.45)
    slack["damped_harmonic_with_seed_x0"] = slack_check(p, harm_e1, refs["elastic"]["damped_harmonic"], M)
    responses: dict = {"elastic": {}, "chain": {}}
    runs: dict = {"elastic": {}, "chain": {}}
    for kind in ("elastic", "chain"):
        for c in cases:
            log(f"response {kind} {c.name}")
            ref, sc = refs[kind][c.name], slack[c.name]["scale"]
            run = simulate_case(kind, c, sc, p, segments=n)
            xa, _ = case_response(run["t"], ref, c, sc)
            xs, _ = case_response(run["t"], seed_model if c.zeta else SDOF(p.equivalent_mass_seed, k, 0.0), c, sc)
            xn = case_response(run["t"], analytic_model("chain", c.zeta, p, n), c, sc)[0] if kind == "chain" else xa
            amp = float(np.max(np.abs(xa)))
            err = float(np.max(np.abs(run["x"] - xa)))
            entry = {"scale": sc, "x0_sim": sc * c.x0, "F0_sim": sc * c.f0, "duration": c.duration,
                     "timestep": run["timestep"], "segments": n if kind == "chain" else None,
                     "analytic_m_eq": ref.mass, "analytic_zeta": ref.zeta, "analytic_omega_n": ref.omega_n,
                     "amplitude_analytic": amp, "max_error_m": err, "max_error": err / amp,
                     "max_error_vs_seed_model": float(np.max(np.abs(run["x"] - xs))) / amp,
                     "max_error_vs_n_link_model": float(np.max(np.abs(run["x"] - xn))) / amp,
                     "min_tension_sim": float(run["tension"].min()), "wall_s": run["wall_s"]}
            if c.force == "none":
                fit = fit_damped_oscillation(run["t"], run["x"], with_offset=False)
                entry.update({"omega_n_sim": fit["omega_n"], "omega_d_sim": fit["omega_d"], "zeta_sim": fit["zeta"]})
            elif c.force == "harmonic":
                amp_ss, phi = harmonic_amplitude_phase(ref, sc * c.f0, c.omega)
                tail = run["t"] > c.duration - 2 * 2 * math.pi / c.omega  # the last two forcing periods
                entry.update({"steady_amplitude_analytic": amp_ss, "steady_phase_analytic": phi,
                              "steady_amplitude_sim": 0.5 * float(np.ptp(run["x"][tail]))})
            else:
                dst = sc * c.f0 / k
                entry.update({"static_deflection_analytic": dst, "final_sim": float(run["x"][-1]),
                              "overshoot_analytic": float(xa.max()) / dst - 1,
                              "overshoot_sim": float(run["x"].max()) / dst - 1})
            responses[kind][c.name] = entry
            runs[kind][c.name] = (run, xa, xs, sc)
    # the seed's own x0 = 0.25 m on the tendon: the linear solution against the tension-only rope
    log("seed x0 on the tendon (slack)")
    seed_run = simulate_case("elastic", Case("seed_x0", 0.0, p.x0, 0.0, "none", 0.0, 0.0, 0.1), 1.0, p)
    seed_lin, _ = free_response(seed_run["t"], refs["elastic"]["undamped_free"], p.x0)
    slack_idx = np.where(seed_run["tension"] <= 0.0)[0]
    weight_stretch = M * G / k
    sections = {
        "slack": {"static_stretch_weight": weight_stretch, "seed_x0": p.x0,
                  "seed_x0_over_static_stretch": p.x0 / weight_stretch,
                  "stress_at_seed_x0": k * p.x0 / p.area, "strain_at_seed_x0": p.x0 / p.length, "cases": slack,
                  "seed_x0_simulation": {
                      "duration": 0.1,
                      "first_slack_time": float(seed_run["t"][slack_idx[0]]) if len(slack_idx) else None,
                      "slack_fraction": float(len(slack_idx) / len(seed_run["t"])),
                      "max_tension": float(seed_run["tension"].max()),
                      "highest_rise_above_equilibrium": float(-seed_run["x"].min()),
                      "max_deviation_from_linear": float(np.max(np.abs(seed_run["x"] - seed_lin)))}},
        "responses": responses,
        "max_errors": {kind: {name: e["max_error"] for name, e in responses[kind].items()} for kind in responses},
    }
    wn_n = float(chain_axial_omega(p.axial_stiffness, p.length, p.cable_mass, M, n)[0])
    sections["omega_n"] = {
        "table1_seed_m_eq": seed_model.omega_n, "elastic_analytic_sqrt_k_over_M": math.sqrt(k / M),
        "elastic_sim": responses["elastic"]["undamped_free"]["omega_n_sim"],
        "chain_analytic_continuum": refs["chain"]["undamped_free"].omega_n,
        "chain_analytic_rayleigh": math.sqrt(k / equivalent_mass_rayleigh(p.cable_mass, M)),
        f"chain_analytic_N{n}": wn_n, f"chain_sim_N{n}": responses["chain"]["undamped_free"]["omega_n_sim"]}
    sections["omega_d"] = {
        "table1_seed_m_eq": seed_model.omega_d, "elastic_analytic": refs["elastic"]["damped_free"].omega_d,
        "elastic_sim": responses["elastic"]["damped_free"]["omega_d_sim"],
        "chain_analytic_continuum": refs["chain"]["damped_free"].omega_d,
        "chain_zeta_1": refs["chain"]["damped_free"].zeta,
        f"chain_sim_N{n}": responses["chain"]["damped_free"]["omega_d_sim"]}
    sections["static_deflection"] = {
        "F0_over_k": p.force / k, "weight_over_k": weight_stretch,
        "elastic_sim_step_final": responses["elastic"]["damped_step"]["final_sim"],
        f"chain_sim_N{n}_step_final": responses["chain"]["damped_step"]["final_sim"]}
    return sections, {"runs": runs, "seed_run": seed_run, "seed_lin": seed_lin}


def _study_equivalent_mass(p: SeedParameters, log) -> tuple[dict, list[dict]]:
    """Stage 3: m_eq from the rod, Rayleigh, the seed and the chain as N grows, for m/M = 0.04, 0.25, 1."""
    log("equivalent mass and axial convergence")
    k, m = p.stiffness, p.cable_mass
    eq_rows, conv_rows = [], []
    for load in (p.load_mass, 4 * m, m):  # m/M = 0.04 (the seed), 0.25, 1
        ratio = m / load
        wc = rod_tip_mass_omega(p.axial_stiffness, p.length, m, load)[0]
        row = {"load_mass": load, "cable_mass": m, "mass_ratio": ratio, "beta_1": rod_tip_mass_roots(ratio)[0],
               "m_eq_continuum": k / wc**2, "m_eq_rayleigh": equivalent_mass_rayleigh(m, load),
               "m_eq_seed_33_140": load + 33 / 140 * m, "omega_continuum": wc,
               "omega_rayleigh": math.sqrt(k / equivalent_mass_rayleigh(m, load)),
               "omega_seed_33_140": math.sqrt(k / (load + 33 / 140 * m)), "omega_massless": math.sqrt(k / load)}
        sims = {}
        for n in (2, 4, 8, 16, 32):
            res = measure_bounce_omega("chain", EA=p.axial_stiffness, length=p.length, mu=p.mass_per_length,
                                       load_mass=load, segments=n)
            w_disc = float(chain_axial_omega(p.axial_stiffness, p.length, m, load, n)[0])
            sims[n] = res["omega"]
            conv_rows.append({"mass_ratio": ratio, "N": n, "omega_sim": res["omega"], "omega_n_link_analytic": w_disc,
                              "omega_continuum": wc, "sim_vs_n_link": res["omega"] / w_disc - 1,
                              "sim_vs_continuum": res["omega"] / wc - 1, "n_link_vs_continuum": w_disc / wc - 1,
                              "N_times_error": n * (res["omega"] / wc - 1), "timestep": res["timestep"],
                              "min_tension": res["min_tension"], "wall_s": res["wall_s"]})
        w_rich = 2 * sims[32] - sims[16]  # Richardson: the chain's error is first order in 1/N
        row.update({"omega_chain_sim_N32": sims[32], "omega_chain_richardson": w_rich,
                    "m_eq_chain_richardson": k / w_rich**2})
        for key in ("continuum", "rayleigh", "seed_33_140", "massless"):
            row[f"err_{key}_vs_chain_richardson"] = row[f"omega_{key}"] / w_rich - 1
        eq_rows.append(row)
    pct = lambda key: ", ".join(f"{100 * r[key]:+.2f} % at m/M = {r['mass_ratio']:.2f}" for r in eq_rows)  # noqa: E731
    verdict = ("The continuum rod with a tip mass (beta tan(beta) = m/M, m_eq = m / beta^2) is right: the chain "
               "sling converges to it at first order in 1/N, and its Richardson extrapolation (N = 16, 32) agrees "
               f"with it to {max(abs(r['err_continuum_vs_chain_richardson']) for r in eq_rows):.1e}. Rayleigh's "
               f"M + m/3 is the light-cable limit (omega {pct('err_rayleigh_vs_chain_richardson')}). The seed's "
               "M + (33/140) m is the coefficient of a cantilever beam in bending, not of a cable in tension "
               f"(omega {pct('err_seed_33_140_vs_chain_richardson')}).")
    return {"rows": eq_rows, "verdict": verdict}, conv_rows


def _study_transverse(p: SeedParameters, log) -> dict:
    """Stage 4: the chain's pendulum and string modes against the analytic ones as N grows."""
    log("chain transverse modes")
    k, M, m, mu, L = p.stiffness, p.load_mass, p.cable_mass, p.mass_per_length, p.length
    L_s = L + G * (M + m / 2) / k  # the static stretch lengthens the swing (by 4e-5 here)
    bessel = hanging_chain_omega(L_s, mu * L / L_s, M, G, n=3)
    string = taut_string_omega(L_s, mu * L / L_s, M, G, n=3)
    modes = ("pendulum", "string_1", "string_2")
    rows = []
    for n in (4, 8, 16, 32):
        lin = chain_transverse_linearized(n, EA=p.axial_stiffness, length=L, mu=mu, load_mass=M, diameter=p.diameter)
        w_nl = chain_planar_modes(L, mu, M, n, radius=p.diameter / 2, EA=p.axial_stiffness)[0]
        for j, mode in enumerate(modes):
            rows.append({"N": n, "mode": mode, "omega_mujoco_linearized": lin["omega"][j],
                         "omega_n_link_analytic": float(w_nl[j]), "omega_hanging_chain_bessel": float(bessel[j]),
                         "omega_taut_string": float(string[j]), "mujoco_vs_n_link": lin["omega"][j] / w_nl[j] - 1,
                         "mujoco_vs_bessel": lin["omega"][j] / bessel[j] - 1, "max_coupling": lin["max_coupling"]})
    log("chain transverse modes, time domain (N = 8)")
    measured = {}
    for j, periods in ((0, 1.5), (1, 5.0)):
        res = chain_transverse_measured(8, j, EA=p.axial_stiffness, length=L, mu=mu, load_mass=M,
                                        diameter=p.diameter, periods=periods)
        measured[modes[j]] = {**res, "omega_bessel": float(bessel[j]),
                              "vs_n_link": res["omega"] / res["analytic_n_link"] - 1,
                              "vs_bessel": res["omega"] / bessel[j] - 1}
    return {
        "rows": rows, "time_domain_N8": measured,
        "simple_pendulum_sqrt_g_over_L": math.sqrt(G / L_s),
        "compound_pendulum_rigid_rod": compound_pendulum_omega(L_s, m, M),
        "what_is_compared": ("MuJoCo: eigenvalues of mjd_transitionFD of the undamped chain rig (x-z swing block) "
                             "and, for N = 8, frequencies fitted to a free swing started in the N-link mode shape. "
                             "Analytic: the N-link pendulum (chain_planar_modes), the inextensible hanging chain "
                             "with a tip mass (Bessel J0/Y0, exact continuum), the taut string with a tip mass "
                             "under the mean tension (beta tan beta = m/M), and the rigid compound pendulum.")}


def _study_materials(log) -> list[dict]:
    """Stage 5: the materials table, with the tendon bounce simulated for each rope."""
    log("materials")
    rows = materials_table()
    for row in rows:
        if row["material"].startswith("seed"):
            continue
        res = measure_bounce_omega("elastic", EA=row["EA"], length=row["length"], mu=0.0, load_mass=row["load_mass"])
        row["omega_n_sim_tendon"] = res["omega"]
        row["sim_vs_massless"] = res["omega"] / row["omega_n_massless"] - 1
        row["seed_x0_goes_slack"] = SEED.x0 > row["static_stretch"]
    return rows


def _study_two_dof(p: SeedParameters, log) -> tuple[list[dict], dict]:
    """Stage 6: heave-bounce of the three airframes with the seed's cable and load, D = 0 and the seed's zeta."""
    log("two degrees of freedom")
    rows, runs = [], {}
    for af in ("bo105", "lynx", "puma"):
        for D in (0.0, p.damping_ratio):
            r = simulate_two_dof(af, EA=p.axial_stiffness, length=p.length, load_mass=p.load_mass, damping_ratio=D)
            runs[(af, D)] = r
            rows.append({key: v for key, v in r.items() if key not in ("t", "stretch")})
    return rows, runs


def run_study(out_dir: Path | None = None, *, progress: bool = False) -> dict:
    """The whole vibration study (about 25 s on two cores).

    Args:
        out_dir: folder for the tables (``*.csv``, ``vibration.json``) and plots (``*.png``); created if
            needed; nothing is written when None.
        progress: one line per stage on stderr.

    Returns a JSON-serialisable dict (SI).  Top-level keys, in this order: ``summary`` (one line),
    ``omega_n``, ``omega_d`` [rad/s] and ``static_deflection`` [m] (seed Table 1 and each sling model,
    analytic and simulated), ``max_errors`` (per sling model and case: max |x_sim - x_analytic| /
    max |x_analytic| over the run, in the taut regime), then ``table1``, ``seed_formula_notes``,
    ``slack``, ``responses``, ``equivalent_mass``, ``chain_axial_convergence``, ``chain_transverse``,
    ``materials``, ``two_dof``, ``notes``, ``files`` (written, relative to out_dir), ``wall_s``.
    """
    t_all = time.perf_counter()
    p = SEED
    log = (lambda msg: print(f"[vibration] {msg}", file=sys.stderr, flush=True)) if progress else (lambda msg: None)
    n = 32  # chain links for the response comparison
    log("Table 1")
    out: dict = {"table1": table1(p), "seed_formula_notes": seed_formula_notes(p)}
    sections, resp_plot = _study_responses(p, n, log)
    out.update(sections)
    out["equivalent_mass"], conv_rows = _study_equivalent_mass(p, log)
    out["chain_axial_convergence"] = conv_rows
    out["chain_transverse"] = _study_transverse(p, log)
    out["materials"] = _study_materials(log)
    out["two_dof"], two_runs = _study_two_dof(p, log)
    k, M = p.stiffness, p.load_mass
    chain_lag = 1 - out["omega_n"][f"chain_analytic_N{n}"] / out["omega_n"]["chain_analytic_continuum"]
    out["notes"] = [
        "x is the load's displacement down from static equilibrium (extra stretch); forces down are positive.",
        f"The seed's x0 = {p.x0} m is {p.x0 / (M * G / k):.0f} times the static stretch M g / k = "
        f"{M * G / k * 1e3:.3f} mm: the linear solution needs a compressive rope force, so a real (tension-only) "
        f"rope goes slack; that x0 would also strain the cable {p.x0 / p.length * 100:.1f} % "
        f"({k * p.x0 / p.area / 1e9:.1f} GPa), far past yield.",
        "Simulated comparisons therefore run in the taut regime: x0, x0' and F0 of each case are scaled by one factor "
        "(responses.*.*.scale) so that the linear load tension M g + k x + c x' stays above M g / 2, and responses are "
        "compared after dividing by that factor (max_errors are relative to the analytic amplitude, so they do not "
        "depend on the scale). The forced cases start at rest at equilibrium and need no scaling.",
        "Harmonic force F0 sin(omega t) (the seed writes F0 cos(omega t)); the step response is seed eq. 4 "
        "(zero initial conditions).",
        "elastic sling: compared with m_eq = M (massless tendon), zeta = D. chain sling: compared with the continuum "
        "rod with a tip mass, m_eq = k / omega_1^2, zeta_1 = D sqrt((M + m)/m_eq) (the link dampers are "
        f"stiffness-proportional). The N = {n} chain's own first mode is {100 * chain_lag:.3f} % below the "
        "continuum's (first order in 1/N), which accumulates over the undamped run: "
        "responses.chain.*.max_error_vs_n_link_model separates it.",
        "Material data are typical catalogue values (slung_mj/analysis/vibration.py MATERIALS), not one product.",
    ]
    files: list[str] = []
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        log(f"writing {out_dir}")
        tables = {
            "table1.csv": out["table1"], "seed_formula_notes.csv": out["seed_formula_notes"],
            "responses.csv": [{"sling": kd, "case": cn, **e} for kd, es in out["responses"].items()
                              for cn, e in es.items()],
            "equivalent_mass.csv": out["equivalent_mass"]["rows"], "chain_axial_convergence.csv": conv_rows,
            "chain_transverse_modes.csv": out["chain_transverse"]["rows"], "materials.csv": out["materials"],
            "two_dof.csv": out["two_dof"]}
        for name, rows in tables.items():
            _write_csv(out_dir / name, rows)
        files += list(tables)
        import matplotlib

        matplotlib.use("Agg")  # before pyplot (imported in _plots): files only, no display
        files += _plots(out_dir, resp_plot["runs"], resp_plot["seed_run"], resp_plot["seed_lin"],
                        out["equivalent_mass"]["rows"], conv_rows, out["chain_transverse"]["rows"], two_runs, p, n)
        files.append("vibration.json")
    out["files"] = files
    out["wall_s"] = time.perf_counter() - t_all
    out["summary"] = _summary(out, n)
    first = ("summary", "omega_n", "omega_d", "static_deflection", "max_errors")
    out = _jsonable({**{key: out[key] for key in first}, **{key: v for key, v in out.items() if key not in first}})
    if out_dir is not None:
        (out_dir / "vibration.json").write_text(json.dumps(out, indent=1))
    return out


def _plots(out_dir: Path, runs, seed_run, seed_lin, eq_rows, conv_rows, trans_rows, two_runs, p,
           chain_segments: int) -> list[str]:
    """The study's figures (PNG; run_study has chosen the Agg backend)."""
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    files = []
    titles = {"undamped_free": "undamped free", "damped_free": "damped free (zeta = 0.5)",
              "damped_harmonic": "damped, F0 sin(70 t)", "damped_step": "damped, step F0"}
    for kind, label in (("elastic", "elastic (tendon) sling vs massless SDOF, m_eq = M"),
                        ("chain", f"chain sling (N = {chain_segments}) vs distributed-mass SDOF (rod with tip mass)")):
        fig, axes = plt.subplots(2, 2, figsize=(11, 7))
        for ax, name in zip(axes.flat, CASES):
            run, xa, xs, sc = runs[kind][name]
            t_ms = run["t"] * 1e3
            unit = 1e3 / sc  # mm at the seed's scale
            ax.plot(t_ms, xa * unit, "k-", lw=2.2, label="analytic")
            ax.plot(t_ms, run["x"] * unit, "C1--", lw=1.4, label="MuJoCo")
            if kind == "chain":
                ax.plot(t_ms, xs * unit, "C2:", lw=1.2, label="seed m_eq = M + 33m/140")
            err = np.max(np.abs(run["x"] - xa)) / np.max(np.abs(xa))
            ax.set_title(f"{titles[name]}  (max error {100 * err:.2f} %)", fontsize=10)
            ax.set_xlabel("t [ms]")
            ax.set_ylabel("x / scale [mm]" if sc != 1 else "x [mm]")
            ax.grid(alpha=0.3)
            if sc != 1:
                ax.text(0.98, 0.05, f"simulated at scale {sc:.2e}", transform=ax.transAxes, ha="right", fontsize=8)
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(f"Load displacement below equilibrium: {label}", fontsize=11)
        fig.tight_layout()
        fig.savefig(out_dir / f"responses_{kind}.png", dpi=110)
        plt.close(fig)
        files.append(f"responses_{kind}.png")

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    a1.plot(seed_run["t"] * 1e3, seed_lin * 1e3, "k-", label="linear SDOF (rope may push)")
    a1.plot(seed_run["t"] * 1e3, seed_run["x"] * 1e3, "C3-", label="MuJoCo tendon (tension only)")
    a1.set_ylabel("x [mm] (down)")
    a1.legend(fontsize=8)
    a1.grid(alpha=0.3)
    a1.set_title(f"Seed's x0 = {p.x0} m, undamped, elastic sling: the rope goes slack and the load is thrown up")
    a2.plot(seed_run["t"] * 1e3, seed_run["tension"] / 1e6, "C3-")
    a2.set_ylabel("tension [MN]")
    a2.set_xlabel("t [ms]")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out_dir / "seed_x0_slack.png", dpi=110)
    plt.close(fig)
    files.append("seed_x0_slack.png")

    fig, ax = plt.subplots(figsize=(8, 5))
    mus = np.geomspace(0.01, 1.5, 80)
    ax.semilogx(mus, [1 / rod_tip_mass_roots(u)[0] ** 2 - 1 / u for u in mus], "k-",
                label="continuum rod: (m/beta^2 - M)/m")
    ax.axhline(1 / 3, color="C0", ls="--", label="Rayleigh 1/3")
    ax.axhline(33 / 140, color="C3", ls=":", label="seed 33/140")
    ax.plot([r["mass_ratio"] for r in eq_rows], [(r["m_eq_chain_richardson"] - r["load_mass"]) / r["cable_mass"]
                                                 for r in eq_rows], "C1o", ms=8,
            label="MuJoCo chain, N -> inf (Richardson 16, 32)")
    ax.set_xlabel("cable mass / load mass  m/M")
    ax.set_ylabel("equivalent-mass coefficient (m_eq - M) / m")
    ax.set_ylim(0.2, 0.4)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    ax.set_title("Axial equivalent mass of a cable with a tip mass")
    fig.tight_layout()
    fig.savefig(out_dir / "equivalent_mass.png", dpi=110)
    plt.close(fig)
    files.append("equivalent_mass.png")

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for i, ratio in enumerate(sorted({r["mass_ratio"] for r in conv_rows})):
        rows = [r for r in conv_rows if r["mass_ratio"] == ratio]
        ns = [r["N"] for r in rows]
        a1.loglog(ns, [abs(r["sim_vs_continuum"]) for r in rows], f"C{i}o-", label=f"MuJoCo, m/M = {ratio:.2f}")
        a1.loglog(ns, [abs(r["n_link_vs_continuum"]) for r in rows], f"C{i}x:",
                  label=f"N-link model, m/M = {ratio:.2f}")
    a1.set_xlabel("links N")
    a1.set_ylabel("|omega_1 / omega_rod - 1|")
    a1.set_title("Axial bounce: chain -> continuum rod (1/N)")
    a1.grid(alpha=0.3, which="both")
    a1.legend(fontsize=7)
    for j, mode in enumerate(("pendulum", "string_1", "string_2")):
        rows = [r for r in trans_rows if r["mode"] == mode]
        a2.loglog([r["N"] for r in rows], [abs(r["mujoco_vs_bessel"]) for r in rows], f"C{j}o-",
                  label=f"{mode}: MuJoCo vs Bessel")
        a2.loglog([r["N"] for r in rows], [abs(r["omega_n_link_analytic"] / r["omega_hanging_chain_bessel"] - 1)
                                           for r in rows], f"C{j}x:", label=f"{mode}: N-link vs Bessel")
    a2.set_xlabel("links N")
    a2.set_ylabel("|omega / omega_hanging_chain - 1|")
    a2.set_title("Transverse modes (seed cable, 2000 kg load)")
    a2.grid(alpha=0.3, which="both")
    a2.legend(fontsize=7)
    fig.tight_layout()
    for ax in (a1, a2):
        ax.set_xticks([2, 4, 8, 16, 32] if ax is a1 else [4, 8, 16, 32])
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    fig.savefig(out_dir / "chain_convergence.png", dpi=110)
    plt.close(fig)
    files.append("chain_convergence.png")

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, D in zip(axes, (0.0, p.damping_ratio)):
        for i, af in enumerate(("bo105", "puma")):
            r = two_runs[(af, D)]
            ax.plot(r["t"] * 1e3, r["stretch"] * 1e3, f"C{i}-", label=f"{af} (m_H = {r['m_h']:.0f} kg) MuJoCo")
            sd = SDOF(r["m_h"] * r["m_l"] / (r["m_h"] + r["m_l"]), r["k"], r["zeta_analytic"])
            ax.plot(r["t"] * 1e3, free_response(r["t"], sd, r["stretch_amplitude"])[0] * 1e3, "k:", lw=1)
        ax.set_title(f"heave-bounce, D = {D}: stretch beyond static (dotted: 2-DOF analytic)", fontsize=9)
        ax.set_xlabel("t [ms]")
        ax.set_ylabel("extra stretch [mm]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_dir / "two_dof.png", dpi=110)
    plt.close(fig)
    files.append("two_dof.png")
    return files
