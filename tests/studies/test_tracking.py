"""Mode tracking along the Thanapalan-Zhang sweeps, the per-mode movement sentences, and the documentation's
statement of the finding (regenerated here and compared with the table in docs/studies.md)."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from slung_mj.analysis.modes import Mode
from slung_mj.studies import stability
from slung_mj.studies.tracking import MOVE_THRESHOLD, describe_move, mac, movement, moves_right, track

README = Path(__file__).resolve().parents[2] / "docs" / "studies.md"  # where the finding's table is


@pytest.fixture(scope="module")
def finding():
    return stability.finding_series()


def test_readme_states_the_computed_finding(finding):
    """The table between the thanapalan-finding markers (docs/studies.md) is what the study computes now."""
    text = README.read_text()
    m = re.search(r"<!-- thanapalan-finding:begin[^>]*-->\n(.*?)\n<!-- thanapalan-finding:end -->", text, re.S)
    assert m, "docs/studies.md lost its finding markers"
    assert m.group(1).strip() == stability.finding_markdown(finding).strip()


def test_tracking_keeps_each_name_on_one_continuous_branch(finding):
    """In every 16-point sweep: the named modes are complete branches, each name on one branch only, and the
    pendulum branches oscillate at every point (a real root is never a pendulum)."""
    for s in finding:
        assert len(s.values) == 16
        branches = track(s.modes)
        complete = [b for b in branches if b.complete]
        names = [b.name for b in complete]
        assert len(names) == len(set(names)), (s.label, names)
        for want in ("longitudinal pendulum", "lateral pendulum", "phugoid"):
            assert want in names, (s.label, want, names)
        for b in complete:
            if "pendulum" in b.name and "real root" not in b.name:
                assert all(abs(m.eigenvalue.imag) > 1e-6 for m in b.modes), (s.label, b.name)


def _mode(ev, vec, name="m"):
    return Mode(name, complex(ev), 0.0, abs(ev), {}, np.asarray(vec, dtype=complex))


def test_tracking_follows_eigenvectors_through_a_crossing():
    """Two modes whose frequencies cross: by frequency order their names would swap at the crossing; by
    eigenvector (MAC) each keeps its own."""
    a, b = np.array([1.0, 0.0, 0.1]), np.array([0.0, 1.0, 0.1])
    points = []
    for k, w in enumerate(np.linspace(1.0, 2.0, 11)):
        wa, wb = w, 3.0 - w  # cross at w = 1.5
        points.append([_mode(-0.1 + 1j * wa, a, "alpha" if k == 0 else "x"),
                       _mode(-0.1 + 1j * wb, b, "beta" if k == 0 else "x")])
    for p in points[1:]:
        for m in p:
            object.__setattr__(m, "name", "alpha" if m.vector[0] else "beta")
    branches = {br.name: br for br in track(points)}
    assert all(m.vector[0] == 1.0 for m in branches["alpha"].modes)
    assert all(m.vector[1] == 1.0 for m in branches["beta"].modes)
    assert mac(a, a) == pytest.approx(1.0) and mac(a, b) < 0.02


def test_a_real_root_is_never_named_a_pendulum():
    points = [[_mode(-0.5, [0.0, 1.0], "longitudinal pendulum")], [_mode(-0.6, [0.0, 1.0], "longitudinal pendulum")]]
    (br,) = track(points)
    assert br.name == "longitudinal pendulum (real root)"


@pytest.mark.parametrize("re0, re1, sentence, right", [
    (-0.10, +0.02, "crosses into the right half-plane", True),
    (+0.02, -0.10, "crosses out of the right half-plane", False),
    (-0.10, -0.05, "moves towards the right half-plane", True),
    (-0.05, -0.10, "moves away from the right half-plane", False),
    (+0.245, +0.241, "stays unstable, in the right half-plane", False),
    (-0.050, -0.052, "stays stable", False),
    # unstable at both ends: the phugoid that moves left stays in the right half-plane, and the text says so
    (+0.30, +0.20, "moves left and stays unstable", False),
    (+0.20, +0.30, "moves further into the right half-plane", True),
])
def test_movement_sentences_only_where_true(re0, re1, sentence, right):
    """Each sentence appears only under its condition: a sign change, |dRe| > the threshold, or neither."""
    text = describe_move(re0, re1)
    assert text.startswith(sentence), text
    assert moves_right(re0, re1) is right
    others = ("crosses into", "crosses out of", "moves towards", "moves away from", "moves left", "moves further",
              "stays")
    assert sum(text.startswith(o) for o in others) == 1
    assert abs(re1 - re0) <= MOVE_THRESHOLD or not text.startswith("stays")


def test_movement_table_signs():
    points = [[_mode(-0.2 + 1.0j, [1, 0])], [_mode(-0.1 + 1.2j, [1, 0])]]
    (row,) = movement(track(points))
    assert row["d_re"] == pytest.approx(0.1) and row["d_frequency"] > 0 and row["moves_right"]


def test_frozen_rotor_pendulum_damping_is_zero_not_minus_one():
    """With the rotor and airframe loads frozen, a point load in hover has no damping at all: the comparison
    reports zero, from an oscillatory pendulum (no real root stands in for it)."""
    lynx = stability.override(stability.make_config("lynx"), list(stability.DEFAULT_LOAD))
    z = stability._frozen_pendulum_damping(lynx, "load.mass", 907.0, 0.0, ["sling.length=6.096"])
    assert z == pytest.approx(0.0, abs=1e-3)


def test_decoupled_sweep_separates_the_axes():
    lynx = stability.override(stability.make_config("lynx"), list(stability.DEFAULT_LOAD))
    s = stability.sweep(lynx, "load.mass", [300.0], decoupled=True, extra=["sling.length=4.572"])
    names = [m.name for m in s.modes[0]]
    assert "longitudinal pendulum" in names and "lateral pendulum" in names
    with pytest.raises(stability.ConfigError, match="decoupled"):
        stability.sweep(lynx, "load.mass", [300.0], decoupled=True, model="full")
