"""Every sling kind behind the SlingModel interface passes the same checks, against statics.

hang: the load hangs in equilibrium under a fixed hook, the hook carrying its weight (and the chain's);
tension >= 0 always; trim round trip: a hover trim puts the load where the cable holds its weight with the
residuals the solver claims; linearisation: every state set the sling offers has the expected shape.
"""
from __future__ import annotations

import numpy as np
import pytest

from slung_mj import Simulator, make_config, override
from slung_mj.analysis.linearize import linearize
from slung_mj.analysis.trim import set_steady_state, trim
from slung_mj.model.sling import SLING_KINDS, SlingModel
from slung_mj.units import G0

G = G0  # standard gravity, the configuration's default
CASES = [(s, ld) for s in sorted(SLING_KINDS) for ld in ("point", "box")]


def _cfg(sling: str, load: str):
    return override(make_config("bo105"), [f"sling.kind={sling}", f"load.kind={load}", "load.mass=500kg",
                                           "sling.length=15m", "load.drag_area=0"])


@pytest.mark.parametrize(("sling", "load"), CASES)
def test_implements_the_interface(sling, load):
    sim = Simulator(_cfg(sling, load))
    assert isinstance(sim.sling, SlingModel)
    assert sim.sling.kind == sling and sim.load.kind == load


@pytest.mark.parametrize(("sling", "load"), CASES)
def test_hang_carries_the_weight(sling, load):
    """A fixed hook, the load hung by the sling's own hang(): after 0.5 s the hook carries m_L g (+ the chain's
    weight) to 0.5 %, the load has not moved more than 1 cm, and the tension was never negative."""
    sim = Simulator(_cfg(sling, load), mount="fixed", aero=False, altitude=40.0)
    sim.set_state(position=(0.0, 0.0, -40.0))
    start = np.array(sim.data.xpos[sim.load_bid])
    tensions = []
    for _ in range(int(round(0.5 / sim.timestep))):
        sim.step(1)
        tensions.append(sim.sling_tension())
    weight = (500.0 + sim.sling.mass) * G
    f_hook, _ = sim.hook_reaction()
    assert min(tensions) >= 0.0
    assert np.all(sim.segment_tensions() >= 0.0)
    assert f_hook[2] == pytest.approx(weight, rel=0.005)  # body FRD: the load pulls the hook down (+z)
    assert np.linalg.norm(sim.data.xpos[sim.load_bid] - start) < 0.01


@pytest.mark.parametrize(("sling", "load"), CASES)
def test_trim_round_trip(sling, load):
    """Hover trim: the cable is vertical, its tension is the load's weight, and re-applying the trimmed
    unknowns reproduces the trim's residual."""
    sim = Simulator(_cfg(sling, load), altitude=300.0)
    tp = trim(sim, position=(0.0, 0.0, -300.0))
    assert len(tp.sling) == sim.sling.trim_size
    assert abs(tp.cable_angle_long) < 1e-3 and abs(tp.cable_angle_lat) < 1e-3
    assert tp.tension == pytest.approx(500.0 * G, rel=0.01)
    set_steady_state(sim, tp.controls.as_tuple(), tp.phi, tp.theta, psi=tp.psi, airspeed=tp.airspeed,
                     climb_rate=tp.climb_rate, sideslip=tp.sideslip, turn_rate=tp.turn_rate, position=tp.position,
                     sling_x=tp.sling, sling_reference=tp.sling_reference)
    res = sim.sling.trim_residual(sim.data, tp.turn_rate)
    assert res.shape == (sim.sling.trim_size,)
    assert np.max(np.abs(res)) < 1e-3


@pytest.mark.parametrize(("sling", "load"), CASES)
def test_linear_state_sets(sling, load):
    """Each state set the sling offers, plus the helicopter with the load frozen, has its expected size."""
    sim = Simulator(_cfg(sling, load), altitude=300.0)
    tp = trim(sim, position=(0.0, 0.0, -300.0))
    sizes = {"helicopter": 9, "slung": 13, "full": 2 * sim.model.nv}
    for model in ("helicopter", *sim.sling.linear_models):
        lm = linearize(sim, tp, model=model, freeze_load=model == "helicopter")
        n = sizes[model]
        assert lm.A.shape == (n, n) and lm.B.shape == (n, 4)
        assert np.all(np.isfinite(lm.A)) and np.all(np.isfinite(lm.B))
    for model in {"slung", "full"} - set(sim.sling.linear_models):
        with pytest.raises(ValueError, match="model"):
            linearize(sim, tp, model=model)
