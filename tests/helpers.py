"""The tests' shared helpers, in one module (``from tests.helpers import ...``: the tests are a package rooted at
the repository, and the log writer process, which gets the test run's ``sys.path``, imports the failing sinks
from here as ``tests.helpers``):

* physics rigs and measurements: :func:`fixed_hook_sim`, :func:`record`, :func:`measure_period`;
* a command-line run to interrupt (:func:`start_run`);
* sinks that fail on purpose, for the fault-injection tests (``helpers:FailingCsvSink``, ...);
* MCAP messages with their times counted from the run's start (:func:`relative_messages`): the log times
  (and the /tf and /scene timestamps) are the wall clock at the start plus the sim time, so two runs of the
  same flight agree only once each is counted from its own start.
"""
from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

from slung_mj import Simulator, make_config, override
from slung_mj.io.mcap_log import McapSink, _iter_messages, read_metadata
from slung_mj.io.record import CsvSink, NpzSink
from slung_mj.io.rerun_log import RerunSink

# ------------------------------------------------------------------------------------- physics rigs


def measure_period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean period [s] from the upward zero crossings of x - mean(x), linearly interpolated."""
    y = x - np.mean(x)
    idx = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    if len(idx) < 3:
        raise AssertionError(f"only {len(idx)} upward zero crossings: no oscillation to measure")
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return float(np.mean(np.diff(tc)))


def fixed_hook_sim(*assignments, mount="fixed"):
    """A simulator with the helicopter welded to the world (or translating) and no aerodynamics on it."""
    cfg = override(make_config("bo105"), ["load.drag_area=0", *assignments])
    sim = Simulator(cfg, mount=mount, aero=False, altitude=40.0)
    sim.set_state(position=(0.0, 0.0, -40.0))
    return sim


def record(sim: Simulator, duration: float, fn, every: int = 1):
    """Step ``sim`` for ``duration`` s, returning (t, values) with values = fn(sim) after each ``every`` steps."""
    n = int(round(duration / sim.timestep))
    ts, vs = [], []
    for k in range(n):
        sim.step(1)
        if k % every == 0:
            ts.append(sim.time)
            vs.append(fn(sim))
    return np.array(ts), np.array(vs)


# ----------------------------------------------------------------------------- a run to interrupt


def start_run(out, *args: str, csv_bytes: int = 50_000, wait: float = 120.0) -> subprocess.Popen:
    """``slung-mj run`` of 600 s in a child process writing under ``out``, returned once its CSV holds
    ``csv_bytes`` (rows are being written: a signal now interrupts a flight, not the start-up)."""
    proc = subprocess.Popen([sys.executable, "-m", "slung_mj", "run", "--duration", "600s", *args, "--out",
                             str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + wait
    while time.monotonic() < deadline:
        csvs = list(Path(out).glob("*/trajectory.csv"))
        if csvs and csvs[0].stat().st_size > csv_bytes:
            break
        time.sleep(0.2)
    return proc


# ------------------------------------------------------------------------------- sinks that fail


#: blocks a failing sink writes before it raises
GOOD_BLOCKS = 3


class _FailsOnFourthBlock:
    """A sink whose encoder breaks (a bug, not a full disk) on its fourth block."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._injected_blocks = 0

    def write_block(self, rows, columns):
        if self._injected_blocks == GOOD_BLOCKS:
            raise RuntimeError(f"injected {type(self).__name__} fault")
        self._injected_blocks += 1
        super().write_block(rows, columns)


class FailingCsvSink(_FailsOnFourthBlock, CsvSink):
    pass


class FailingMcapSink(_FailsOnFourthBlock, McapSink):
    pass


class FailingRerunSink(_FailsOnFourthBlock, RerunSink):
    pass


class FailingNpzSink(_FailsOnFourthBlock, NpzSink):
    pass


# --------------------------------------------------------------------------- MCAP times, relative


def _shift(stamp, start_ns: int) -> None:
    stamp.FromNanoseconds(stamp.ToNanoseconds() - start_ns)


def relative_messages(path) -> list[tuple[str, int, bytes]]:
    """(topic, log time - start [ns], payload) of every message of ``path``, in file order; the /tf and
    /scene payloads re-encoded with their timestamps made relative the same way."""
    start = int(read_metadata(path)["log_time_start_ns"])
    out = []
    for _, channel, msg in _iter_messages(path):
        data = msg.data
        if channel.topic == "/tf":
            m = FrameTransforms.FromString(data)
            for tf in m.transforms:
                _shift(tf.timestamp, start)
            data = m.SerializeToString()
        elif channel.topic == "/scene":
            m = SceneUpdate.FromString(data)
            for e in m.entities:
                _shift(e.timestamp, start)
            data = m.SerializeToString()
        out.append((channel.topic, msg.log_time - start, data))
    return out


def assert_eigenvalues_match_transition(lam: np.ndarray, transition: np.ndarray, dt: float,
                                        floor: float = 1e-4) -> None:
    """Every continuous-time eigenvalue ``lam`` against log(mu) / ``dt`` of a one-step transition matrix
    (MuJoCo's ``mjd_transitionFD``), paired one to one (the assignment of least total distance): within 1 % of
    its magnitude, or ``floor`` [1/s] for the zero modes."""
    from scipy.optimize import linear_sum_assignment

    lam_d = np.log(np.linalg.eigvals(transition).astype(complex)) / dt
    cost = np.abs(lam[:, None] - lam_d[None, :])
    rows, cols = linear_sum_assignment(cost)
    for i, j in zip(rows, cols, strict=True):
        assert cost[i, j] < max(0.01 * abs(lam[i]), floor), (lam[i], lam_d[j])


def assert_formation_ends_on_track(result, scenario, names, heading_deg: float, within: float = 1.5) -> None:
    """A formation's run ended ok on its scenario's track: each helicopter within its installed power and on
    ``heading_deg`` (within 1 deg) at the end, the formation's middle within ``within`` [m] of the track's end."""
    import math

    a = result.load_arrays()
    assert result.status == "ok", result.reason
    for n in names:
        assert result.summary[f"power_{n}_max_kw"] < result.summary[f"power_{n}_installed_kw"]
        assert abs(math.degrees(a[f"{n}.psi"][-1]) - heading_deg) < 1.0
    end = np.array(scenario.script.path(scenario.duration)[0][:2])
    middle = np.mean([[a[f"{n}.x"][-1], a[f"{n}.y"][-1]] for n in names], axis=0)
    assert np.linalg.norm(middle - end) < within
