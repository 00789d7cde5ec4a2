"""Replaying a run from its files: find the log in a run folder, read it, convert an MCAP to a Rerun
recording, render the recorded MuJoCo states to MP4 (no re-simulation)."""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..config import ConfigError, from_dict


def find_log(source: Path, suffixes: tuple[str, ...]) -> Path:
    """The ``trajectory<suffix>`` of run folder ``source`` (first suffix found), or ``source`` itself if it is
    such a file.  Raises FileNotFoundError or ConfigError naming what is expected."""
    source = Path(source)
    if source.is_dir():
        for suffix in suffixes:
            cand = source / f"trajectory{suffix}"
            if cand.exists():
                return cand
        raise FileNotFoundError(f"{source}: no trajectory{'/'.join(suffixes)} in this run folder")
    if not source.exists():
        raise FileNotFoundError(f"{source}: no such run folder or file")
    if source.suffix not in suffixes:
        raise ConfigError(f"{source}: expected a run folder or a {' or '.join(suffixes)} file")
    return source


def read_log(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """(arrays, metadata) of a ``.mcap`` or ``.npz`` trajectory written by slung-mj."""
    path = Path(path)
    if path.suffix == ".mcap":
        from ..io.mcap_log import read_record

        return read_record(path)
    from ..io.record import load_npz

    return load_npz(path)


def rerun_recording(source: Path, save: Path | None = None) -> Path:
    """A Rerun recording of run ``source`` (folder, .rrd or .mcap): an MCAP is converted (to ``save``, or to a
    new file in the temporary folder, never beside the user's input); an .rrd is copied to ``save`` if given.
    Never overwrites a file."""
    from ..io import rerun_log
    from ..io.schema import scene_info

    src = find_log(source, (".rrd", ".mcap"))
    if save is not None and Path(save).exists():
        raise FileExistsError(f"{save} exists: replay never overwrites a file")
    if src.suffix == ".mcap":
        arrays, meta = read_log(src)
        if save is not None:
            dst = Path(save)
        else:
            fd, name = tempfile.mkstemp(prefix=f"slung-mj-{src.stem}-", suffix=".rrd")
            os.close(fd)
            dst = Path(name)
            dst.unlink()  # the Rerun file sink creates it
        rerun_log.write_rrd(arrays, dst, scene=scene_info(from_dict(meta["config"])), meta=meta)
        return dst
    if save is not None:
        shutil.copyfile(src, save)
        return Path(save)
    return src


def render_log(source: Path, output: Path, **video) -> int:
    """Render the recorded states of run ``source`` (folder, .mcap or .npz) to the MP4 ``output``.

    ``video``: ``size``, ``camera``, ``progress`` (see :func:`slung_mj.io.video.render_arrays`).  Returns the
    number of frames.
    """
    from ..io.video import render_arrays
    from ..model.build import build_model

    src = find_log(source, (".mcap", ".npz"))
    arrays, meta = read_log(src)
    if "qpos" not in arrays or not len(arrays.get("t", [])):
        raise ConfigError(f"{src}: no recorded MuJoCo states (qpos) to render")
    cfg = from_dict(meta["config"])
    model = build_model(cfg, mount=meta.get("mount", "free"), position_world=(0.0, 0.0, meta.get("altitude", 30.0)))
    return render_arrays(model, arrays, output, **video)
