"""Energy: with the aerodynamics off and the hook fixed, the sling-load system's energy never increases
(beyond the integrator's round-off), and the elastic sling's bounce energy decays at the rate its damping
gives, 2 zeta omega_n with zeta = D (HALAS eq. 18: d = 2 D sqrt(c m_L))."""
from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from slung_mj.model import names
from tests.helpers import fixed_hook_sim


def _energy(sim) -> float:
    """MuJoCo's potential (gravity, passive springs) + kinetic energy, plus the elastic sling's spring energy
    (its tension is an actuator force, which MuJoCo's energy does not count) [J]."""
    d = sim.data
    e = float(d.energy[0] + d.energy[1])
    if sim.sling.kind == "elastic":
        dl = float(d.ten_length[0]) - sim.config.sling.length
        e += 0.5 * sim.config.sling.stiffness * dl * dl if dl > 0 else 0.0
    return e


def _rig(kind: str, *extra: str):
    sim = fixed_hook_sim(f"sling.kind={kind}", "load.kind=point", "load.mass=500", "sling.length=15", *extra)
    sim.model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    sim.forward()  # MuJoCo computes the energy in mj_forward
    return sim


def _swing(sim, angle: float) -> None:
    """Swing the sling about the hook by ``angle`` [rad] in the x-z plane, keeping its length."""
    if sim.sling.kind == "chain":
        sim.named.qpos[names.SEGMENT_BEND.format(i=0)] = (math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0)
    else:
        d = sim.data
        hook, load = d.site_xpos[sim.hook_sid].copy(), d.xpos[sim.load_bid].copy()
        r = np.linalg.norm(load - hook)
        sim.named.qpos[names.LOAD] += hook + r * np.array([math.sin(angle), 0.0, -math.cos(angle)]) - load
    sim.forward()


@pytest.mark.parametrize(("kind", "extra"), [("elastic", ()), ("rigid", ()), ("chain", ("sling.mass_per_length=1.0",))])
def test_energy_never_increases(kind, extra):
    sim = _rig(kind, *extra)
    e_eq = _energy(sim)
    _swing(sim, 0.1)
    es = [_energy(sim)]
    for _ in range(int(round(5.0 / sim.timestep))):
        sim.step(1)
        es.append(_energy(sim))
    es = np.array(es)
    swing = es[0] - e_eq  # the energy put in: about m g L (1 - cos 0.1) = 367 J
    assert 300.0 < swing < 450.0, swing
    # no step gains more than 1e-4 of it (measured: 3e-6, the integrator's round-off), and none is gained overall
    assert np.max(np.diff(es)) < 1e-4 * swing, np.max(np.diff(es))
    assert es[-1] <= es[0] + 1e-9 * abs(es[0])


def test_elastic_bounce_energy_decays_at_its_damping_rate():
    D = 0.05
    sim = _rig("elastic", f"sling.damping_ratio={D}")
    e_eq = _energy(sim)
    sim.named.qpos[names.LOAD_SLIDE.format(axis="z")] -= 0.01  # 1 cm down: bounce only
    sim.forward()
    t, e = [], []
    for _ in range(int(round(1.5 / sim.timestep))):
        sim.step(1)
        t.append(sim.time)
        e.append(_energy(sim) - e_eq)
    slope = np.polyfit(np.array(t), np.log(np.array(e)), 1)[0]
    omega = math.sqrt(sim.config.sling.stiffness / 500.0)
    assert slope == pytest.approx(-2 * D * omega, rel=0.05), (slope, -2 * D * omega)
