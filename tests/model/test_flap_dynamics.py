"""The first-order tip-path-plane dynamics (``airframe.main_rotor.flap_dynamics``) against their source.

* The isolated rotor's flapping mode in hover (the disc's two states alone, the aircraft held still): Chen's
  first-order equations (NASA TM 78575, 1979), ``[[1, 16/gamma], [-16/gamma, 1]] db/dpsi = -K b`` with the
  centre-spring rotor's ``K = [[S_beta, 1], [-1, S_beta]]`` in hover, have the eigenvalues
  ``-Omega (S_beta + i) / (1 + 16 i / gamma)`` and its conjugate, written here from the airframe data.
* At rest the states are the quasi-steady flapping: the trim does not move.
* The linearisation with the flapping and inflow states against MuJoCo's ``mjd_transitionFD``, mode by mode, and
  the autopilot's margins with both: kept by feeding back the disc's tilt, lost in the cyclic loops without.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from slung_mj.analysis.linearize import FLAP_STATES, INFLOW_STATES, linearize
from slung_mj.analysis.trim import trim_condition
from slung_mj.config import make_config, override
from slung_mj.model.sim import Simulator
from tests.helpers import assert_eigenvalues_match_transition

FLAP = ["airframe.main_rotor.flap_dynamics=true", "load.kind=none"]
BOTH = [*FLAP, "airframe.main_rotor.dynamic_inflow=true"]


@pytest.mark.parametrize("airframe", ["bo105", "lynx", "puma"])
def test_isolated_rotor_flapping_mode_in_hover_is_chen_s(airframe):
    cfg = override(make_config(airframe), [*FLAP, "airframe.main_rotor.ground_effect=false"])
    sim = Simulator(cfg, mount="fixed", altitude=2000.0)
    sim.set_controls([math.radians(10.0), 0.0, 0.0, 0.0], check=False)
    sim.forward_steady_inflow()
    d = sim.data
    act0 = d.act.copy()
    jac = np.zeros((2, 2))
    for j in range(2):  # the rates' Jacobian in the disc's tilts, central differences
        rates = []
        for sign in (1.0, -1.0):
            d.act[:] = act0
            d.act[j] += sign * 1e-6
            sim.forward()
            rates.append(d.act_dot[:2].copy())
        jac[:, j] = (rates[0] - rates[1]) / 2e-6
    mr = cfg.airframe.main_rotor
    gamma = mr.lock_number(cfg.environment.air_density)
    s_beta = 8.0 * (mr.flap_frequency_ratio_sq - 1.0) / gamma
    lam = -mr.omega * (s_beta + 1j) / (1.0 + 16j / gamma)
    got = sorted(np.linalg.eigvals(jac), key=lambda z: z.imag)
    np.testing.assert_allclose(got, [lam.conjugate(), lam] if lam.imag > 0 else [lam, lam.conjugate()], rtol=1e-4)
    # about 16 / (gamma Omega): the disc follows the shaft within a tenth of a second
    assert 0.03 < -1.0 / lam.real < 0.15
    sim.close()


def test_at_rest_the_flapping_states_are_the_quasi_steady_flapping():
    quasi = trim_condition(override(make_config("bo105"), ["load.kind=none"]), airspeed=30.0)
    flap = trim_condition(override(make_config("bo105"), FLAP), airspeed=30.0)
    try:
        assert flap[1].controls.as_tuple() == pytest.approx(quasi[1].controls.as_tuple(), abs=1e-9)
        rs = flap[0].rotor_state()
        assert tuple(flap[0].data.act) == pytest.approx((rs.beta_1c, rs.beta_1s), abs=1e-12)
        assert (rs.beta_1c, rs.beta_1s) == pytest.approx((quasi[0].rotor_state().beta_1c,
                                                          quasi[0].rotor_state().beta_1s), abs=1e-9)
    finally:
        quasi[0].close()
        flap[0].close()


@pytest.mark.parametrize("airspeed", [0.0, 30.0])
def test_linearisation_with_flapping_and_inflow_states_matches_mjd_transitionFD(airspeed):
    cfg = override(make_config("bo105"), [*BOTH, "physics.timestep=0.0002"])
    sim, tp = trim_condition(cfg, airspeed=airspeed)
    lm = linearize(sim, tp, model="full")
    assert lm.states[-5:] == INFLOW_STATES + FLAP_STATES
    m, d = sim.model, sim.data
    a = np.zeros((2 * m.nv + m.na, 2 * m.nv + m.na))
    mujoco.mjd_transitionFD(m, d, 1e-6, 1, a, None, None, None)
    assert_eigenvalues_match_transition(np.linalg.eigvals(lm.A), a, m.opt.timestep)
    sim.close()


def test_the_body_flap_roll_mode_of_the_bo105():
    # the hingeless rotor's disc and the fuselage roll together: the roll subsidence becomes an oscillation near
    # the disc's own frequency (Tischler's identified Bo105 models put this coupled mode at 12-15 rad/s)
    sim, tp = trim_condition(override(make_config("bo105"), FLAP), airspeed=0.0)
    modes = linearize(sim, tp).modes()
    sim.close()
    assert "roll subsidence" not in [m.name for m in modes]
    fast = [m for m in modes if m.frequency > 8.0]
    assert any(10.0 < m.frequency < 16.0 and 0.3 < m.damping < 0.8 for m in fast), \
        [(m.name, m.frequency, m.damping) for m in fast]


def test_the_autopilot_with_flapping_and_inflow_keeps_its_margins_by_feeding_back_the_disc():
    from slung_mj.control.autopilot import design

    cfg = override(make_config("bo105"), ["airframe.main_rotor.dynamic_inflow=true",
                                          "airframe.main_rotor.flap_dynamics=true", "controller=autopilot"])
    point = design.design_point(cfg, 20.0)
    a = point.analysis["position"]
    assert a["stable"] and a["min_damping"] >= 0.15
    for m in a["margins"]:
        assert m["gain_margin_db"] > 6.0 and m["phase_margin_deg"] > 45.0
    k = point.gains["position"]
    assert np.all(k[:, [point.states.index(s) for s in INFLOW_STATES]] == 0.0)  # the inflow is not measured
    assert np.max(np.abs(k[1:3, [point.states.index(s) for s in FLAP_STATES]])) > 0.1  # the disc's tilt is
    assert point.trim_flap != (0.0, 0.0)


def test_gains_designed_without_the_disc_lose_the_cyclic_loops_phase():
    # why the disc's tilt is fed back: the quasi-steady design, closed on the plant with the disc's lag (about
    # 0.07 s, near the cyclic loops' crossover), loses tens of degrees of phase there and little elsewhere
    from slung_mj.control.autopilot import design

    cfg = override(make_config("bo105"), ["airframe.main_rotor.flap_dynamics=true", "controller=autopilot"])
    dcfg = design.design_config(cfg)
    lm, _, length = design._linear(dcfg, 0.0, freeze_load=False)
    tau, hook = cfg.autopilot.actuator_lag, dcfg.hook_position
    full = design.augment(lm, "position", tau, hook, length)
    quasi = design.augment(lm.quasi_steady(), "position", tau, hook, length)
    k = design.lqr(quasi, 0.0, "position")
    with_lag = {m["loop"]: m["phase_margin_deg"]
                for m in design.analyse(full, design.expand(k, quasi.states, full.states))["margins"]}
    without = {m["loop"]: m["phase_margin_deg"] for m in design.loop_margins(quasi, k)}
    cost = {n: without[n] - with_lag[n] for n in without}
    assert cost["theta_1s"] > 20.0 and cost["theta_1c"] > 20.0
    assert abs(cost["theta_0"]) < 10.0 and abs(cost["theta_0t"]) < 10.0
