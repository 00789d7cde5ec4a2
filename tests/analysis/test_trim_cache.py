"""The trim cache: a trim read back is the trim solved, to the bit; an answer that is not a trim of the physics in
hand, or a damaged entry, is solved again; the command line's second start of a configuration imports no
scipy.optimize."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import astuple

import numpy as np
import pytest

from slung_mj import Simulator, make_config, override
from slung_mj.analysis import trim as trim_module
from slung_mj.analysis import trim_cache


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SLUNG_MJ_CACHE", str(tmp_path))
    return tmp_path / "trim"


def _trim(**kw):
    sim = Simulator(override(make_config("bo105"), ["load.kind=point", "load.mass=400kg"]), altitude=60.0)
    tp = trim_module.trim(sim, airspeed=15.0, position=(0.0, 0.0, -60.0), **kw)
    state = (sim.data.qpos.copy(), sim.data.qvel.copy(), sim.data.ctrl.copy())
    sim.close()
    return tp, state


def _same(a, b) -> bool:
    """Equal to the bit, NaN equal to NaN (a TrimPoint's or a state's numbers)."""
    return all(np.array_equal(np.asarray(x, dtype=float), np.asarray(y, dtype=float), equal_nan=True)
               if not isinstance(x, str) else x == y for x, y in zip(a, b, strict=True))


def _flat(tp) -> list:
    return [v for v in astuple(tp) if v is not None]


def test_a_cached_trim_is_the_solved_trim_to_the_bit_and_is_not_solved_again(cache, monkeypatch):
    solved, state = _trim()
    first, state1 = _trim(cache=True)  # solves and keeps it
    assert len(list(cache.glob("*.json"))) == 1
    assert _same(_flat(first), _flat(solved)) and _same(state1, state)

    def no_solver(*args, **kwargs):
        raise AssertionError("solved although cached")

    monkeypatch.setattr(trim_module, "_solve", no_solver)
    again, state2 = _trim(cache=True)
    assert _same(_flat(again), _flat(solved)) and _same(state2, state)


def test_a_cached_answer_that_is_not_a_trim_or_a_damaged_entry_is_solved_again(cache, caplog):
    solved, _ = _trim(cache=True)
    (entry,) = cache.glob("*.json")
    data = json.loads(entry.read_text())
    data["x"][0] += 0.01  # 0.6 deg of collective: not this physics' trim
    entry.write_text(json.dumps(data))
    again, _ = _trim(cache=True)
    assert _same(_flat(again), _flat(solved))
    assert json.loads(entry.read_text())["x"][0] == solved.controls.theta_0  # the entry mended
    entry.write_text("{not json")
    with caplog.at_level("WARNING"):
        third, _ = _trim(cache=True)
    assert "unreadable" in caplog.text and _same(_flat(third), _flat(solved))


def test_the_key_names_the_configuration_the_condition_and_the_package_s_files(monkeypatch):
    args = ({"airframe": "bo105"}, {"airspeed": 0.0}, np.zeros(6), None, 1e-10)
    k = trim_cache.key(*args)
    assert trim_cache.key({"airframe": "lynx"}, *args[1:]) != k
    assert trim_cache.key(args[0], {"airspeed": 1.0}, *args[2:]) != k
    monkeypatch.setattr(trim_cache, "source_hash", lambda: "an edited model")
    assert trim_cache.key(*args) != k


def test_the_command_line_s_second_start_imports_no_scipy_optimize(tmp_path):
    env = {**os.environ, "SLUNG_MJ_CACHE": str(tmp_path / "cache")}
    cmd = [sys.executable, "-X", "importtime", "-m", "slung_mj", "run", "--duration", "0.01", "--out",
           str(tmp_path), "--no-rrd", "--no-mcap", "--json"]
    runs = [subprocess.run(cmd, capture_output=True, text=True, env=env, check=True) for _ in range(2)]
    assert "scipy.optimize" in runs[0].stderr and "scipy.optimize" not in runs[1].stderr
    trims = [json.loads(r.stdout)["trim"] for r in runs]
    assert trims[0] == trims[1]
