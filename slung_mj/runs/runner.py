"""The run loop: trim, control, step, record; writes a run folder.

Two clocks: the physics step (``model.opt.timestep``) and the control rate;
the record is sampled at the log rate.  The controller (``controller``: the hover stabiliser, the
autopilot, none, or one the caller gives) runs at the control rate; the pilot's inputs are added to its
output.  Gusts change the air's velocity at every physics step.
"""
from __future__ import annotations

import contextlib
import logging
import math
import platform
import signal
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from ..analysis.trim import TrimPoint
from ..config import Config, ConfigError, to_dict
from ..control import Controller, Reference
from ..files import dumps, write_atomic
from ..io.record import Record, load_npz
from ..io.writer import WriterProcess, resolve
from ..model.sim import Simulator
from .effects import End, EnvelopeMonitor, Metrics, ProgressBar, Recording, StopRequest, scenario_effects
from .frequency_sweep import sweep_end, with_sweep
from .metrics import RunMetrics
from .outputs import Outputs, check_viewer, new_run_folder, start_writer, study_folder, video_sink
from .outputs import sink_specs as _sink_specs
from .sampling import sample
from .scenario import FlightRecord, Scenario
from .start import controller_name, make_controller, scenario_config, start
from .status import RunStatus

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

_log = logging.getLogger("slung_mj.runs")

#: the longest run [s] (11.6 days of sim time): beyond it the step count is not a sensible request
MAX_DURATION = 1e6


@dataclass
class RunResult:
    """What a run produced (``status``: see :class:`~slung_mj.runs.status.RunStatus`)."""

    status: RunStatus
    reason: str
    sim_time: float
    wall_time: float
    folder: Path | None
    files: list[str]
    arrays: dict[str, np.ndarray]
    summary: dict = field(default_factory=dict)

    def load_arrays(self) -> dict[str, np.ndarray]:
        """The trajectory: :attr:`arrays` if the run kept them in memory, else read from its trajectory.npz."""
        if self.arrays or self.folder is None:
            return self.arrays
        return load_npz(self.folder / "trajectory.npz")[0]


def versions() -> dict[str, str]:
    """Package -> version: Python, MuJoCo and NumPy, and those of slung-mj, scipy, dm-control, mcap and
    rerun-sdk that are installed (for the run's metadata)."""
    from importlib.metadata import PackageNotFoundError, version

    out = {"python": platform.python_version(), "mujoco": mujoco.__version__, "numpy": np.__version__}
    for pkg in ("slung-mj", "scipy", "dm-control", "mcap", "rerun-sdk"):
        with contextlib.suppress(PackageNotFoundError):  # not installed: not reported
            out[pkg] = version(pkg)
    return out


def _progress(enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm


#: every log file, written by the log writer process, no video and no live viewer (frozen: shared safely)
DEFAULT_OUTPUTS = Outputs()


def run_scenario(scenario: Scenario, *, assignments: Sequence[str] = (), duration: float | None = None,
                 out: Path | None = Path("runs"), log_rate: float = 50.0, control_rate: float = 100.0,
                 progress: bool | None = None, outputs: Outputs = DEFAULT_OUTPUTS, keep_arrays: bool = True,
                 controller: Controller | Callable | None = None, trim_cache: bool = False) -> RunResult:
    """Run ``scenario`` headless.

    Args:
        assignments: ``key=value`` configuration overrides.
        duration: sim time [s]; default the scenario's.
        out: parent folder for the run folder; ``None`` keeps everything in memory (no sinks).
        log_rate, control_rate: [Hz].
        progress: show a progress bar; default when stderr is a terminal.
        outputs: the sinks (CSV, MCAP, Rerun .rrd, MP4, live Rerun viewer).
        keep_arrays: also hold the trajectory in memory for :attr:`RunResult.arrays`; ``False`` (the command
            line) streams it to the files only, so memory does not grow with the run's length
            (:meth:`RunResult.load_arrays` reads it back).  Without ``out`` it is always kept.
        controller: your own controller instead of ``cfg.controller``'s: an object with the
            :class:`~slung_mj.control.Controller` protocol, or a factory ``(sim, trim, cfg) -> controller``
            called once the simulator is trimmed.
        trim_cache: read the start's trim from the trim cache where it holds it, and keep it there
            (:mod:`slung_mj.analysis.trim_cache`; the command line's runs: they start without importing
            ``scipy.optimize``).  The run is the same either way.

    Once the run folder exists, it always ends with a ``summary.json`` whose files agree with it: an exception
    (after which it is raised again) gives status ``failed`` (``interrupted`` for a second Ctrl-C) and its
    reason; a log writer that died has its files made to agree (:func:`slung_mj.io.salvage.salvage`).
    """
    cfg = scenario_config(scenario, assignments)
    duration = _checked_duration(scenario, duration, log_rate, control_rate, cfg)
    progress = sys.stderr.isatty() if progress is None else progress
    check_viewer(outputs)
    if cfg.rig.helicopters > 1:  # a formation (twin lift): its own loop, each helicopter recorded by name
        if controller is not None:
            raise ConfigError(f"scenario {scenario.name}: a formation is flown by its coordinated autopilot; "
                              "a controller of your own is not taken")
        from .formation import run_formation

        return run_formation(scenario, cfg, duration=duration, out=out, log_rate=log_rate,
                             control_rate=control_rate, outputs=outputs, keep_arrays=keep_arrays)
    with contextlib.ExitStack() as stack:
        # the log writer starts first, so that it imports its libraries while the run builds and trims
        writer = start_writer(outputs) if out is not None else None
        if writer is not None:  # closed with the other sinks; this closes one whose sinks never opened
            stack.callback(_quietly, writer.close)
        sim, trim, stab, ref, altitude, shaper_info = start(scenario, cfg, controller, trim_cache)
        stack.callback(sim.close)
        ticks = _ticks(cfg, sim.timestep, duration, log_rate, control_rate)
        run = _Run(scenario, cfg, sim, trim, new_run_folder(out, scenario.name) if out is not None else None,
                   writer)
        try:
            meta = {"scenario": scenario.name, "config": to_dict(cfg), "versions": versions(), "seed": cfg.seed,
                    "physics_timestep": sim.timestep, "control_rate": 1.0 / (ticks[1] * sim.timestep),
                    "log_rate": 1.0 / (ticks[2] * sim.timestep), "trim": trim.as_dict(),
                    "time_epoch": "sim time t = 0 at the trimmed start", "mount": "free", "altitude": altitude,
                    "controller": controller_name(stab)}
            run.open(meta, outputs, duration, progress, keep_arrays)
            summary = run.fly(stab, ref, ticks, progress, duration)
            summary |= run.scenario_summary(ref, shaper_info, summary["status"])
            return run.finish(summary)
        except BaseException as exc:
            run.fail(exc)
            raise


def write_summary(folder: Path, files: list[str], summary: dict) -> list[str]:
    """Write ``summary`` as the run folder's ``summary.json``, with its ``folder`` and the ``files`` there are
    (a log that could not be finished keeps its .part name and is not listed); returns those files, and
    ``summary.json``."""
    summary["folder"] = str(folder)
    files = [f for f in files if (folder / f).exists()]
    summary["files"] = [str(folder / f) for f in [*files, "summary.json"]]
    write_atomic(folder / "summary.json", dumps(summary, indent=2).encode())
    return [*files, "summary.json"]


def _checked_duration(scenario: Scenario, duration: float | None, log_rate: float, control_rate: float,
                      cfg: Config) -> float:
    """The run's duration [s] (the scenario's by default, long enough for ``cfg``'s frequency sweep); raises
    ConfigError for it or a rate out of range."""
    if duration is None:
        duration = max(scenario.duration, sweep_end(cfg.sweep))
    duration = float(duration)
    if not (0 < duration <= MAX_DURATION):
        raise ConfigError(f"duration = {duration:g} s: must be a positive time up to {MAX_DURATION:g} s "
                          f"({MAX_DURATION / 86400:.1f} days)")
    for name, rate in (("log_rate", log_rate), ("control_rate", control_rate)):
        if not (rate > 0 and math.isfinite(rate)):
            raise ConfigError(f"{name} = {rate}: must be a positive rate in Hz")
    return duration


def _quietly(close: Callable[[], None]) -> None:
    """``close()`` on a path that is already failing: its own error must not hide the first one."""
    with contextlib.suppress(Exception):
        close()


class RunFiles:
    """The end of a run's folder, shared by the single run and the formation's: ``summary.json`` naming the
    files there are, and the run's result.  A subclass sets ``folder``, ``files``, ``arrays`` (the trajectory it
    kept in memory, or ``{}``) and ``summary_written``."""

    def _write_summary(self, summary: dict) -> None:
        self.files = write_summary(self.folder, self.files, summary)
        self.summary_written = True

    def finish(self, summary: dict) -> RunResult:
        """Write ``summary.json``; the run's result."""
        if self.folder is not None:
            self._write_summary(summary)
        else:
            summary["files"] = []
        return RunResult(RunStatus(summary["status"]), summary["reason"], summary["sim_time"],
                         summary["wall_time"], self.folder, self.files, self.arrays, summary)


class _Run(RunFiles):
    """One run's folder, sinks and summary, from the opened sinks to ``summary.json``."""

    def __init__(self, scenario: Scenario, cfg: Config, sim: Simulator, trim: TrimPoint, folder: Path | None,
                 writer: WriterProcess | None):
        self.scenario, self.cfg, self.sim, self.trim, self.folder = scenario, cfg, sim, trim, folder
        self.writer = writer
        self.files: list[str] = []
        self.specs: list[tuple] = []  # the file sinks, for a salvage
        self.record: Record | None = None
        self.arrays: dict[str, np.ndarray] = {}
        self.rows_lost = 0
        self.files_end: float | None = None  # the last row's time [s] in files that a salvage mended
        self.record_closed = self.summary_written = False

    def open(self, meta: dict, outputs: Outputs, duration: float, progress: bool, keep_arrays: bool) -> None:
        """Write ``config.json`` and open the sinks (in the log writer process, if there is one)."""
        sinks, writer = [], self.writer
        if self.folder is not None:
            write_atomic(self.folder / "config.json", dumps(meta, indent=2).encode())
            self.files.append("config.json")
            self.specs = _sink_specs(self.folder, outputs, meta, self.cfg, self.files, self.sim.model,
                                     writer_process=writer is not None)
            try:
                if writer is not None:
                    sinks.append(writer)
                    writer.open(self.specs)
                    writer.wait_open()
                else:
                    for name, args, kwargs in self.specs:
                        sinks.append(resolve(name)(*args, **kwargs))
                if outputs.mp4:  # drawn here: it renders the model
                    sinks.append(video_sink(self.folder, outputs, self.sim, duration, progress))
                    self.files.append("video.mp4")
            except BaseException:  # close the sinks already opened, so their files end properly
                for s_ in sinks:
                    _quietly(s_.close)
                raise
        # the summary's extremes are of these columns (_summary, _max_deg); tracking only them saves 15 us a row
        self.record = Record(sinks, keep=keep_arrays or self.folder is None,
                             tracked=("t", "tension", "cable_angle_long", "cable_angle_lat"))

    def fly(self, stab: Controller, ref: Reference, ticks: tuple[int, int, int], progress: bool,
            duration: float) -> dict:
        """The flight, its files closed (and made to agree if their writer failed); the summary so far."""
        scenario, sim, record = self.scenario, self.sim, self.record
        bar_cls = _progress(progress)
        bar = bar_cls(total=ticks[0], unit="step", desc=scenario.name, leave=False) if bar_cls else None
        t0 = time.perf_counter()
        flight_start = time.time()  # the wall clock at the first physics step (start-up measurements)
        metrics = RunMetrics((self.trim.cable_angle_long, self.trim.cable_angle_lat), scenario.disturbances)
        with _Interrupts() as stop:
            mode = getattr(getattr(stab, "ap", None), "mode", "position")
            effects = [StopRequest(stop), *scenario_effects(sim, scenario, stab), Recording(record),
                       Metrics(metrics, ref, mode), EnvelopeMonitor(sim)]
            if bar is not None:
                effects.append(ProgressBar(bar, sim))
            flown = False
            try:
                pilot = with_sweep(scenario.script.pilot, self.cfg.sweep)
                status, reason, end = _fly(sim, _ControlTick(stab, ref, pilot), effects, ticks)
                flown = True
            finally:
                # a second signal while the files are closed aborts (KeyboardInterrupt)
                self._close_record(flight_raised=not flown)
                if bar is not None:
                    bar.close()
                sim.close()
        if status is RunStatus.OK:
            reason = f"ran {duration:g} s"
        # a file that could not be finished (the disk filled while closing), said once
        close_errors = [e for e in record.close_errors if e not in reason]
        if record.close_errors and status is RunStatus.OK:
            status, end = RunStatus.FAILED, {"t": sim.time, "quantity": "log_write", "value": None, "limit": None}
            reason = "; ".join(close_errors)
        elif close_errors:
            reason += "; " + "; ".join(close_errors)
        if self.rows_lost:
            reason += (f"; the files hold the first {len(record) - self.rows_lost} rows of {len(record)} (the "
                       f"rows the log writer had written whole)")
        mj_warnings = sim.warnings()
        for name, n in mj_warnings.items():
            _log.warning("%s: MuJoCo warning %s x %d", scenario.name, name, n)
        wall = time.perf_counter() - t0
        self.arrays = record.arrays() if record.keep else {}
        summary = _summary(scenario, self.cfg, self.trim, status, reason, record, wall, sim.timestep)
        summary |= {"end": end, "mujoco_warnings": mj_warnings} | metrics.summary()
        summary |= {"controller": controller_name(stab), "flight_start_unix_s": flight_start}
        if self.rows_lost:  # the files' rows; the extremes and metrics are of every row the run computed
            summary |= {"rows": len(record) - self.rows_lost, "rows_lost": self.rows_lost,
                        "sim_time": self.files_end or 0.0}
        if summary.get("max_tension_N") is not None and self.cfg.load.kind != "none":
            # the snatch load of a pick-up, or the peak of a manoeuvre, as a multiple of the weight of the
            # heaviest load the run carried (a hoist's 10 kg hook before the person is hooked on is not it)
            mass = max([self.cfg.load_mass, *scenario.load_masses])
            summary["max_tension_over_weight"] = summary["max_tension_N"] / (mass * self.cfg.environment.gravity)
            summary["max_load_mass_kg"] = mass
        if stop.signal is not None:
            summary["signal"] = stop.signal
        return summary

    def _close_record(self, flight_raised: bool) -> None:
        """Close the sinks.  Where their files may disagree (the log writer process died, a sink broke
        part-way through a block, or the flight raised between the sinks of this process), make them agree on
        the rows the NPZ holds whole; then raise a sink's error that was not the disk's."""
        self.record_closed = True
        broken = None
        try:
            self.record.close()
        except Exception as exc:  # noqa: BLE001 - raised below, once the files agree
            broken = exc
        died = self.writer is not None and self.writer.died
        if self.specs and (broken is not None or died or (flight_raised and self.writer is None)):
            from ..io.salvage import salvage

            kept, self.files_end = salvage(self.specs)
            self.rows_lost = len(self.record) - kept
        if broken is not None and not flight_raised:  # the flight's own error says more
            raise broken

    def scenario_summary(self, ref: Reference, shaper_info: dict | None, status: str) -> dict:
        """The script's own summary entries, and its figures (their files noted); none for a failed run."""
        script, folder, record = self.scenario.script, self.folder, self.record
        if not len(record) or status == RunStatus.FAILED:
            return {}
        # the trajectory, read once where the script's summary or figures ask for it (from memory, or its NPZ)
        arrays = self.arrays or (lambda: load_npz(folder / "trajectory.npz")[0])
        flown = FlightRecord(self.trim, self.cfg, ref, shaper_info, folder, arrays)
        out = script.summary(flown)
        if folder is not None:
            for path in script.figures(flown):
                self.files.append(Path(path).name)
        return out


    def fail(self, exc: BaseException) -> None:
        """A ``summary.json`` for a run that ``exc`` ended (status failed, or interrupted for a second signal),
        unless the run wrote one; the files are closed first (they are named in it as they are)."""
        if self.folder is None or self.summary_written:
            return
        if self.record is not None and not self.record_closed:
            _quietly(lambda: self._close_record(flight_raised=True))
        status = RunStatus.INTERRUPTED if isinstance(exc, KeyboardInterrupt) else RunStatus.FAILED
        rows = len(self.record) - self.rows_lost if self.record is not None else 0
        t = (self.files_end if self.rows_lost else self.record.last("t")) if rows else None
        reason = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
        summary = {"scenario": self.scenario.name, "status": status.value, "exit_code": status.exit_code,
                   "reason": reason, "sim_time": t or 0.0, "rows": rows,
                   "end": {"t": self.sim.time, "quantity": "exception", "value": type(exc).__name__, "limit": None}}
        with contextlib.suppress(Exception):  # the disk that failed the run may fail this too
            self._write_summary(summary)


def _ticks(cfg: Config, dt: float, duration: float, log_rate: float, control_rate: float) -> tuple[int, int, int]:
    """(physics steps, steps per control tick, steps per log tick); the rates must divide the physics rate."""
    n_steps = int(round(duration / dt))
    n_ctrl = max(1, int(round(1.0 / (control_rate * dt))))
    n_log = max(1, int(round(1.0 / (log_rate * dt))))
    for name, rate, n in (("log_rate", log_rate, n_log), ("control_rate", control_rate, n_ctrl)):
        if abs(n * dt * rate - 1.0) > 1e-6:
            base = cfg.physics.timestep
            ok = [f"{1 / (k * base):g}" for k in (1, 2, 4, 5, 10, 20) if 1 / (k * base) <= 1000]
            raise ConfigError(f"{name} = {rate:g} Hz: must divide the physics rate {1 / base:g} Hz "
                              f"(e.g. {', '.join(ok)} Hz)")
    return n_steps, n_ctrl, n_log


class _Interrupts:
    """SIGINT, SIGTERM and SIGHUP during a run: the first asks the loop to stop before its next step, so that no row
    reaches some sinks and not others; a second aborts at once (KeyboardInterrupt), leaving what is written
    readable up to its last complete record.  Outside the main thread signals are left alone."""

    def __init__(self):
        self.signal: str | None = None
        self._previous: dict = {}

    def _handle(self, signum, frame) -> None:
        if self.signal is not None:
            raise KeyboardInterrupt
        self.signal = signal.Signals(signum).name

    def __enter__(self) -> _Interrupts:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):  # SIGHUP: the terminal closed
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def __exit__(self, *exc) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)


def _fly(sim: Simulator, control: _ControlTick, effects: Sequence, ticks: tuple[int, int, int]) -> End:
    """The loop: each step the effects' ``before_step``, the control tick at the control rate, and at the log
    rate a row sampled and given to the effects' ``after_sample``; then the physics step.  Runs until the
    duration or a hook ends it (see :mod:`slung_mj.runs.effects`).  Returns (status, reason, end): ``end``
    names the quantity that ended the run, its value, the limit and the time (None for ok or interrupted)."""
    n_steps, n_ctrl, n_log = ticks
    before = [e.before_step for e in effects if hasattr(e, "before_step")]
    after = [e.after_sample for e in effects if hasattr(e, "after_sample")]
    m, d = sim.model, sim.data
    try:
        for k in range(n_steps + 1):
            for hook in before:
                if (end := hook(sim)) is not None:
                    return end
            st = control.tick(sim) if k % n_ctrl == 0 else None
            if k % n_log == 0 or k == n_steps:
                sim.forward()
                row = sample(sim, control.ap, control.dp, st)  # st: this step's flight state, if the tick took it
                for hook in after:
                    if (end := hook(row)) is not None:
                        return end
            if k < n_steps:
                mujoco.mj_step(m, d)
    except KeyboardInterrupt:
        return RunStatus.INTERRUPTED, f"interrupted at t = {sim.time:.3f} s", None
    return RunStatus.OK, "", None


class _ControlTick:
    """The controller and the pilot at the control rate: the controller's command for the reference, plus the
    scenario's pilot inputs (:attr:`ap`, :attr:`dp`: the last of each, logged with every row)."""

    def __init__(self, stab: Controller, ref: Reference, pilot: Callable):
        self.stab, self.ref, self.pilot = stab, ref, pilot
        self.ap = self.dp = (0.0, 0.0, 0.0, 0.0)

    def tick(self, sim: Simulator):
        st = sim.flight_state()
        ap = self.ap = self.stab.update(st.t, st, self.ref).as_tuple()
        dp = self.dp = self.pilot(st.t)
        sim.set_controls((ap[0] + dp[0], ap[1] + dp[1], ap[2] + dp[2], ap[3] + dp[3]))
        return st


def _summary(scenario: Scenario, cfg: Config, trim: TrimPoint, status: RunStatus, reason: str,
             record: Record, wall: float, dt: float) -> dict:
    """The run's summary (``summary.json``): status, timing, extremes of the cable angles and tension."""
    rows = len(record)
    t_end = record.last("t") if rows else 0.0
    return {
        "scenario": scenario.name,
        "status": status.value,
        "exit_code": status.exit_code,
        "reason": reason,
        "sim_time": float(t_end),
        "wall_time": wall,
        "realtime_factor": (float(t_end) / wall) if rows and wall > 0 else None,
        "max_cable_angle_deg": _max_deg(record, ("cable_angle_long", "cable_angle_lat")),
        "max_cable_angle_long_deg": _max_deg(record, ("cable_angle_long",)),
        "max_cable_angle_lat_deg": _max_deg(record, ("cable_angle_lat",)),
        "max_tension_N": record.nanmax("tension"),
        "static_tension_N": cfg.load_mass * cfg.environment.gravity,
        "trim": trim.as_dict(),
        "airframe": cfg.airframe.name,
        "sling": cfg.sling.kind,
        "load": cfg.load.kind,
        "physics_timestep": dt,
        "rows": rows,
    }


#: the run envelope's monitor, by its earlier name (scripts and the task suite imported it from here)
Envelope = EnvelopeMonitor


def _max_deg(record: Record, names) -> float | None:
    """The largest magnitude of the angle columns ``names`` [deg] (None when all are NaN: no load)."""
    vals = [v for v in (record.max_abs(n) for n in names) if v is not None]
    return float(np.degrees(max(vals))) if vals else None


# (scenario_config, make_controller, Outputs, new_run_folder and study_folder live in .start and .outputs;
# they are here too, where scripts, the command line and the task suite imported them from)
__all__ = ["run_scenario", "RunResult", "RunStatus", "Envelope", "scenario_config", "make_controller", "Outputs",
           "new_run_folder", "study_folder", "DEFAULT_OUTPUTS"]
