"""Every airframe x sling x load compiles, steps 10 s with random controls and raises no MuJoCo warning;
(the random controls stay inside the travel and about trim, so that the unstable, uncontrolled aircraft
is still airborne after 10 s: ground impacts are tested on their own in test_ground_contact.py);
identical inputs give a bit-identical trajectory."""
from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from slung_mj import Simulator, hover_trim, make_config, override
from slung_mj.runs.runner import run_scenario
from slung_mj.runs.scenario import get

COMBOS = list(itertools.product(["bo105", "lynx", "puma"], ["rigid", "elastic", "chain"], ["none", "point", "box"]))


@pytest.mark.parametrize("airframe,sling,load", COMBOS)
def test_combination_steps_without_warnings(airframe, sling, load):
    cfg = override(make_config(airframe), [f"sling.kind={sling}", f"load.kind={load}", "seed=7"])
    sim = Simulator(cfg, altitude=300.0)
    trim = np.array(hover_trim(sim, position=(0, 0, -300.0)).controls.as_tuple())
    rng = np.random.default_rng(cfg.seed)
    lo, hi = np.array(sim.control_min), np.array(sim.control_max)
    n_hold = int(round(0.5 / sim.timestep))
    for _ in range(20):  # 10 s: a new random setting every 0.5 s, trim +- 15 % of the travel, inside the limits
        c = np.clip(trim + rng.uniform(-0.15, 0.15, 4) * (hi - lo), lo, hi)
        sim.set_controls(c, check=False)
        sim.step(n_hold)
    warnings = {mujoco.mjtWarning(i).name: int(sim.data.warning[i].number) for i in range(len(sim.data.warning))
                if sim.data.warning[i].number}
    assert not warnings, warnings
    assert np.all(np.isfinite(sim.data.qpos)) and np.all(np.isfinite(sim.data.qvel))


def test_rerun_is_bit_identical():
    sc = get("hover")
    a = run_scenario(sc, duration=8.0, out=None, progress=False).arrays
    b = run_scenario(sc, duration=8.0, out=None, progress=False).arrays
    assert a.keys() == b.keys()
    for k in a:
        assert np.array_equal(a[k], b[k], equal_nan=True), k
