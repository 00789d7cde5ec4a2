"""The sling vibration study (slung_mj.studies.vibration) against independent analytic results.

References are computed here, not taken from the module: the seed's printed Table 1, an ODE
integration of m x'' + c x' + k x = F, tabulated roots of beta tan(beta) = 1, the Bessel zeros of the
free hanging chain, the textbook step response, sqrt(k/M), and the two-mass bounce sqrt(k (1/m_H + 1/m_L)).
Tolerances (stated with each test): omega_n 0.5 % (the brief's), step response 2 % of the static
deflection, Table 1 to its printed rounding.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from slung_mj.studies import vibration as vib
from slung_mj.units import G0

G = G0  # standard gravity, the configuration's default
E, DIA, L, M_LOAD, M_CABLE = 2.1e11, 0.038, 10.0, 2000.0, 80.0  # the seed's Table 1
EA = E * math.pi / 4 * DIA**2
K = EA / L


def _beta1(ratio):
    """First root of beta tan(beta) = ratio, solved here (fixed-free rod with a tip mass)."""
    return brentq(lambda b: b * math.tan(b) - ratio, 1e-12, math.pi / 2 - 1e-12, xtol=1e-15)


# ----------------------------------------------------------------------------- analytic parts


def test_table1_reproduces_the_seed():
    rows = {r["parameter"]: r for r in vib.table1()}
    # printed to 4-5 significant figures: agree to 2e-4; r = 0.64 is printed to 2 figures
    for name in ("equivalent_mass", "cross_section_area", "cable_stiffness", "natural_frequency",
                 "damped_frequency", "static_deflection"):
        assert abs(rows[name]["rel_diff"]) < 2e-4, rows[name]
    assert abs(rows["frequency_ratio"]["computed"] - 0.64) < 0.005
    assert rows["natural_frequency"]["computed"] == pytest.approx(math.sqrt(K / (M_LOAD + 33 / 140 * M_CABLE)))


@pytest.mark.parametrize("zeta", [0.0, 0.5])
def test_textbook_responses_solve_the_equation_of_motion(zeta):
    """free / harmonic / step responses against a tight ODE integration (1e-7 of the amplitude)."""
    s = vib.SDOF(M_LOAD, K, zeta)
    c, wn = s.damping, s.omega_n
    assert c == pytest.approx(2 * zeta * math.sqrt(K * M_LOAD))
    f0, w, x0, v0 = 2000.0, 70.0, 1e-4, -0.02
    t = np.linspace(0.0, 0.3, 1501)
    for force, analytic in (
            (lambda tt: 0.0, vib.free_response(t, s, x0, v0)[0]),
            (lambda tt: f0 * math.sin(w * tt), vib.harmonic_response(t, s, f0, w, x0, v0)[0]),
            (lambda tt: f0, vib.step_response(t, s, f0, x0, v0)[0])):
        sol = solve_ivp(lambda tt, y, force=force: [y[1], (force(tt) - c * y[1] - K * y[0]) / M_LOAD],
                        (0, t[-1]), [x0, v0], t_eval=t, rtol=1e-11, atol=1e-15, method="DOP853")
        amp = np.max(np.abs(sol.y[0]))
        assert np.max(np.abs(analytic - sol.y[0])) < 1e-7 * amp
    if zeta:
        # the corrected amplitude/phase form X0 exp(-zeta wn t) cos(wd t - phi)
        wd, sig = s.omega_d, zeta * wn
        x_amp = math.hypot(x0, (v0 + sig * x0) / wd)
        phi = math.atan2(v0 + sig * x0, wd * x0)
        assert np.allclose(x_amp * np.exp(-sig * t) * np.cos(wd * t - phi), vib.free_response(t, s, x0, v0)[0],
                           atol=1e-12)
        # seed eq. 4 (zero initial conditions) is the step response; steady-state amplitude (eq. 3.3)
        assert np.allclose(vib.seed_step_response(t, s, f0), vib.step_response(t, s, f0)[0], atol=1e-14)
        r = w / wn
        assert vib.harmonic_amplitude_phase(s, f0, w)[0] == pytest.approx(
            f0 / K / math.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2))


def test_rod_tip_mass_roots_and_equivalent_mass():
    # beta tan(beta) = 1: tabulated roots 0.8603, 3.4256, 6.4373 (e.g. Rao, Mechanical Vibrations, table of x tan x = c)
    assert np.allclose(vib.rod_tip_mass_roots(1.0, 3), [0.8603, 3.4256, 6.4373], atol=6e-5)
    # light cable: m_eq -> M + m/3 (Rayleigh), not the seed's M + 33 m / 140
    meq = vib.equivalent_mass_continuum(M_CABLE, M_LOAD)
    assert abs((meq - M_LOAD) / M_CABLE - 1 / 3) < 2e-3
    assert abs((meq - M_LOAD) / M_CABLE - 33 / 140) > 0.09
    rod = _beta1(M_CABLE / M_LOAD) * math.sqrt(EA / (M_CABLE * L))
    assert vib.rod_tip_mass_omega(EA, L, M_CABLE, M_LOAD)[0] == pytest.approx(rod)


def test_hanging_chain_frequencies_limits():
    """The Bessel hanging chain with a tip mass: no tip mass -> J0 zeros 2.4048, 5.5201 (omega = z/2 sqrt(g/L));
    a heavy tip mass -> pendulum sqrt(g/L) and taut-string n pi / L sqrt(M g / mu)."""
    mu = 8.0
    light = vib.hanging_chain_omega(L, mu, 1e-6 * mu * L, G, n=2)
    assert np.allclose(light, np.array([2.404825557695773, 5.520078110286311]) / 2 * math.sqrt(G / L), rtol=1e-5)
    m_tip = 1e4 * mu * L
    heavy = vib.hanging_chain_omega(L, mu, m_tip, G, n=3)
    assert heavy[0] == pytest.approx(math.sqrt(G / L), rel=1e-4)
    assert heavy[1:] == pytest.approx([n * math.pi / L * math.sqrt(m_tip * G / mu) for n in (1, 2)], rel=1e-4)


# ----------------------------------------------------------------------------- MuJoCo against analytic


def test_tendon_bounce_omega_n():
    """elastic (massless tendon) sling: omega_n within 0.5 % of sqrt(k / M)."""
    res = vib.measure_bounce_omega("elastic", EA=EA, length=L, mu=0.0, load_mass=M_LOAD)
    assert abs(res["omega"] / math.sqrt(K / M_LOAD) - 1) < 0.005, res
    assert res["min_tension"] > 0


def test_chain_bounce_omega_n_is_the_rod_with_tip_mass():
    """chain sling, heavy cable (m/M = 0.25), N = 32: omega_n within 0.5 % of the continuum rod
    beta sqrt(EA/(m L)); the seed's M + 33m/140 (+1.2 %) and the massless sqrt(k/M) (+4.1 %) are outside."""
    load = 320.0
    res = vib.measure_bounce_omega("chain", EA=EA, length=L, mu=M_CABLE / L, load_mass=load, segments=32)
    rod = _beta1(M_CABLE / load) * math.sqrt(EA / (M_CABLE * L))
    assert abs(res["omega"] / rod - 1) < 0.005, (res, rod)
    assert abs(res["omega"] / math.sqrt(K / (load + 33 / 140 * M_CABLE)) - 1) > 0.01
    assert abs(res["omega"] / math.sqrt(K / load) - 1) > 0.03
    assert res["min_tension"] > 0


def test_chain_matches_its_lumped_model():
    """The chain's N links (mass m/N below each spring N EA/L) as a linear eigenproblem, built here:
    MuJoCo within 1e-4 at N = 4 and m/M = 1, where the lumped model is 4.6 % below the rod."""
    n, load = 4, 80.0
    ks, ms = n * EA / L, M_CABLE / n
    kmat = ks * (2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1))
    kmat[-1, -1] = ks
    mmat = np.diag([ms] * (n - 1) + [ms + load])
    w_lumped = math.sqrt(min(np.linalg.eigvals(np.linalg.solve(mmat, kmat)).real))
    res = vib.measure_bounce_omega("chain", EA=EA, length=L, mu=M_CABLE / L, load_mass=load, segments=n)
    assert abs(res["omega"] / w_lumped - 1) < 1e-4, (res, w_lumped)


@pytest.mark.parametrize("kind", ["elastic", "chain"])
def test_step_response(kind):
    """Step F0 = 2000 N on the load, D = 0.5: within 2 % of the static deflection F0/k of seed eq. 4
    (massless: m_eq = M, zeta = D; chain N = 8: m_eq from beta tan beta, zeta_1 = D sqrt((M + m)/m_eq))."""
    f0, D = 2000.0, 0.5
    case = vib.Case("step", D, 0.0, 0.0, "step", f0, 0.0, 0.15)
    run = vib.simulate_case(kind, case, 1.0, segments=8)
    if kind == "elastic":
        meq, zeta = M_LOAD, D
    else:
        meq = M_CABLE / _beta1(M_CABLE / M_LOAD) ** 2
        zeta = D * math.sqrt((M_LOAD + M_CABLE) / meq)
    wn = math.sqrt(K / meq)
    wd, phi0 = wn * math.sqrt(1 - zeta**2), math.atan(zeta / math.sqrt(1 - zeta**2))
    t = run["t"]
    x = f0 / K * (1 - np.exp(-zeta * wn * t) * np.cos(wd * t - phi0) / math.sqrt(1 - zeta**2))
    assert np.max(np.abs(run["x"] - x)) < 0.02 * f0 / K
    assert run["tension"].min() > 0


def test_seed_x0_makes_the_rope_slack():
    """x0 = 0.25 m is ~300 static stretches: the linear model needs the rope to push; MuJoCo's rope goes slack."""
    assert M_LOAD * G - K * 0.25 < 0
    case = vib.Case("seed", 0.0, 0.25, 0.0, "none", 0.0, 0.0, 0.03)
    run = vib.simulate_case("elastic", case, 1.0)
    assert run["tension"].min() == 0.0
    assert run["tension"].max() == pytest.approx(M_LOAD * G + K * 0.25, rel=1e-3)
    slack = vib.slack_check(vib.SEED, vib.seed_cases()[0], vib.SDOF(M_LOAD, K, 0.0), M_LOAD)
    assert slack["goes_slack"] and slack["scale"] * 0.25 * K == pytest.approx(0.5 * M_LOAD * G)


def test_two_dof_heave_bounce():
    """Translating helicopter, thrust = total weight: bounce at sqrt(k (1/m_H + 1/m_L)) within 0.5 %, centre of
    mass still (the rigid heave mode at 0); with D = 0.5, zeta = D sqrt(1 + m_L/m_H) within 2 %."""
    r = vib.simulate_two_dof("bo105", EA=EA, length=L, load_mass=M_LOAD, damping_ratio=0.0)
    expected = math.sqrt(K * (1 / r["m_h"] + 1 / M_LOAD))
    assert abs(r["omega_bounce_sim"] / expected - 1) < 0.005, r["omega_bounce_sim"]
    assert abs(r["omega_bounce_sim"] / math.sqrt(K / M_LOAD) - 1) > 0.3  # not the fixed-hook bounce
    assert r["cg_drift"] < 1e-9
    r = vib.simulate_two_dof("bo105", EA=EA, length=L, load_mass=M_LOAD, damping_ratio=0.5)
    assert abs(r["zeta_sim"] / (0.5 * math.sqrt(1 + M_LOAD / r["m_h"])) - 1) < 0.02


def test_chain_transverse_modes():
    """Chain (N = 16, m/M = 0.25) swing from MuJoCo's linearisation: pendulum within 0.1 % of the hanging chain
    with a tip mass (the simple pendulum sqrt(g/L) is 1.8 % off), first string mode within 0.5 %; a free swing
    in the N = 8 first string mode within 0.1 % of the N-link pendulum model."""
    load = 320.0
    lin = vib.chain_transverse_linearized(16, EA=EA, length=L, mu=M_CABLE / L, load_mass=load)
    bessel = vib.hanging_chain_omega(L, M_CABLE / L, load, G, n=2)
    assert abs(lin["omega"][0] / bessel[0] - 1) < 0.001, (lin, bessel)
    assert abs(math.sqrt(G / L) / bessel[0] - 1) > 0.01
    assert abs(lin["omega"][1] / bessel[1] - 1) < 0.005, (lin, bessel)
    meas = vib.chain_transverse_measured(8, 1, EA=EA, length=L, mu=M_CABLE / L, load_mass=M_LOAD, periods=4)
    assert abs(meas["omega"] / meas["analytic_n_link"] - 1) < 0.001, meas


def test_study_runs_in_worker_processes_as_here():
    """The study's process pool (slung-mj vibration --workers) gives each run exactly the numbers it gives
    in this process: a chain bounce (its tensions computed after the run) and a tendon bounce."""
    from slung_mj.studies.vibration.study import _Jobs

    calls = [("chain", dict(EA=EA, length=L, mu=M_CABLE / L, load_mass=M_LOAD, segments=4, periods=1.0)),
             ("elastic", dict(EA=EA, length=L, mu=0.0, load_mass=M_LOAD, periods=1.0))]
    jobs = _Jobs(2)
    try:
        assert jobs.parallel
        pooled = [jobs.submit(vib.measure_bounce_omega, kind, **kw) for kind, kw in calls]
        pooled = [f.result() for f in pooled]
    finally:
        jobs.close()
    for (kind, kw), got in zip(calls, pooled, strict=True):
        here = vib.measure_bounce_omega(kind, **kw)
        assert {k: v for k, v in got.items() if k != "wall_s"} == {k: v for k, v in here.items() if k != "wall_s"}
