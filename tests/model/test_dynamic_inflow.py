"""Pitt and Peters' dynamic inflow (``airframe.main_rotor.dynamic_inflow``) against its sources.

* The hover step response of the uniform inflow: the linearised uniform equation
  ``(8/(3 pi)) dlambda_0/dpsi = dC_T - 4 lambda_0 dlambda_0``, with the blade-element thrust's own dependence
  ``dC_T/dlambda_0 = -a_0 s / 4``, has the time constant ``tau = (8/(3 pi)) / (Omega (4 lambda_0 + a_0 s / 4))``
  (Padfield 2007, sec. 3.2.1, gives the first part, ``0.849 / (4 lambda_0 Omega)``).
* The steady states in forward flight against Peters and HaQuang's gain matrix L, in its published (not
  inverted) form, with the loads written here from the rotor's outputs: the thrust, and the aerodynamic hub
  moments that balance the centre spring in steady flight (``(a_0 s / 16) S_beta beta_1``).
* The linearisation with the inflow states against MuJoCo's ``mjd_transitionFD``, mode by mode.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from slung_mj.analysis.linearize import INFLOW_STATES, linearize
from slung_mj.analysis.trim import trim_condition
from slung_mj.config import make_config, override
from slung_mj.model.sim import Simulator
from tests.helpers import assert_eigenvalues_match_transition

DYNAMIC = ["airframe.main_rotor.dynamic_inflow=true", "load.kind=none"]


def _fixed_rotor(sets=(), wind=(0.0, 0.0, 0.0)) -> Simulator:
    """The Bo105 welded to the world high above the ground (no ground effect), in a steady wind (NED [m/s])."""
    cfg = override(make_config("bo105"), [*DYNAMIC, "airframe.main_rotor.ground_effect=false",
                                          "wind.velocity=" + ",".join(str(w) for w in wind), *sets])
    return Simulator(cfg, mount="fixed", altitude=2000.0)


def test_hover_inflow_step_has_the_pitt_peters_time_constant():
    sim = _fixed_rotor()
    rotor = sim.helicopter.rotor
    mr = sim.config.airframe.main_rotor
    theta = math.radians(12.0)
    sim.set_controls([theta, 0.0, 0.0, 0.05], check=False)
    sim.forward_steady_inflow()
    lam0, ct = float(sim.data.act[0]), rotor.ct
    assert lam0 == pytest.approx(math.sqrt(ct / 2.0), rel=1e-9)  # momentum theory in hover
    sim.set_controls([theta + math.radians(0.05), 0.0, 0.0, 0.05], check=False)
    t, lam = [], []
    for _ in range(600):
        sim.step()
        t.append(sim.time)
        lam.append(float(sim.data.act[0]))
    lam = np.array(lam)
    frac = (lam - lam0) / (lam[-1] - lam0)
    tau_step = float(np.interp(1.0 - math.exp(-1.0), frac, t))  # 63 % of the way
    tau = (8.0 / (3.0 * math.pi)) / (mr.omega * (4.0 * lam0 + mr.lift_slope * mr.solidity / 4.0))
    assert 0.05 < tau < 0.15  # about 0.1 s, as Padfield says
    assert tau_step == pytest.approx(tau, rel=0.05)
    sim.close()


@pytest.mark.parametrize("speed", [20.0, 40.0])
def test_forward_flight_steady_inflow_is_peters_and_haquang_L_times_the_loads(speed):
    # the air from straight ahead of a level, fixed aircraft: the wind axes are the shaft axes (no sideslip)
    sim = _fixed_rotor(wind=(-speed, 0.0, 0.0))
    rotor = sim.helicopter.rotor
    mr = sim.config.airframe.main_rotor
    sim.set_controls([math.radians(12.0), math.radians(-2.0), math.radians(1.0), 0.05], check=False)
    sim.forward_steady_inflow()
    l0, l1c, l1s = (float(x) for x in sim.data.act[:3])
    tip = mr.omega * mr.radius
    mu = speed * math.cos(mr.shaft_tilt) / tip
    mu_z = -speed * math.sin(mr.shaft_tilt) / tip  # the hub's velocity along the shaft (down), over Omega R
    lam = l0 - mu_z
    vt = math.hypot(mu, lam)
    vm = (mu * mu + lam * (lam + l0)) / vt
    x = math.tan(0.5 * math.atan2(mu, abs(lam)))
    big_l = np.array([[0.5, -15 * math.pi / 64 * x, 0.0],
                      [15 * math.pi / 64 * x, 2 * (1 - x * x), 0.0],
                      [0.0, 0.0, 2 * (1 + x * x)]]) @ np.diag([1 / vt, 1 / vm, 1 / vm])
    gamma = mr.lock_number(sim.config.environment.air_density)
    s_beta = 8.0 * (mr.flap_frequency_ratio_sq - 1.0) / gamma
    moment = mr.lift_slope * mr.solidity / 16.0 * s_beta
    loads = np.array([rotor.ct, moment * rotor.beta_1c, moment * rotor.beta_1s])
    np.testing.assert_allclose([l0, l1c, l1s], big_l @ loads, rtol=1e-6, atol=1e-9)
    assert l1c > 0.5 * l0 * x  # the skewed wake's gradient: more downwash at the rear
    sim.close()


@pytest.mark.parametrize("airspeed", [0.0, 30.0])
def test_linearisation_with_inflow_states_matches_mjd_transitionFD(airspeed):
    # a short step: Euler's own error on the fast inflow modes (dt |lambda| / 2) stays well inside 1 %
    cfg = override(make_config("bo105"), [*DYNAMIC, "physics.timestep=0.0002"])
    sim, tp = trim_condition(cfg, airspeed=airspeed)
    lm = linearize(sim, tp, model="full")
    assert lm.states[-3:] == INFLOW_STATES
    m, d = sim.model, sim.data
    a = np.zeros((2 * m.nv + m.na, 2 * m.nv + m.na))
    mujoco.mjd_transitionFD(m, d, 1e-6, 1, a, None, None, None)
    assert_eigenvalues_match_transition(np.linalg.eigvals(lm.A), a, m.opt.timestep)
    names = [mode.name for mode in lm.modes()]
    assert sum(n.startswith("inflow") for n in names) >= 2 and "phugoid" in names
    sim.close()


def test_quasi_steady_reduction_keeps_the_slow_modes_and_sub_refuses_to_drop_inflow():
    cfg = override(make_config("bo105"), DYNAMIC)
    sim, tp = trim_condition(cfg, airspeed=0.0)
    lm = linearize(sim, tp)
    sim.close()
    assert lm.rotor_states == INFLOW_STATES
    qs = lm.quasi_steady()
    assert qs.rotor_states == () and qs.A.shape == (9, 9)
    # the eliminated states are much faster than the flight-mechanics ones: the slow modes stay put
    slow = sorted((z for z in np.linalg.eigvals(lm.A) if abs(z) < 1.0), key=lambda z: (z.real, z.imag))
    slow_qs = sorted((z for z in np.linalg.eigvals(qs.A) if abs(z) < 1.0), key=lambda z: (z.real, z.imag))
    np.testing.assert_allclose(slow, slow_qs, atol=0.03)
    with pytest.raises(ValueError, match="quasi_steady"):
        lm.sub(("u", "w", "q", "theta"))


def test_a_trimmed_aircraft_with_dynamic_inflow_stays_trimmed():
    # the trim puts the inflow states at their equilibrium: a free second from it moves nothing
    cfg = override(make_config("bo105"), DYNAMIC)
    sim, tp = trim_condition(cfg, airspeed=30.0)
    act0, fs0 = sim.data.act.copy(), sim.flight_state()
    sim.step(500)
    fs = sim.flight_state()
    assert np.max(np.abs(sim.data.act - act0)) < 1e-6
    assert np.max(np.abs(np.subtract(fs.velocity_body, fs0.velocity_body))) < 2e-3
    assert np.max(np.abs(np.subtract(fs.rates, fs0.rates))) < 1e-3
    sim.close()


def test_the_autopilot_designed_with_dynamic_inflow_keeps_its_margins():
    from slung_mj.control.autopilot.design import design_point

    cfg = override(make_config("bo105"), ["airframe.main_rotor.dynamic_inflow=true", "controller=autopilot"])
    point = design_point(cfg, 0.0)
    assert set(INFLOW_STATES) <= set(point.states)  # the analysis plant carries them; the gains are zero on them
    a = point.analysis["position"]
    assert a["stable"]
    quasi = {m["loop"]: m for m in a["margins_quasi_steady"]}
    for m in a["margins"]:
        assert m["gain_margin_db"] > 6.0 and m["phase_margin_deg"] > 45.0
        # the inflow's lag costs a few degrees at this autopilot's low crossovers, not tens
        assert abs(quasi[m["loop"]]["phase_margin_deg"] - m["phase_margin_deg"]) < 10.0
    k = point.gains["position"]
    assert np.all(k[:, [point.states.index(s) for s in INFLOW_STATES]] == 0.0)
