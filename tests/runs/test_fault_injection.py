"""Fault injection: each part of a run fails in turn (the flight, the log writer process, a sink), and the
run folder is left consistent: a ``summary.json`` whose status and row count agree with every file in it,
the MCAP finished (its footer written), the NPZ assembled."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from slung_mj.control import HoverStabiliser, control_sensitivity
from slung_mj.io import writer as writer_mod
from slung_mj.io.mcap_log import read_record
from slung_mj.io.record import load_npz
from slung_mj.runs import runner, scenario

HOVER = scenario.get("hover")


def rows_in_files(folder: Path) -> dict[str, int]:
    """Rows each log file of a run folder holds; the MCAP must be finished (a summary section and footer)."""
    from mcap.reader import make_reader

    out = {}
    with open(folder / "trajectory.csv") as fh:
        out["csv"] = sum(1 for _ in fh) - 1
    out["npz"] = len(load_npz(folder / "trajectory.npz")[0]["t"])
    with open(folder / "trajectory.mcap", "rb") as fh:
        assert make_reader(fh).get_summary() is not None, "the MCAP has no summary: not finished"
    out["mcap"] = len(read_record(folder / "trajectory.mcap")[0]["t"])
    assert (folder / "trajectory.rrd").stat().st_size > 0 and not (folder / "trajectory.rrd.part").exists()
    return out


def assert_consistent(folder: Path, status: str) -> dict:
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["status"] == status, summary["reason"]
    rows = rows_in_files(folder)
    assert set(rows.values()) == {summary["rows"]}, (rows, summary["rows"])
    assert not list(folder.glob("*.parts")) and not list(folder.glob("*.part")), sorted(folder.iterdir())
    return summary


def stabiliser_then(fault_at: float, fault):
    """A controller factory: the hover stabiliser, which calls ``fault()`` once at ``fault_at`` s."""
    def factory(sim, trim, cfg):
        stab = HoverStabiliser(control_sensitivity(sim), gravity=cfg.environment.gravity)

        class Faulty:
            fired = False

            def update(self, t, state, ref):
                if t >= fault_at and not self.fired:
                    self.fired = True
                    fault()
                return stab.update(t, state, ref)
        return Faulty()
    return factory


def test_killed_log_writer_leaves_files_that_agree(tmp_path, monkeypatch):
    started = []
    start = writer_mod.WriterProcess.start.__func__

    def spy(cls, preload=()):
        w = start(cls, preload)
        started.append(w)
        return w
    monkeypatch.setattr(runner.WriterProcess, "start", classmethod(spy))
    res = runner.run_scenario(HOVER, duration=8.0, out=tmp_path, keep_arrays=False,
                              controller=stabiliser_then(4.0, lambda: os.kill(started[0]._proc.pid, signal.SIGKILL)))
    assert res.status == "failed" and "log writer process ended" in res.reason
    summary = assert_consistent(res.folder, "failed")
    # the files hold whole blocks written before the kill; the run computed more rows than that
    assert 0 < summary["rows"] <= 201 < summary["rows"] + summary["rows_lost"]
    arrays = load_npz(res.folder / "trajectory.npz")[0]
    assert summary["sim_time"] == pytest.approx(arrays["t"][-1])


@pytest.mark.parametrize("sink", ["CsvSink", "McapSink", "RerunSink", "NpzSink"])
@pytest.mark.parametrize("writer_process", [True, False])
def test_sink_that_breaks_mid_run(tmp_path, monkeypatch, writer_process, sink):
    """Each sink in turn raising a non-OSError part-way through a block (the sinks before it have that block,
    those after it have not): the error reaches the caller, and the folder's files agree on the blocks every
    sink wrote."""
    from tests.helpers import GOOD_BLOCKS

    specs = runner._sink_specs

    def faulty_specs(*args, **kwargs):
        out = specs(*args, **kwargs)
        return [(f"tests.helpers:Failing{sink}", a, k) if n.endswith(f":{sink}") else (n, a, k) for n, a, k in out]
    monkeypatch.setattr(runner, "_sink_specs", faulty_specs)
    with pytest.raises(RuntimeError, match=f"injected Failing{sink} fault"):
        runner.run_scenario(HOVER, duration=6.0, out=tmp_path, keep_arrays=False,
                            outputs=runner.Outputs(writer_process=writer_process))
    (folder,) = tmp_path.iterdir()
    summary = assert_consistent(folder, "failed")
    assert summary["rows"] == 50 * GOOD_BLOCKS
    assert f"RuntimeError: injected Failing{sink} fault" in summary["reason"]


def test_exception_in_the_flight_writes_a_failed_summary(tmp_path):
    def fault():
        raise ZeroDivisionError("injected controller fault")
    with pytest.raises(ZeroDivisionError):
        runner.run_scenario(HOVER, duration=4.0, out=tmp_path, keep_arrays=False,
                            controller=stabiliser_then(2.0, fault))
    (folder,) = tmp_path.iterdir()
    summary = assert_consistent(folder, "failed")
    assert summary["reason"] == "ZeroDivisionError: injected controller fault"
    assert summary["end"]["quantity"] == "exception"
    assert summary["rows"] == 100  # t = 0 to 1.98 s at 50 Hz: the failing tick's row was not recorded


def test_exception_between_the_sinks_of_one_process(tmp_path):
    """In-process sinks: the fault comes while the sinks are written between the steps."""
    def fault():
        raise ValueError("injected fault")
    with pytest.raises(ValueError):
        runner.run_scenario(HOVER, duration=3.0, out=tmp_path, keep_arrays=False,
                            outputs=runner.Outputs(writer_process=False), controller=stabiliser_then(1.5, fault))
    (folder,) = tmp_path.iterdir()
    assert_consistent(folder, "failed")


def test_calm_turbulence_is_calm_air(tmp_path):
    """Dryden turbulence of zero intensity is calm air (it ended in LinAlgError, without a summary): the same
    trajectory to the bit as no turbulence."""
    calm = runner.run_scenario(HOVER, duration=2.0, out=None,
                               assignments=["wind.turbulence=dryden", "wind.speed_20ft=0"])
    none = runner.run_scenario(HOVER, duration=2.0, out=None)
    assert calm.status == none.status == "ok"
    for k in ("x", "y", "z", "tension", "theta_0"):
        assert (calm.arrays[k] == none.arrays[k]).all(), k


@pytest.mark.parametrize("sig, code", [(signal.SIGHUP, 129), (signal.SIGTERM, 143)])
def test_hangup_and_terminate_close_the_run(tmp_path, sig, code):
    """A closed terminal (SIGHUP) ends a run as SIGTERM does: status interrupted, the files closed and
    agreeing, exit 128 + the signal's number."""
    from tests.helpers import start_run

    proc = start_run(tmp_path)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == code, err
    (folder,) = tmp_path.iterdir()
    summary = assert_consistent(folder, "interrupted")
    assert summary["signal"] == signal.Signals(sig).name


def test_non_finite_state_is_a_one_line_reason_not_a_crash(tmp_path):
    """A load drag that overflows in a wind (the compiled callback read outside a table on it: exit 139): the
    trim fails with one line that says a residual is not finite, exit 1, no traceback."""
    proc = subprocess.run([sys.executable, "-m", "slung_mj", "run", "--duration", "2s", "--out", str(tmp_path),
                           "--set", "load.drag_area=1e308", "--set", "wind.velocity=5,0,0"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 1, proc.stderr
    (line,) = [s for s in proc.stderr.splitlines() if s.startswith("slung-mj:")]
    assert "not finite" in line and "Traceback" not in proc.stderr
