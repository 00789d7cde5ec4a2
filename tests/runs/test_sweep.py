"""Sweeps: case generation, one code path serially, on a process pool and on a Dask cluster (bit-identical
per case, rows in input order), failures recorded, and resume."""
from __future__ import annotations

import numpy as np
import pytest

from slung_mj.config import make_config
from slung_mj.io.record import load_npz
from slung_mj.runs.sweep import SweepCase, grid, latin_hypercube, make_cases, run_sweep

GRID = ["load.mass=200kg:700kg:3", "seed=0:1"]  # 6 cases


def _cases():
    return make_cases(make_config(), GRID)


def _comparable(rows):
    return [{k: v for k, v in r.items() if k not in ("realtime_factor", "run")} for r in rows]


def _trajectories(rows):
    return [load_npz(__import__("pathlib").Path(r["run"]) / "trajectory.npz")[0]["qpos"] for r in rows]


def test_grid_and_latin_hypercube():
    cfg = make_config()
    g = grid(cfg, ["load.mass=100kg:300kg:3", "sling.length=10m:20m:2"])
    assert len(g) == 6 and g[0] == {"load.mass": 100.0, "sling.length": 10.0}
    assert grid(cfg, ["seed=3:5"]) == [{"seed": 3.0}, {"seed": 4.0}, {"seed": 5.0}]
    s = latin_hypercube(cfg, ["load.mass=100:500", "sling.length=10:20"], 10, seed=1)
    for key, lo, hi in (("load.mass", 100, 500), ("sling.length", 10, 20)):
        x = np.array([p[key] for p in s])
        strata = np.floor((x - lo) / (hi - lo) * 10).astype(int)
        assert sorted(strata) == list(range(10))  # one sample in each tenth: a Latin hypercube
    assert latin_hypercube(cfg, ["load.mass=100:500"], 4, seed=1) == latin_hypercube(cfg, ["load.mass=100:500"], 4,
                                                                                        seed=1)
    assert SweepCase(0, {"seed": 2.0, "load.mass": 300.0}).assignments == ["seed=2", "load.mass=300.0"]


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    return run_sweep("hover", _cases(), tmp_path_factory.mktemp("serial"), duration=1.0)


def test_process_pool_equals_serial(serial, tmp_path):
    rows = run_sweep("hover", _cases(), tmp_path, duration=1.0, workers=2)
    assert [r["case"] for r in rows] == list(range(6))
    assert _comparable(rows) == _comparable(serial)
    for a, b in zip(_trajectories(rows), _trajectories(serial), strict=True):
        assert np.array_equal(a, b)
    assert (tmp_path / "sweep.csv").read_text().count("\n") == 7


def test_dask_cluster_equals_serial(serial, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        rows = run_sweep("hover", _cases(), tmp_path, duration=1.0, client=client)
    assert _comparable(rows) == _comparable(serial)
    for a, b in zip(_trajectories(rows), _trajectories(serial), strict=True):
        assert np.array_equal(a, b)


def test_resume_skips_finished_cases(tmp_path):
    cases = _cases()
    done = []

    def stop_after_three(n):  # Ctrl-C after the third case: a sweep stopped half-way
        done.append(n)
        if len(done) == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep("hover", cases, tmp_path, duration=1.0, progress=stop_after_three)
    before = {p.parent.parent.name: p for p in tmp_path.glob("case-*/*/summary.json")}
    assert sorted(before) == ["case-0000", "case-0001", "case-0002"] and not (tmp_path / "sweep.csv").exists()
    rows = run_sweep("hover", cases, tmp_path, duration=1.0, resume=True)
    for r in rows[:3]:
        assert __import__("pathlib").Path(r["run"]) / "summary.json" == before[f"case-{r['case']:04d}"]  # kept
        assert len(list((tmp_path / f"case-{r['case']:04d}").glob("*/summary.json"))) == 1
    assert all(r["status"] == "ok" for r in rows)


def test_a_failed_case_is_recorded_and_the_sweep_goes_on(tmp_path):
    cases = [SweepCase(0, {"load.mass": 300.0}), SweepCase(1, {"load.mass": -5.0}), SweepCase(2, {"load.mass": 400.0})]
    rows = run_sweep("hover", cases, tmp_path, duration=0.5)
    assert [r["status"] for r in rows] == ["ok", "failed", "ok"]
    assert "load.mass" in rows[1]["reason"]


def test_the_parquet_table_equals_the_csv_table(serial, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    folder = __import__("pathlib").Path(serial[0]["run"]).parents[1]
    table = pq.read_table(folder / "sweep.parquet").to_pylist()
    assert [r["case"] for r in table] == list(range(6))
    for row, want in zip(table, serial, strict=True):
        assert row["status"] == want["status"] and row["load.mass"] == want["load.mass"]
        assert row["max_cable_angle_deg"] == pytest.approx(want["max_cable_angle_deg"], rel=1e-12, nan_ok=True)


def test_a_killed_sweep_resumes_without_redoing_finished_cases(tmp_path):
    """SIGKILL to ``slung-mj sweep`` after two cases, then ``--resume``: the two finished cases keep their run
    folders, the one cut off is run again, the rest are run, every case ends ok."""
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    out = tmp_path / "sw"
    cmd = [sys.executable, "-m", "slung_mj", "sweep", "hover", "--grid", "load.mass=200kg:700kg:6", "--duration",
           "8", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while len(list(out.glob("case-*/*/summary.json"))) < 2:
            assert proc.poll() is None, "the sweep ended before it could be killed"
            assert time.monotonic() < deadline
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(30)
    finished = {p.parent.parent.name: p.parent for p in out.glob("case-*/*/summary.json")}
    assert 2 <= len(finished) < 6 and not (out / "sweep.csv").exists()
    done = subprocess.run([*cmd, "--resume", "--json"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    import json

    rows = json.loads(done.stdout)
    assert [r["status"] for r in rows] == ["ok"] * 6
    for r in rows:
        case = f"case-{r['case']:04d}"
        runs = [p for p in (out / case).iterdir() if (p / "summary.json").exists()]
        if case in finished:
            assert Path(r["run"]) == finished[case] and runs == [finished[case]]  # not run again
        else:
            assert len(runs) == 1
