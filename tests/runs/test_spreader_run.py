"""The twin-lift-spreader scenario (two Bo105s, 1,500 kg under a 20 m spreader bar) flown by the coordinated
autopilot: its track, its plumb ropes, the towing of the bar and the load in the cruise, its summary and its
lines in the logs."""
from __future__ import annotations

import math

import numpy as np
import pytest

from slung_mj.io.mcap_log import read_record
from slung_mj.runs.runner import Outputs, run_scenario
from slung_mj.runs.scenario import get
from slung_mj.runs.start import scenario_config
from slung_mj.units import KNOT
from tests.helpers import assert_formation_ends_on_track

NAMES = ("helicopter_1", "helicopter_2")


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    """The whole of twin-lift-spreader (130 s), its MCAP written (the other files are the twin-lift-hover's)."""
    out = tmp_path_factory.mktemp("spreader")
    outputs = Outputs(csv=False, rrd=False, writer_process=False)
    return run_scenario(get("twin-lift-spreader"), out=out, outputs=outputs, progress=False)


def test_it_flies_the_track_with_the_formation_kept(flown):
    """To 40 kt, the 90 deg right turn and the stop: the run ends ok, heading east within 1 deg, the formation's
    middle within 1.5 m of the track's end, each helicopter within its installed power; the bar holds the
    helicopters apart: they never close to within 95 % of their 20 m (the two ropes to one load of
    twin-lift-transport let them close to 90 %)."""
    assert_formation_ends_on_track(flown, get("twin-lift-spreader"), NAMES, 90.0)
    assert flown.summary["min_separation_m"] > 0.95 * 20.0


def test_at_the_start_the_ropes_hang_plumb_and_the_line_holds_the_load(flown):
    """The logged lines (each rope, the load's line, the bar lug to lug): both ropes within 0.05 deg of the
    vertical, each holding half the bar and the load (within 0.5 %); the bar 20 m between its lugs and level;
    the line's largest tension over the run at least the load's weight."""
    cfg = scenario_config(get("twin-lift-spreader"), [])
    a = flown.load_arrays()
    lines = a["line_points"][0].reshape(4, 2, 3)
    g = cfg.environment.gravity
    for k, n in enumerate(NAMES):
        top, bottom = lines[k]
        assert math.degrees(math.acos((bottom[2] - top[2]) / np.linalg.norm(bottom - top))) < 0.05
        assert a[f"{n}.tension"][0] == pytest.approx((cfg.load.mass + cfg.rig.spreader_bar.mass) * g / 2, rel=5e-3)
    lug1, lug2 = lines[3]
    assert np.linalg.norm(lug1 - lug2) == pytest.approx(20.0, abs=1e-6)
    assert abs(lug1[2] - lug2[2]) < 1e-3
    assert flown.summary["max_tension_load_line_N"] >= cfg.load.mass * g
    assert flown.summary["spreader_bar_m"] == 20.0


def test_in_the_cruise_the_ropes_tow_the_bar_and_the_load_against_their_drag(flown):
    """Newton's second law along the track in the 40 kt cruise north (33-44 s), for the bar and the load
    together: the ropes' recorded tensions along their recorded directions, less the load's drag
    1/2 rho V^2 S C_D and the bar's cross-flow drag 1/2 rho V^2 d l C_D (broadside, abreast), equal the two
    masses times the load's recorded acceleration, within 3 % of the drag (mean over the window; the bar moves
    with the load but for its small swing)."""
    cfg = scenario_config(get("twin-lift-spreader"), [])
    a = flown.load_arrays()
    t = a["t"]
    lines = a["line_points"].reshape(len(t), 4, 2, 3)
    forward = sum(a[f"{n}.tension"] * (lines[:, k, 0, 0] - lines[:, k, 1, 0])
                  / np.linalg.norm(lines[:, k, 0] - lines[:, k, 1], axis=1) for k, n in enumerate(NAMES))
    v = np.hypot(a["load_vx"], a["load_vy"])
    bar = cfg.rig.spreader_bar
    q = 0.5 * cfg.environment.air_density * v * v
    drag = q * (cfg.load.reference_area * cfg.load.cd0 + bar.diameter * bar.length * bar.cd)
    ma = (cfg.load.mass + bar.mass) * np.gradient(a["load_vx"], t)
    w = (t > 33.0) & (t < 44.0)
    assert np.all(np.abs(v[w] - 40 * KNOT) < 1.5 * KNOT)
    assert np.mean(forward[w] - drag[w]) == pytest.approx(np.mean(ma[w]), abs=0.03 * np.mean(drag[w]))


def test_its_mcap_holds_each_helicopter_and_every_line(flown):
    """The MCAP reads back as a formation's record: each helicopter's columns under its name and four lines a
    row (two ropes, the load's line, the bar)."""
    rec, _ = read_record(flown.folder / "trajectory.mcap")
    assert {f"{n}.tension" for n in NAMES} <= set(rec)
    assert rec["line_points"].shape[1] == 4 * 2 * 3
