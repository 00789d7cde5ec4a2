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
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from ..analysis.trim import TrimPoint
from ..analysis.trim import trim as trim_flight
from ..config import Config, ConfigError, make_config, override, to_dict
from ..control import Controller, HoverStabiliser, Reference, control_sensitivity
from ..files import dumps, write_atomic
from ..io.record import Record, load_npz
from ..io.writer import WriterProcess, preload_for, resolve
from ..io.writer import available as writer_available
from ..model.sim import Simulator
from ..model.sling import start_altitude_for_clearance
from .effects import End, EnvelopeMonitor, Metrics, ProgressBar, Recording, StopRequest, scenario_effects
from .metrics import RunMetrics
from .sampling import sample
from .scenario import Scenario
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


def scenario_config(scenario: Scenario, assignments: Sequence[str] = ()) -> Config:
    """The scenario's configuration with the user's ``--set`` assignments on top."""
    cfg = override(make_config("bo105"), list(scenario.overrides))
    return override(cfg, list(assignments)) if assignments else cfg


def new_run_folder(out: Path, name: str) -> Path:
    """A fresh folder ``out/<name>-<UTC time>[-k]``; never reuses one that exists."""
    out = Path(out)
    stamp = datetime.now(UTC).strftime("%Y%m%dT%H%M%SZ")
    try:
        out.mkdir(parents=True, exist_ok=True)
        for k in range(1000):
            folder = out / (f"{name}-{stamp}" + (f"-{k}" if k else ""))
            try:
                folder.mkdir()
                return folder
            except FileExistsError:
                continue
    except FileExistsError:
        raise ConfigError(f"--out {out}: a file, not a folder") from None
    except OSError as exc:  # a read-only or full disk, no permission, a path too long
        raise ConfigError(f"--out {out}: cannot create a run folder there ({exc.strerror or exc})") from None
    raise ConfigError(f"--out {out}: no new run folder name left for {name}-{stamp}")


@contextlib.contextmanager
def study_folder(out: Path, name: str):
    """A :func:`new_run_folder` for a study, removed again if the study fails or is interrupted before it
    writes anything into it (a study that wrote some results keeps them)."""
    folder = new_run_folder(out, name)
    try:
        yield folder
    except BaseException:
        with contextlib.suppress(OSError):  # not empty: it holds what the study wrote
            folder.rmdir()
        raise


def _progress(enabled: bool):
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm


@dataclass(frozen=True)
class Outputs:
    """Which sinks a run writes.  ``mp4_size`` is (width, height); ``rerun_connect`` a viewer URL;
    ``mcap_precision`` the MCAP record channels' numbers (``float32``, about 7 significant digits, or
    ``float64``, exact; the time and ``/mujoco/qpos`` are always float64: see :mod:`slung_mj.io.mcap_log`)."""

    csv: bool = True
    mcap: bool = True
    mcap_precision: str = "float32"
    #: write the CSV, MCAP, Rerun and NPZ files in a second process (:mod:`slung_mj.io.writer`), beside the
    #: physics; False writes them between the steps, in the run's own process (the files are the same)
    writer_process: bool = True
    rrd: bool = True
    mp4: bool = False
    mp4_size: tuple[int, int] = (1280, 720)
    mp4_camera: str = "chase"
    rerun_spawn: bool = False
    rerun_connect: str | None = None


def run_scenario(scenario: Scenario, *, assignments: Sequence[str] = (), duration: float | None = None,
                 out: Path | None = Path("runs"), log_rate: float = 50.0, control_rate: float = 100.0,
                 progress: bool | None = None, outputs: Outputs = Outputs(), keep_arrays: bool = True,
                 controller: Controller | Callable | None = None) -> RunResult:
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

    Once the run folder exists, it always ends with a ``summary.json`` whose files agree with it: an exception
    (after which it is raised again) gives status ``failed`` (``interrupted`` for a second Ctrl-C) and its
    reason; a log writer that died has its files made to agree (:func:`slung_mj.io.salvage.salvage`).
    """
    cfg = scenario_config(scenario, assignments)
    duration = _checked_duration(scenario, duration, log_rate, control_rate)
    progress = sys.stderr.isatty() if progress is None else progress
    _check_viewer(outputs)
    with contextlib.ExitStack() as stack:
        # the log writer starts first, so that it imports its libraries while the run builds and trims
        writer = _start_writer(outputs) if out is not None else None
        if writer is not None:  # closed with the other sinks; this closes one whose sinks never opened
            stack.callback(_quietly, writer.close)
        sim, trim, stab, ref, altitude, shaper_info = _start(scenario, cfg, controller)
        stack.callback(sim.close)
        ticks = _ticks(cfg, sim.timestep, duration, log_rate, control_rate)
        run = _Run(scenario, cfg, sim, trim, new_run_folder(out, scenario.name) if out is not None else None,
                   writer)
        try:
            meta = {"scenario": scenario.name, "config": to_dict(cfg), "versions": versions(), "seed": cfg.seed,
                    "physics_timestep": sim.timestep, "control_rate": 1.0 / (ticks[1] * sim.timestep),
                    "log_rate": 1.0 / (ticks[2] * sim.timestep), "trim": trim.as_dict(),
                    "time_epoch": "sim time t = 0 at the trimmed start", "mount": "free", "altitude": altitude,
                    "controller": type(stab).__name__}
            run.open(meta, outputs, duration, progress, keep_arrays)
            summary = run.fly(stab, ref, ticks, progress, duration)
            summary |= run.scenario_summary(ref, shaper_info, summary["status"])
            return run.finish(summary)
        except BaseException as exc:
            run.fail(exc)
            raise


def _checked_duration(scenario: Scenario, duration: float | None, log_rate: float, control_rate: float) -> float:
    """The run's duration [s] (the scenario's by default); raises ConfigError for it or a rate out of range."""
    duration = scenario.duration if duration is None else float(duration)
    if not (0 < duration <= MAX_DURATION):
        raise ConfigError(f"duration = {duration:g} s: must be a positive time up to {MAX_DURATION:g} s "
                          f"({MAX_DURATION / 86400:.1f} days)")
    for name, rate in (("log_rate", log_rate), ("control_rate", control_rate)):
        if not (rate > 0 and math.isfinite(rate)):
            raise ConfigError(f"{name} = {rate}: must be a positive rate in Hz")
    return duration


def _start_writer(outputs: Outputs) -> WriterProcess | None:
    """The log writer process, or None where the files are written between the steps."""
    if not (outputs.writer_process and writer_available()):
        return None
    try:
        return WriterProcess.start(preload_for(outputs.mcap, outputs.rrd, outputs.rerun_spawn, outputs.rerun_connect))
    except OSError as exc:  # no process to be had (a limit on processes): the files are written here
        _log.warning("no log writer process (%s): the logs are written between the steps", exc)
        return None


def _quietly(close: Callable[[], None]) -> None:
    """``close()`` on a path that is already failing: its own error must not hide the first one."""
    with contextlib.suppress(Exception):
        close()


class _Run:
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
            self.specs = _sink_specs(self.folder, outputs, meta, self.cfg, self.files)
            try:
                if writer is not None:
                    sinks.append(writer)
                    writer.open(self.specs)
                    writer.wait_open()
                else:
                    for name, args, kwargs in self.specs:
                        sinks.append(resolve(name)(*args, **kwargs))
                if outputs.mp4:  # drawn here: it renders the model
                    sinks.append(_video_sink(self.folder, outputs, self.sim, duration, progress))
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
            effects = [StopRequest(stop), *scenario_effects(sim, scenario), Recording(record),
                       Metrics(metrics, ref, mode), EnvelopeMonitor(sim)]
            if bar is not None:
                effects.append(ProgressBar(bar, sim))
            flown = False
            try:
                status, reason, end = _fly(sim, _ControlTick(stab, ref, scenario.pilot), effects, ticks)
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
        summary |= {"controller": type(stab).__name__, "flight_start_unix_s": flight_start}
        if self.rows_lost:  # the files' rows; the extremes and metrics are of every row the run computed
            summary |= {"rows": len(record) - self.rows_lost, "rows_lost": self.rows_lost,
                        "sim_time": self.files_end or 0.0}
        if summary.get("max_tension_N") is not None and self.cfg.load.kind != "none":
            # the snatch load of a pick-up, or the peak of a manoeuvre, as a multiple of the weight of the
            # heaviest load the run carried (a hoist's 10 kg hook before the person is hooked on is not it)
            mass = max([self.cfg.load_mass, *(m for _, m in scenario.load_mass_events)])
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
        """The scenario's own summary entries, and its figures (their files noted); none for a failed run."""
        scenario, folder, record = self.scenario, self.folder, self.record
        plot = scenario.plot is not None and folder is not None
        if not (len(record) and status != RunStatus.FAILED and (scenario.summary is not None or plot)):
            return {}
        # the trajectory, once, for the scenario's own summary and figures (from memory, or its NPZ)
        traj = self.arrays or load_npz(folder / "trajectory.npz")[0]
        out = {}
        if scenario.summary is not None:
            out = scenario.summary(traj, {"trim": self.trim, "config": self.cfg, "reference": ref,
                                          "shaper": shaper_info})
        if plot:
            for path in scenario.plot(traj, {"trim": self.trim, "config": self.cfg, "scenario": scenario}, folder):
                self.files.append(Path(path).name)
        return out

    def _write_summary(self, summary: dict) -> None:
        folder = self.folder
        summary["folder"] = str(folder)
        # the files there are (a log that could not be finished keeps its .part name and is not listed)
        self.files = [f for f in self.files if (folder / f).exists()]
        summary["files"] = [str(folder / f) for f in self.files + ["summary.json"]]
        write_atomic(folder / "summary.json", dumps(summary, indent=2).encode())
        self.files.append("summary.json")
        self.summary_written = True

    def finish(self, summary: dict) -> RunResult:
        """Write ``summary.json``; the run's result."""
        if self.folder is not None:
            self._write_summary(summary)
        else:
            summary["files"] = []
        return RunResult(RunStatus(summary["status"]), summary["reason"], summary["sim_time"],
                         summary["wall_time"], self.folder, self.files, self.arrays, summary)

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


def _check_viewer(outputs: Outputs) -> None:
    """Before anything runs: a viewer to spawn needs a display, one to connect to must be listening
    (otherwise the Rerun SDK waits for it for ever).  Raises ViewerError."""
    if not (outputs.rerun_spawn or outputs.rerun_connect):
        return
    from ..io import rerun_log

    if outputs.rerun_spawn:
        reason = rerun_log.no_display()
        if reason:
            raise rerun_log.ViewerError(f"--spawn: cannot open a Rerun viewer: {reason}; run without --spawn "
                                        "(trajectory.rrd is written anyway) and open it with slung-mj replay "
                                        "where there is a display")
    if outputs.rerun_connect:
        rerun_log.check_viewer_url(outputs.rerun_connect)


def make_controller(cfg: Config, sim: Simulator, trim: TrimPoint, scenario: Scenario) -> Controller:
    """The controller ``cfg.controller`` names, for the trimmed simulator."""
    if cfg.controller == "autopilot":
        from ..control.autopilot.law import Autopilot
        from ..control.autopilot.schedule import load_or_design

        return Autopilot(load_or_design(cfg), sim, cfg, alds=scenario.alds, trim=trim)
    if cfg.controller == "none":
        from ..control.autopilot.law import FixedControls

        return FixedControls(trim.controls)
    return HoverStabiliser(control_sensitivity(sim), gravity=cfg.environment.gravity)


def _reference_path(scenario: Scenario, cfg: Config):
    """The scenario's path, with its shaped part convolved with the shaper of the autopilot's closed-loop
    pendulum (the linear model without ALDS, at the start's airspeed); (path, shaper or None)."""
    if scenario.shaped_path is None:
        return scenario.path, None
    from ..control.autopilot.schedule import load_or_design
    from ..control.shaping import shape_path, shaper
    from .scenario import add_paths

    sched = load_or_design(override(cfg, ["controller=autopilot"]))
    k = int(np.argmin(np.abs(sched.speeds - scenario.airspeed)))
    omega, zeta = sched.pendulum_frequency[k], sched.pendulum_damping_open[k]
    if omega is None:
        raise ConfigError("scenario shaped_path: the configuration has no pendulum to shape for (no load)")
    amps, times = shaper(scenario.shaper, omega, zeta)
    info = {"kind": scenario.shaper, "omega": omega, "zeta": zeta, "amplitudes": list(amps), "times": list(times)}
    return add_paths(scenario.path, shape_path(scenario.shaped_path, amps, times)), info


def _start(scenario: Scenario, cfg: Config, controller=None) -> tuple[Simulator, TrimPoint, Controller, Reference,
                                                                      float, dict | None]:
    """The simulator trimmed at the scenario's start, its controller and the reference it holds, the start
    height [m], and the input shaper applied to the reference (None without one)."""
    altitude = scenario.altitude
    if scenario.load_clearance is not None:
        altitude = start_altitude_for_clearance(cfg, scenario.load_clearance)
    sim = Simulator(cfg, altitude=altitude)
    position = (0.0, 0.0, -altitude)
    try:
        if scenario.airspeed == 0.0 and any(w != 0.0 for w in cfg.wind.velocity):
            # hover over the ground in wind: the helicopter holds its position and the air blows past it
            trim = trim_flight(sim, ground_velocity=(0.0, 0.0, 0.0), position=position, psi=scenario.heading)
        else:
            trim = trim_flight(sim, airspeed=scenario.airspeed, position=position, psi=scenario.heading)
        if controller is None:
            stab = make_controller(cfg, sim, trim, scenario)
        elif isinstance(controller, Controller):
            stab = controller
        else:
            stab = controller(sim, trim, cfg)
        path, shaper_info = _reference_path(scenario, cfg)
    except BaseException:
        sim.close()
        raise
    v_ground = sim.flight_state().velocity_earth
    ref = Reference(position=position, psi=scenario.heading, trim=trim.controls, phi=trim.phi, theta=trim.theta,
                    velocity=tuple(v_ground), path=path, heading=scenario.heading_path, attitude=scenario.attitude)
    return sim, trim, stab, ref, altitude, shaper_info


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


def _sink_specs(folder: Path, outputs: Outputs, meta: dict, cfg: Config, files: list[str]) -> list[tuple]:
    """The file sinks ``outputs`` asks for, as ``("module:Class", args, kwargs)`` (opened here or in the log
    writer process, which imports the module), the NPZ last; their file names are appended to ``files``."""
    from ..io.schema import scene_info

    scene = scene_info(cfg)
    specs: list[tuple] = []
    if outputs.csv:
        specs.append(("slung_mj.io.record:CsvSink", (folder / "trajectory.csv",), {}))
        files.append("trajectory.csv")
    if outputs.mcap:
        specs.append(("slung_mj.io.mcap_log:McapSink", (folder / "trajectory.mcap", meta, scene),
                      {"precision": outputs.mcap_precision}))
        files.append("trajectory.mcap")
    if outputs.rrd or outputs.rerun_spawn or outputs.rerun_connect:
        path = folder / "trajectory.rrd" if outputs.rrd else None
        specs.append(("slung_mj.io.rerun_log:RerunSink", (path,), {
            "spawn": outputs.rerun_spawn, "connect": outputs.rerun_connect, "scene": scene, "meta": meta}))
        if path is not None:
            files.append("trajectory.rrd")
    specs.append(("slung_mj.io.record:NpzSink", (folder / "trajectory.npz", meta), {}))
    files.append("trajectory.npz")
    return specs


def _video_sink(folder: Path, outputs: Outputs, sim: Simulator, duration: float, progress: bool):
    from ..io.video import VideoWriter

    _log.warning("--mp4: video.mp4 is drawn while the run goes, in software OpenGL where there is no GPU, so "
                 "the run takes many times longer; 'slung-mj render RUN' draws it afterwards from the log")
    return VideoWriter(sim.model, folder / "video.mp4", size=outputs.mp4_size, camera=outputs.mp4_camera,
                       progress=progress, total_time=duration)


def _max_deg(record: Record, names) -> float | None:
    """The largest magnitude of the angle columns ``names`` [deg] (None when all are NaN: no load)."""
    vals = [v for v in (record.max_abs(n) for n in names) if v is not None]
    return float(np.degrees(max(vals))) if vals else None


__all__ = ["run_scenario", "RunResult", "RunStatus", "scenario_config", "Outputs", "new_run_folder"]
