"""The trajectory Record (columns of arrays, one row per log tick), the Sink protocol, CSV and NPZ files.

The run loop samples the simulator into a :class:`Record` at the log rate; sinks (CSV here; MCAP, Rerun
and MP4 in their modules) read rows from it and never touch the physics.  Every column has a unit and a
frame, listed in :mod:`slung_mj.io.schema`.
"""
from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Protocol

import numpy as np

from .schema import COLUMNS, VECTORS


class Sink(Protocol):
    """Receives the rows of a run as they are recorded; a context manager that closes itself."""

    def write(self, row: dict[str, float]) -> None:
        """Take one row: name -> value for every :data:`~slung_mj.io.schema.COLUMNS` (floats, SI, units and
        frames as listed there) and :data:`~slung_mj.io.schema.VECTORS` (numpy arrays)."""
        ...

    def close(self) -> None:
        """Finish the output (flush and close what it writes to); no rows after it."""
        ...

    def __enter__(self) -> Sink: ...

    def __exit__(self, *exc) -> None: ...


class SinkBase:
    """The context-manager half of a :class:`Sink`: ``with Sink(...) as s:`` closes it on the way out,
    an exception included, so the file ends properly."""

    def close(self) -> None:  # pragma: no cover - interface
        """Finish the output; each sink implements it."""
        raise NotImplementedError

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class Record(SinkBase):
    """Columns of floats, one row per log tick; :meth:`arrays` gives numpy arrays.

    It passes each row on to its ``sinks``, and closing it closes them.
    """

    def __init__(self, sinks: list[Sink] | None = None):
        self._rows: dict[str, list] = {name: [] for name in (*COLUMNS, *VECTORS)}
        self.sinks = list(sinks or [])

    def __len__(self) -> int:
        return len(self._rows["t"])

    def append(self, row: dict[str, float]) -> None:
        """Add one row (every column and vector channel of :mod:`slung_mj.io.schema`) and pass it to the sinks."""
        for name, col in self._rows.items():
            col.append(row[name])
        for s in self.sinks:
            s.write(row)

    def arrays(self) -> dict[str, np.ndarray]:
        """Scalar columns as shape (T,), array channels as (T, k)."""
        out = {}
        for name, col in self._rows.items():
            if name in VECTORS:
                out[name] = np.array(col, dtype=float) if col else np.zeros((0, 0))
            else:
                out[name] = np.asarray(col, dtype=float)
        return out

    def close(self) -> None:
        """Close the sinks."""
        for s in self.sinks:
            s.close()


class CsvSink(SinkBase):
    """Streams rows to CSV as they come, flushed every ``flush_every`` rows: a crash loses at most those."""

    def __init__(self, path: Path, flush_every: int = 50):
        self.path = Path(path)
        # never overwrite a file already written; the sink owns the handle and closes it in close()
        self._fh = open(self.path, "x", newline="")  # noqa: SIM115
        self._w = csv.writer(self._fh)
        self._w.writerow([f"{n} [{COLUMNS[n][0]}]" for n in COLUMNS])
        self._n = 0
        self._every = flush_every

    def write(self, row: dict[str, float]) -> None:
        self._w.writerow([repr(float(row[n])) for n in COLUMNS])
        self._n += 1
        if self._n % self._every == 0:
            self._fh.flush()

    def close(self) -> None:
        """Flush, fsync and close the file (idempotent)."""
        if not self._fh.closed:
            self._fh.flush()
            os.fsync(self._fh.fileno())
            self._fh.close()


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename: readers never see half a file."""
    path = Path(path)
    tmp = path.with_name(path.name + ".part")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def save_npz(path: Path, arrays: dict[str, np.ndarray], meta: dict) -> None:
    """Trajectory arrays plus units and metadata (JSON in ``__meta__``) as .npz, atomically."""
    import io

    buf = io.BytesIO()
    units = json.dumps({n: (COLUMNS.get(n) or VECTORS[n])[0] for n in arrays})
    np.savez_compressed(buf, **arrays, __units__=np.array(units), __meta__=np.array(json.dumps(meta)))
    write_atomic(path, buf.getvalue())


def load_npz(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """Read a trajectory written by :func:`save_npz`: (arrays, metadata)."""
    with np.load(path) as z:
        meta = json.loads(str(z["__meta__"]))
        arrays = {k: z[k] for k in z.files if not k.startswith("__")}
    return arrays, meta
