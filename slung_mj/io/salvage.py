"""Bringing a run's log files back into agreement after their writer failed.

A run's files (CSV, MCAP, Rerun, NPZ) get the same rows in the same blocks.  If the log writer process dies
(killed, out of memory) or a sink raises part-way through a block, they do not: the CSV may hold more rows
than the MCAP, the MCAP has no footer, the NPZ was never assembled.  :func:`salvage` makes them agree again
on the rows that the NPZ (or its channel folder, where the writer died before assembling it) holds whole:
it assembles the NPZ from those rows and writes every other file again from the same rows with the same
sink class and arguments, so each file is what a run that ended there would have written.  (The NPZ is the
reference because its channels are raw float64 appended block by block: nothing in it is lost to a
compressor's or a chunk's buffer.)  A viewer the run streamed to is not streamed to again.
"""
from __future__ import annotations

import contextlib
import os
import shutil
from pathlib import Path

import numpy as np

from .record import BLOCK_ROWS, load_npz, read_channels, rows_of
from .schema import SINGLE, Schema


def _file_of(spec: tuple) -> Path | None:
    _, args, _ = spec
    return Path(args[0]) if args and args[0] is not None else None


def _reference_rows(npz: Path, schema: Schema) -> tuple[dict[str, np.ndarray], Path | None]:
    """The rows the NPZ holds, and the channel folder they were read from (moved aside, to be removed once
    every file is written again; None when the NPZ was whole and stays as it is)."""
    parts = npz.with_name(npz.name + ".parts")
    if parts.is_dir():  # the writer died before assembling it: its channels are the only whole copy
        aside = parts.with_name(parts.name + ".salvaging")
        os.replace(parts, aside)
        return read_channels(aside, schema=schema), aside
    if npz.exists():
        return load_npz(npz)[0], None
    # no row reached it (the writer died before its first block)
    return {n: np.zeros((0, 0)) if n in schema.vectors else np.zeros(0) for n in schema.names}, None


def salvage(specs: list[tuple]) -> tuple[int, float | None]:
    """Make the run's log files agree (see the module docstring).

    Args:
        specs: the run's file sinks as ``("module:Class", args, kwargs)`` with the file as the first argument,
            as the run opened them (:func:`slung_mj.runs.outputs.sink_specs`); the NPZ's among them.

    Returns:
        The number of rows every file now holds, and the time of the last [s] (None if there is none).
    """
    from .writer import resolve

    npz_spec = next(s for s in specs if _file_of(s) is not None and _file_of(s).suffix == ".npz")
    schema = npz_spec[2].get("schema", SINGLE)  # the rows' layout, as the run opened its sinks with it
    columns, aside = _reference_rows(_file_of(npz_spec), schema)
    n = len(columns["t"])
    whole = aside is None and _file_of(npz_spec).exists()  # an NPZ the writer finished is the reference itself
    for spec in [s for s in specs if s is not npz_spec] + ([] if whole else [npz_spec]):
        name, args, kwargs = spec
        path = _file_of(spec)
        if path is None:  # a live viewer only: nothing on disk to mend
            continue
        for stale in (path, path.with_name(path.name + ".part")):
            with contextlib.suppress(FileNotFoundError):
                stale.unlink()
        kwargs = {k: v for k, v in kwargs.items() if k not in ("spawn", "connect")}
        with resolve(name)(*args, **kwargs) as sink:
            for i in range(0, n, BLOCK_ROWS):
                block = {k: v[i:i + BLOCK_ROWS] for k, v in columns.items()}
                sink.write_block(rows_of(block, schema), block)
    if aside is not None:  # every file holds its rows now
        shutil.rmtree(aside)
    return n, (float(columns["t"][-1]) if n else None)
