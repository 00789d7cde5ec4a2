"""Configuration validation, user airframes, and the command line (exit codes, messages, outputs)."""
from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from slung_mj import ConfigError, Simulator, hover_trim, load_airframe, make_config, override
from slung_mj.config import AIRFRAME_DIR
from slung_mj.units import G0


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "slung_mj.cli", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=300)


@pytest.mark.parametrize("assignment,words", [
    ("load.mass=-5", ["load.mass", "-5", ">= 0.1"]),
    ("load.mass=nan", ["load.mass", "finite"]),
    ("sling.length=0", ["sling.length", ">= 0.1"]),
    ("sling.kind=string", ["sling.kind", "rigid, elastic, chain"]),
    ("load.kind=piano", ["load.kind", "none, point, box"]),
    ("airframe=concorde", ["airframe", "bo105, lynx, puma"]),
    ("load.colour=red", ["load.colour", "unknown"]),
    ("sling.length=3kg", ["sling.length", "mass", "length"]),
    ("sling.segments=2.5", ["sling.segments", "whole number"]),
    ("hook.position=1,2", ["hook.position", "3"]),
])
def test_bad_configuration_names_field_value_and_range(assignment, words):
    with pytest.raises(ConfigError) as err:
        override(make_config(), [assignment])
    for w in words:
        assert w in str(err.value), (w, str(err.value))


def test_every_airframe_field_can_be_overridden_with_units():
    cfg = override(make_config(), ["airframe.main_rotor.omega=42", "airframe.mass=5000lb", "load.mass=1100lb",
                                   "hook.position=0.5,0,1m", "wind.velocity=10kt,0,0", "airframe.surfaces[2].area=1.0"])
    assert cfg.airframe.main_rotor.omega == 42
    assert cfg.airframe.mass == pytest.approx(2267.96, rel=1e-5)
    assert cfg.load.mass == pytest.approx(498.95, rel=1e-4)
    assert cfg.hook_position == (0.5, 0.0, 1.0)
    assert cfg.wind.velocity[0] == pytest.approx(5.1444, rel=1e-4)
    assert cfg.airframe.surfaces[2].area == 1.0


def test_user_airframe_toml_is_data_not_code(tmp_path):
    text = (AIRFRAME_DIR / "bo105.toml").read_text().replace('name = "bo105"', 'name = "heavy105"')
    text = text.replace("mass = 2200.0", "mass = 2500.0")
    path = tmp_path / "heavy105.toml"
    path.write_text(text)
    af = load_airframe(path)
    assert af.name == "heavy105" and af.mass == 2500.0
    sim = Simulator(override(make_config(af), ["load.kind=none"]))
    trim = hover_trim(sim)
    assert trim.thrust == pytest.approx(2500.0 * G0, rel=0.005)
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("radius = 4.91", "radius = -4.91"))
    with pytest.raises(ConfigError, match="main_rotor.radius"):
        load_airframe(bad)
    res = _cli("run", "--airframe", str(path), "--duration", "1", "--json", "--out", str(tmp_path / "runs"))
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["airframe"] == "heavy105"


def test_cli_list_and_help():
    res = _cli("list")
    assert res.returncode == 0 and any(line.startswith("hover ") for line in res.stdout.splitlines())
    for args in (["--help"], ["run", "--help"], ["list", "--help"]):
        res = _cli(*args)
        assert res.returncode == 0 and "usage" in res.stdout


def test_cli_run_json_writes_a_new_run_folder(tmp_path):
    launched = time.time()
    res = _cli("run", "--duration", "3", "--json", "--out", str(tmp_path), "--set", "sling.kind=chain",
               "--set", "sling.axial_stiffness=1e6")
    ended = time.time()
    assert res.returncode == 0, res.stderr
    s = json.loads(res.stdout)
    for key in ("status", "sim_time", "wall_time", "max_cable_angle_deg", "max_tension_N", "files"):
        assert key in s
    # the wall clock at the first physics step (the bench's start-up): after the launch, before the flight's end
    assert launched < s["flight_start_unix_s"] < ended - s["wall_time"] + 1e-3
    assert s["status"] == "ok" and abs(s["sim_time"] - 3.0) < 1e-6
    for f in s["files"]:
        assert Path(f).exists()
    names = {Path(f).name for f in s["files"]}
    assert {"trajectory.mcap", "trajectory.rrd", "summary.json"} <= names  # the main job's logs, by default
    summary = json.loads(Path(s["folder"], "summary.json").read_text())
    assert summary["sling"] == "chain"
    # a second run never touches the first
    res2 = _cli("run", "--duration", "1", "--json", "--out", str(tmp_path))
    assert json.loads(res2.stdout)["folder"] != s["folder"]


@pytest.mark.parametrize("args", [
    ["run", "--set", "load.mass=-5"],
    ["run", "--set", "sling.kind=string"],
    ["run", "--set", "nonsense"],
    ["run", "nosuchscenario"],
    ["run", "--duration", "-3"],
    ["run", "--duration", "ten"],
    ["run", "--airframe", "concorde"],
    ["frobnicate"],
])
def test_cli_bad_input_exits_2_without_traceback(args, tmp_path):
    res = _cli(*args, "--out", str(tmp_path)) if args[0] == "run" else _cli(*args)
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr and res.stderr.strip()
    assert not any(tmp_path.iterdir())  # nothing written for a rejected run


@pytest.mark.parametrize("name", sorted(__import__("slung_mj.runs.scenario", fromlist=["available"]).available()))
def test_every_scenario_runs_briefly(name, tmp_path):
    res = _cli("run", name, "--duration", "2", "--json", "--out", str(tmp_path), "--no-rrd")
    assert res.returncode == 0, res.stderr
    s = json.loads(res.stdout)
    assert s["status"] == "ok" and s["scenario"] == name


def test_airframe_assignment_applies_first():
    cfg = override(make_config(), ["airframe.main_rotor.omega=40", "airframe=lynx"])
    assert cfg.airframe.name == "lynx" and cfg.airframe.main_rotor.omega == 40.0


def test_one_element_of_a_vector_field_can_be_set():
    cfg = override(make_config(), ["hook.position=0,0,1", "hook.position[2]=5ft"])
    assert cfg.hook_position == (0.0, 0.0, 5 * 0.3048)
    # the hook's position defaults to the airframe's hook (None): one element starts from it (a sweep of
    # hook.position[2] moves the hook down, keeping the airframe's x and y)
    moved = override(make_config(), ["hook.position[2]=1"])
    assert moved.hook_position == (*make_config().airframe.hook_position[:2], 1.0)
    with pytest.raises(ConfigError, match="length"):
        override(make_config(), ["hook.position=0,0,1", "hook.position[2]=3kg"])


def _subparsers(parser):
    """Every (sub)command's parser, depth first, with its command words."""
    import argparse

    stack = [((), parser)]
    while stack:
        words, p = stack.pop()
        yield words, p
        for action in p._actions:
            if isinstance(action, argparse._SubParsersAction):
                stack.extend((words + (name,), sub) for name, sub in action.choices.items())


def test_every_command_s_help_reads_as_written():
    """argparse %-formats the help of each option but not a description: a "%%" written in a description
    would be shown doubled.  Every command's help, formatted as the user sees it, has no doubled percent and
    names no paper as "the seed"."""
    from slung_mj.cli import build_parser

    seen = 0
    for words, p in _subparsers(build_parser()):
        text = p.format_help()
        seen += 1
        assert "%%" not in text, f"slung-mj {' '.join(words)} --help shows '%%'"
        assert "the seed" not in text.lower(), f"slung-mj {' '.join(words)} --help says 'the seed'"
    assert seen >= 12  # the top level and each command
