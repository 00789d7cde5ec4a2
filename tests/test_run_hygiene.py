"""What a user sees around a run: MuJoCo's warnings counted and kept out of the working directory,
``python -m slung_mj``, run statuses and their exit codes, envelope limits from the configuration."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from slung_mj import make_config, override
from slung_mj.config import ConfigError
from slung_mj.runs.status import EXIT_CODES, RunStatus

# an elastic sling 10^4 times too stiff for a 10 ms explicit step: the tension blows up within a second
UNSTABLE = ["--set", "physics.timestep=0.01", "--set", "physics.integrator=euler",
            "--set", "sling.axial_stiffness=1e11"]


def test_mujoco_warning_counted_and_no_file_in_the_working_directory(tmp_path):
    cwd = tmp_path / "work"
    cwd.mkdir()
    out = subprocess.run([sys.executable, "-m", "slung_mj", "run", "hover", "--duration", "3s", *UNSTABLE,
                          "--no-mcap", "--no-rrd", "--out", str(tmp_path / "runs"), "--json"],
                         cwd=cwd, capture_output=True, text=True, timeout=120)
    assert out.returncode == 1, out.stderr
    summary = json.loads(out.stdout)
    assert summary["status"] == "diverged" and summary["exit_code"] == 1
    assert summary["mujoco_warnings"], summary
    assert "MuJoCo" in out.stderr and "Traceback" not in out.stderr
    assert list(cwd.iterdir()) == []  # no MUJOCO_LOG.TXT, nothing else
    (folder,) = (tmp_path / "runs").iterdir()
    saved = json.loads((folder / "summary.json").read_text())
    assert saved["mujoco_warnings"] == summary["mujoco_warnings"]


def test_python_m_is_the_cli():
    out = subprocess.run([sys.executable, "-m", "slung_mj", "list"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0
    assert {"hover", "cruise", "pickup"} <= {line.split()[0] for line in out.stdout.splitlines()}


def test_statuses_map_to_the_documented_exit_codes():
    assert {s.value: s.exit_code for s in RunStatus} == {"ok": 0, "diverged": 1, "crashed": 1, "upset": 1,
                                                          "interrupted": 130}
    assert set(EXIT_CODES) == set(RunStatus)
    assert RunStatus("upset") is RunStatus.UPSET and RunStatus.UPSET == "upset"


def test_envelope_limit_ends_the_run(tmp_path):
    """A 5 deg roll limit: the hover trims at -2.9 deg; its 1.5 deg lateral doublet at 5 s rolls it past 5 deg."""
    from slung_mj.runs.runner import run_scenario
    from slung_mj.runs.scenario import get

    res = run_scenario(get("hover"), assignments=["envelope.max_roll=5deg"], duration=12.0, out=None)
    assert res.status is RunStatus.UPSET, res.reason
    assert "envelope" in res.reason and 5.0 < res.sim_time < 12.0


def test_envelope_fields_are_checked():
    cfg = override(make_config("bo105"), ["envelope.max_pitch=30deg"])
    assert cfg.envelope.max_pitch == pytest.approx(math.radians(30))
    with pytest.raises(ConfigError, match="envelope.max_roll"):
        override(make_config("bo105"), ["envelope.max_roll=-5deg"])
