"""Determinism: the same configuration gives bit-identical results, in one process or two, interleaved
with other simulators or not; the MCAP message payloads repeat exactly (wall-clock metadata aside)."""
from __future__ import annotations

import numpy as np

from slung_mj import Simulator, hover_trim, make_config, override


def _trimmed(*sets):
    sim = Simulator(override(make_config("bo105"), list(sets)), altitude=40.0)
    tp = hover_trim(sim, position=(0.0, 0.0, -40.0))
    sim.set_controls(tp.controls.as_tuple())
    return sim


def _doublet(sim, k):
    c = list(sim.controls.as_tuple())
    c[2] += 0.02 if 100 <= k < 200 else 0.0  # a lateral cyclic pulse: the load swings
    sim.set_controls(c)


def test_interleaved_simulators_match_separate_runs():
    n = 600
    alone = _trimmed("sling.kind=elastic", "load.kind=point")
    base = alone.controls.as_tuple()
    ref = []
    for k in range(n):
        alone.set_controls(base)
        _doublet(alone, k)
        alone.step(1)
        ref.append(alone.data.qpos.copy())
    a = _trimmed("sling.kind=elastic", "load.kind=point")
    b = _trimmed("sling.kind=chain", "load.kind=box")  # another model in the same process, stepped in between
    got = []
    for k in range(n):
        a.set_controls(base)
        _doublet(a, k)
        a.step(1)
        b.step(3)
        got.append(a.data.qpos.copy())
    np.testing.assert_array_equal(np.array(got), np.array(ref))


def test_mcap_payloads_repeat_exactly(tmp_path):
    """Every message the same, its time counted from its run's start (the log times are wall-clock times)."""
    from slung_mj.runs.runner import Outputs, run_scenario
    from slung_mj.runs.scenario import get
    from tests.helpers import relative_messages

    payloads = []
    for i in range(2):
        res = run_scenario(get("hover"), duration=3.0, out=tmp_path / str(i), outputs=Outputs(rrd=False))
        payloads.append(relative_messages(res.folder / "trajectory.mcap"))
    assert len(payloads[0]) > 100
    assert payloads[0] == payloads[1]
