"""Replaying a run from its files: find the log in a run folder, read it, convert an MCAP to a Rerun
recording, render the recorded MuJoCo states to MP4 (no re-simulation)."""
from __future__ import annotations

import math
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..config import Config, ConfigError, from_dict


def find_log(source: Path, suffixes: tuple[str, ...]) -> Path:
    """The ``trajectory<suffix>`` of run folder ``source`` (first suffix found), or ``source`` itself if it is
    such a file.  Raises FileNotFoundError or ConfigError naming what is expected; a FIFO, a device or a
    folder in a log's place is refused before anything opens it (:func:`slung_mj.io.inputs.regular_file`)."""
    from ..io.inputs import regular_file

    source = Path(source)
    what = f"a {' or '.join(suffixes)} log written by slung-mj"
    if source.is_dir():
        for suffix in suffixes:
            cand = source / f"trajectory{suffix}"
            if os.path.lexists(cand):  # refused if not a file, not skipped: the user sees what is wrong
                return regular_file(cand, what)
        if source.suffix in suffixes:  # a folder named as a log: say so, not only that it is no run folder
            raise ConfigError(f"{source}: a folder, not a {source.suffix} file (nor a run folder: no "
                              f"trajectory{'/'.join(suffixes)} in it)")
        raise FileNotFoundError(f"{source}: no trajectory{'/'.join(suffixes)} in this run folder")
    if not source.exists():
        raise FileNotFoundError(f"{source}: no such run folder or file")
    if source.suffix not in suffixes:
        raise ConfigError(f"{source}: expected a run folder or a {' or '.join(suffixes)} file")
    return regular_file(source, what)


def logged_config(src: Path, meta: dict) -> Config:
    """The configuration that log ``src``'s metadata ``meta`` record; ConfigError naming the file when there
    is none (an MCAP from another tool) or it is not a valid configuration (edited, or from a version of
    slung-mj with other fields)."""
    config = meta.get("config") if isinstance(meta, dict) else None
    if not isinstance(config, dict):
        raise ConfigError(f"{src}: no slung-mj configuration in its metadata (a log written by another tool?); "
                          "replay and render read the logs that slung-mj run writes")
    try:
        return from_dict(config)
    except ConfigError as exc:
        raise ConfigError(f"{src}: the configuration in its metadata is not valid: {exc}") from None
    except (KeyError, TypeError, AttributeError, ValueError, RecursionError) as exc:
        what = f"no {exc}" if isinstance(exc, KeyError) else f"{type(exc).__name__}: {exc}"
        raise ConfigError(f"{src}: the configuration in its metadata is malformed ({what})") from None


def _check_rows(src: Path, arrays: dict[str, np.ndarray], cfg: Config, nq: int | None = None) -> None:
    """ConfigError naming ``src`` unless its recorded rows have the shape its configuration implies: the
    MuJoCo state (``nq`` numbers a row, when given; at least the free joint's 7), and with a load its
    attitude and the sling's polyline (points of 3 coordinates)."""
    n = len(arrays.get("t", ()))
    if not n:
        return
    shapes = {"qpos": (nq or 7, nq is None)}
    if cfg.rig.helicopters > 1:  # a formation: its lines are in line_points
        shapes |= {"load_quat": (4, False)}
    elif cfg.load.kind != "none":
        shapes |= {"load_quat": (4, False), "sling_points": (6, True)}
    for name, (width, at_least) in shapes.items():
        a = arrays.get(name)
        ok = a is not None and a.ndim == 2 and len(a) == n and (a.shape[1] >= width if at_least else
                                                                a.shape[1] == width)
        if ok and name == "sling_points":
            ok = a.shape[1] % 3 == 0
        if not ok:
            got = "none" if a is None else f"shape {a.shape}"
            want = f"{'at least ' if at_least else ''}{width} numbers a row"
            raise ConfigError(f"{src}: the recorded {name} ({got}) does not match the configuration in its "
                              f"metadata ({n} rows of {want}, load.kind = {cfg.load.kind})")


def _mount_altitude(src: Path, meta: dict) -> tuple[str, float]:
    """The mount and the start altitude [m] the log's metadata give; ConfigError naming ``src`` for others."""
    mount, altitude = meta.get("mount", "free"), meta.get("altitude", 30.0)
    if mount not in ("free", "fixed", "translating") or isinstance(altitude, bool) \
            or not isinstance(altitude, (int, float)) or not math.isfinite(altitude):
        raise ConfigError(f"{src}: its metadata's mount = {mount!r}, altitude = {altitude!r}: expected mount "
                          "free, fixed or translating and a finite altitude in m")
    return mount, float(altitude)


def _formation_model(src: Path, cfg: Config, meta: dict):
    """(rig spec, MjModel) of a formation's log: its rig as the run built it, at the logged altitude."""
    from ..model.rig import RigSpec, build_rig_model, make_slings

    spec = RigSpec.formation(cfg, altitude=_mount_altitude(src, meta)[1])
    return spec, build_rig_model(spec, make_slings(spec))


def read_log(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """(arrays, metadata) of a ``.mcap`` or ``.npz`` trajectory written by slung-mj."""
    path = Path(path)
    if path.suffix == ".mcap":
        from ..io.mcap_log import read_record

        return read_record(path)
    import zipfile

    from ..io.inputs import regular_file
    from ..io.record import load_npz

    regular_file(path, "an NPZ trajectory written by slung-mj")
    # an NPZ is a zip archive; anything else numpy would try to unpickle, which is never done here
    if not zipfile.is_zipfile(path):
        raise ConfigError(f"{path}: not an NPZ trajectory written by slung-mj (not a zip archive of arrays)")
    try:
        return load_npz(path)
    except (OSError, ValueError, KeyError, EOFError, RecursionError, zipfile.BadZipFile) as exc:
        # a damaged archive, no __meta__ entry, metadata that is not JSON, or arrays of Python objects
        why = "it holds Python objects, which are never loaded" if "pickle" in str(exc) else \
            f"{type(exc).__name__}: {exc}"
        raise ConfigError(f"{path}: not an NPZ trajectory written by slung-mj ({why})") from None


def rerun_recording(source: Path, save: Path | None = None) -> Path:
    """A Rerun recording of run ``source`` (folder, .rrd or .mcap): an MCAP is converted (to ``save``, or to a
    new file in the temporary folder, never beside the user's input); an .rrd is copied to ``save`` if given.
    Never overwrites a file."""
    from ..io import rerun_log
    from ..io.inputs import check_rrd
    from .outputs import scene_of

    src = find_log(source, (".rrd", ".mcap"))
    if save is not None and Path(save).exists():
        raise FileExistsError(f"{save} exists: replay never overwrites a file")
    if src.suffix == ".mcap":
        arrays, meta = read_log(src)
        cfg = logged_config(src, meta)
        _check_rows(src, arrays, cfg)
        if save is not None:
            dst = Path(save)
        else:
            fd, name = tempfile.mkstemp(prefix=f"slung-mj-{src.stem}-", suffix=".rrd")
            os.close(fd)
            dst = Path(name)
            dst.unlink()  # the Rerun file sink creates it
        if cfg.rig.helicopters > 1:  # a formation: each helicopter under its name, drawn from its rig's model
            from ..io.schema import formation_schema
            from .outputs import formation_scene

            spec, model = _formation_model(src, cfg, meta)
            names = [spec.name("helicopter", i) for i in range(len(spec.helicopters))]
            rerun_log.write_rrd(arrays, dst, scene=formation_scene(cfg, model, spec), meta=meta,
                                schema=formation_schema(names))
        else:
            rerun_log.write_rrd(arrays, dst, scene=scene_of(cfg), meta=meta)
        return dst
    check_rrd(src)  # not "saved", nor handed to the viewer, unless it starts as a recording does
    if save is not None:
        shutil.copyfile(src, save)
        return Path(save)
    return src


def render_log(source: Path, output: Path, *, start: float = 0.0, end: float | None = None, fps: int = 30,
               speed: float = 1.0, **video) -> int:
    """Render the recorded states of run ``source`` (folder, .mcap or .npz) to the MP4 ``output``.

    ``start``, ``end``: the part of the run [s of sim time] (default all of it; an ``end`` past the log's is
    its end); ``fps``: frames per second of video; ``speed``: sim seconds per video second (4: a 4x
    time-lapse, 0.5: half speed).  ``video``: ``size``, ``camera``, ``progress`` (a bar counting the frames;
    see :class:`slung_mj.io.video.VideoWriter`).  Raises VideoError naming a bad value.  Returns the number
    of frames.
    """
    from ..io.video import check_timing, render_arrays
    from ..model.build import build_model

    check_timing(fps=fps, speed=speed, start=start, end=end)  # before the log is read
    src = find_log(source, (".mcap", ".npz"))
    arrays, meta = read_log(src)
    cfg = logged_config(src, meta)  # first: a log of another tool is told as such, not as a log without rows
    if "qpos" not in arrays or not len(arrays.get("t", [])):
        raise ConfigError(f"{src}: no recorded MuJoCo states (qpos) to render")
    mount, altitude = _mount_altitude(src, meta)
    if cfg.rig.helicopters > 1:  # a formation: its rig's model, both helicopters and their lines
        model = _formation_model(src, cfg, meta)[1]
    else:
        model = build_model(cfg, mount=mount, position_world=(0.0, 0.0, altitude))
    _check_rows(src, arrays, cfg, nq=model.nq)
    if cfg.rig.helicopters > 1:  # the overlay gives the formation's lead's numbers (its own line's tension)
        from ..io.schema import FORMATION_HELICOPTER_COLUMNS

        lead = meta.get("helicopters", ["helicopter_1"])[0]
        arrays = {**arrays, **{c: arrays[f"{lead}.{c}"] for c in FORMATION_HELICOPTER_COLUMNS
                               if f"{lead}.{c}" in arrays}}
    return render_arrays(model, arrays, output, start=start, end=end, fps=fps, speed=speed, **video)
