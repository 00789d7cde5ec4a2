"""What a run writes and where: the run folder, the sinks the outputs ask for (as specs that the log writer
process or the run itself opens), the video sink, the live viewer's checks, and the log writer process.

The run (:mod:`slung_mj.runs.runner`) composes these; nothing here steps the physics.
"""
from __future__ import annotations

import contextlib
import logging
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING

from ..config import Config, ConfigError
from ..io.writer import WriterProcess, preload_for
from ..io.writer import available as writer_available

if TYPE_CHECKING:
    from ..model.sim import Simulator

_log = logging.getLogger("slung_mj.runs")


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
    #: ``fast`` or ``high`` (:data:`slung_mj.io.video.QUALITIES`)
    mp4_quality: str = "fast"
    rerun_spawn: bool = False
    rerun_connect: str | None = None


def start_writer(outputs: Outputs) -> WriterProcess | None:
    """The log writer process, or None where the files are written between the steps."""
    if not (outputs.writer_process and writer_available()):
        return None
    try:
        return WriterProcess.start(preload_for(outputs.mcap, outputs.rrd, outputs.rerun_spawn, outputs.rerun_connect))
    except OSError as exc:  # no process to be had (a limit on processes): the files are written here
        _log.warning("no log writer process (%s): the logs are written between the steps", exc)
        return None


def check_viewer(outputs: Outputs) -> None:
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


def scene_of(cfg: Config, model=None, prefix: str = "") -> dict:
    """What the 3D logs draw (:func:`slung_mj.io.schema.scene_info`) with the helicopter's parts as the MP4
    draws them, read from ``model`` (the run's own MjModel), or from one built from ``cfg`` (about 30 ms, for
    a replay): every view shows the same helicopter.  ``prefix``: the helicopter's name prefix in a rig's
    model (``helicopter_1/``)."""
    from ..io.schema import scene_info
    from ..io.shapes import body_parts
    from ..model import names

    if model is None:
        from ..model.build import build_model

        model = build_model(cfg)
    return scene_info(cfg) | {"helicopter_parts": body_parts(model, prefix + names.HELICOPTER)}


def formation_scene(cfg: Config, model, spec) -> dict:
    """What a formation's 3D logs draw: :func:`scene_of` its first helicopter in the rig's ``model``, and each
    helicopter's free joint's first qpos address by its name (``helicopter_qpos``), from the rig's ``spec``
    (:class:`~slung_mj.model.rig.RigSpec`)."""
    from ..model import names

    n = len(spec.helicopters)
    prefixes = [spec.prefix("helicopter", i) for i in range(n)]
    at = {spec.name("helicopter", i): int(model.jnt_qposadr[model.body(prefixes[i] + names.HELICOPTER).jntadr[0]])
          for i in range(n)}
    return scene_of(cfg, model, prefixes[0]) | {"helicopter_qpos": at}


def sink_specs(folder: Path, outputs: Outputs, meta: dict, cfg: Config, files: list[str],
               model=None, *, writer_process: bool = False, schema=None, scene: dict | None = None) -> list[tuple]:
    """The file sinks ``outputs`` asks for, as ``("module:Class", args, kwargs)`` (opened here or in the log
    writer process, which imports the module), the NPZ last; their file names are appended to ``files``.
    The MCAP's log times count from the wall clock now (the run's start), which its spec carries so that a
    salvage writes the same; its Foxglove layout file goes beside it.  ``model``: the run's MjModel, whose
    helicopter the 3D logs draw (only they need the scene); ``writer_process``: the sinks open in the log
    writer process, whose NPZ then flushes each block (``NpzSink.durable``), so that a salvage finds them.
    ``schema``: the rows' layout (:class:`~slung_mj.io.schema.Schema`; None: one helicopter's), given to every
    sink with ``scene`` (what the 3D logs draw; None: :func:`scene_of` ``model``)."""
    needs_scene = outputs.mcap or outputs.rrd or outputs.rerun_spawn or outputs.rerun_connect
    if scene is None:
        scene = scene_of(cfg, model) if needs_scene else None
    layout = {} if schema is None else {"schema": schema}
    specs: list[tuple] = []
    if outputs.csv:
        specs.append(("slung_mj.io.record:CsvSink", (folder / "trajectory.csv",), dict(layout)))
        files.append("trajectory.csv")
    if outputs.mcap:
        specs.append(("slung_mj.io.mcap_log:McapSink", (folder / "trajectory.mcap", meta, scene),
                      {"precision": outputs.mcap_precision, "start_ns": time.time_ns(),
                       "layout": folder / "foxglove_layout.json", **layout}))
        files += ["trajectory.mcap", "foxglove_layout.json"]
    if outputs.rrd or outputs.rerun_spawn or outputs.rerun_connect:
        path = folder / "trajectory.rrd" if outputs.rrd else None
        specs.append(("slung_mj.io.rerun_log:RerunSink", (path,), {
            "spawn": outputs.rerun_spawn, "connect": outputs.rerun_connect, "scene": scene, "meta": meta, **layout}))
        if path is not None:
            files.append("trajectory.rrd")
    specs.append(("slung_mj.io.record:NpzSink", (folder / "trajectory.npz", meta),
                  {"durable": writer_process, **layout}))
    files.append("trajectory.npz")
    return specs


def video_sink(folder: Path, outputs: Outputs, sim: Simulator, duration: float, progress: bool):
    from ..io.video import VideoWriter

    _log.warning("--mp4: video.mp4 is drawn while the run goes, in software OpenGL where there is no GPU, so "
                 "the run takes many times longer; 'slung-mj render RUN' draws it afterwards from the log")
    return VideoWriter(sim.model, folder / "video.mp4", size=outputs.mp4_size, camera=outputs.mp4_camera,
                       quality=outputs.mp4_quality, progress=progress, total_time=duration)


__all__ = ["new_run_folder", "study_folder", "Outputs", "start_writer", "check_viewer", "formation_scene",
           "sink_specs", "video_sink"]
