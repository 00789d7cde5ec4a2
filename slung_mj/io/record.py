"""The trajectory Record (columns of arrays, one row per log tick), the Sink protocol, CSV and NPZ files.

The run loop samples the simulator into a :class:`Record` at the log rate; sinks (CSV here; MCAP, Rerun
and MP4 in their modules) read rows from it and never touch the physics.  Every column has a unit and a
frame, listed in :mod:`slung_mj.io.schema`.
"""
from __future__ import annotations

import contextlib
import csv
import json
import math
import os
import shutil
import zipfile
from pathlib import Path
from typing import Protocol

import numpy as np

from ..files import dumps, temporary_beside
from .schema import SINGLE, Schema


class Sink(Protocol):
    """Receives the rows of a run as they are recorded; a context manager that closes itself."""

    def write(self, row: dict[str, float]) -> None:
        """Take one row: name -> value for every column of the record's schema (floats, SI, units and
        frames as listed there) and its array channels (numpy arrays)."""
        ...

    def write_block(self, rows: list[dict], columns: dict[str, np.ndarray]) -> None:
        """Take several rows at once, as the rows and as columns (scalars shape (n,), vectors (n, k));
        :class:`SinkBase` writes them one by one."""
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

    def write_block(self, rows: list[dict], columns: dict[str, np.ndarray]) -> None:
        """Several rows at once (see :class:`Sink`); by default one by one through ``write``."""
        for row in rows:
            self.write(row)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class BlockSink(SinkBase):
    """A sink that writes blocks: a single row is a block of one (:meth:`write_block` is the one path)."""

    def write(self, row: dict) -> None:
        self.write_block([row], columns_of([row]))


class LogWriteError(OSError):
    """A log file could not be written (a full or read-only disk): names the file and the system's reason."""

    def __init__(self, path, exc: OSError):
        super().__init__(exc.errno, f"could not write {path}: {exc.strerror or exc}")

    @classmethod
    def with_text(cls, errno: int | None, text: str) -> LogWriteError:
        """The error with its message as written (``strerror``), e.g. several files' messages joined."""
        err = cls.__new__(cls)
        OSError.__init__(err, errno, text)
        return err

    def __reduce__(self):  # pickles (the log writer process sends it) with its message as it is
        return (LogWriteError.with_text, (self.errno, self.strerror))


def columns_of(rows: list[dict], names=None, schema: Schema = SINGLE) -> dict[str, np.ndarray]:
    """The rows as columns: each scalar (n,), each vector (n, k) (float64), ``schema`` saying which is which.
    Raises ValueError naming a vector whose length changes between rows."""
    out = {}
    n = len(rows)
    vectors = schema.vectors
    for name in names or rows[0].keys():
        if name in vectors:
            vals = [np.asarray(r[name], dtype=float).ravel() for r in rows]
            widths = {v.size for v in vals}
            if len(widths) > 1:
                raise ValueError(f"{name}: {sorted(widths)} values in different rows; a channel keeps its length")
            out[name] = np.array(vals, dtype=float).reshape(n, -1)
        else:
            out[name] = np.fromiter((r[name] for r in rows), dtype=float, count=n)
    return out


#: rows a Record gives its sinks at once (a salvage writes its files again in the same blocks)
BLOCK_ROWS = 50


class Record(SinkBase):
    """Columns of floats, one row per log tick, passed on to the ``sinks``; closing it closes them.

    ``keep=True`` also holds every row in memory for :meth:`arrays`; with ``keep=False`` it holds only the
    running extremes the summary needs (:meth:`max_abs`, :meth:`nanmax`), so its memory does not grow with
    the run, and the sinks (the NPZ among them) have the data.

    The sinks get the rows in blocks of ``block`` rows (:meth:`Sink.write_block`, columns built once for all
    of them), and the last, shorter block at :meth:`flush` or :meth:`close`: every sink has the same rows.

    ``tracked``: the scalar columns whose last value, maximum and largest magnitude are kept (:meth:`last`,
    :meth:`nanmax`, :meth:`max_abs`; default every column; the others answer None).  ``schema``: the rows'
    layout (:class:`~slung_mj.io.schema.Schema`; the sinks must take the same).
    """

    def __init__(self, sinks: list[Sink] | None = None, *, keep: bool = True, block: int = BLOCK_ROWS,
                 tracked: tuple[str, ...] | None = None, schema: Schema = SINGLE):
        self.schema = schema
        self._rows: dict[str, list] | None = {name: [] for name in schema.names} if keep else None
        self._tracked = tuple(schema.columns) if tracked is None else tuple(tracked)
        for name in self._tracked:
            if name not in schema.columns:
                raise ValueError(f"tracked column {name!r}: not a scalar column of the record's schema")
        self.sinks = list(sinks or [])
        self._block = max(1, int(block))
        self._pending: list[dict] = []
        self.close_errors: list[str] = []
        self._n = 0
        self._last: dict[str, float] = {}
        self._max: dict[str, float] = {}
        self._max_abs: dict[str, float] = {}

    def __len__(self) -> int:
        return self._n

    @property
    def keep(self) -> bool:
        """Whether every row is held in memory (for :meth:`arrays`)."""
        return self._rows is not None

    def append(self, row: dict[str, float]) -> None:
        """Add one row (every column and vector channel of :mod:`slung_mj.io.schema`) and pass it to the sinks."""
        if self._rows is not None:
            for name, col in self._rows.items():
                col.append(row[name])
        for name in self._tracked:
            v = row[name]
            self._last[name] = v
            if v == v:  # not NaN
                if not v <= self._max.get(name, -math.inf):
                    self._max[name] = v
                if not abs(v) <= self._max_abs.get(name, -math.inf):
                    self._max_abs[name] = abs(v)
        self._n += 1
        if self.sinks:
            self._pending.append(row)
            if len(self._pending) >= self._block:
                self.flush()

    def flush(self) -> None:
        """Pass the rows not yet written to every sink."""
        rows, self._pending = self._pending, []
        if not rows:
            return
        errors = write_block_to(self.sinks, rows, columns_of(rows, self.schema.names, self.schema))
        if errors:
            raise errors[0]

    def last(self, name: str) -> float | None:
        """The latest value of scalar column ``name`` (None before the first row)."""
        return self._last.get(name)

    def nanmax(self, name: str) -> float | None:
        """The largest value of scalar column ``name`` so far, NaN ignored (None if there is none)."""
        return self._max.get(name)

    def max_abs(self, name: str) -> float | None:
        """The largest magnitude of scalar column ``name`` so far, NaN ignored (None if there is none)."""
        return self._max_abs.get(name)

    def arrays(self) -> dict[str, np.ndarray]:
        """Scalar columns as shape (T,), array channels as (T, k) (``keep=True`` only)."""
        if self._rows is None:
            raise RuntimeError("this Record keeps no rows (keep=False): read them from its files")
        out = {}
        for name, col in self._rows.items():
            if name in self.schema.vectors:
                out[name] = np.array(col, dtype=float) if col else np.zeros((0, 0))
            else:
                out[name] = np.asarray(col, dtype=float)
        return out

    def close(self) -> None:
        """Write the last rows and close the sinks, each of them even if another failed.  A sink that cannot
        finish its file (a full disk) is noted in :attr:`close_errors` and the others still close; any
        other error is raised after all are closed."""
        self.close_errors: list[str] = []
        try:
            self.flush()
        except LogWriteError as exc:
            self.close_errors.append(exc.strerror)
        finally:
            errors, first = close_sinks(self.sinks)
            self.close_errors += errors
        if first is not None:
            raise first


def _sink_name(sink) -> str:
    return str(getattr(sink, "path", type(sink).__name__))


def write_block_to(sinks: list[Sink], rows: list[dict], columns: dict[str, np.ndarray]) -> list[LogWriteError]:
    """Give each sink the block (``write_block``, or row by row for a sink with only ``write``).  A sink that
    cannot write (an OSError: a full or read-only disk) does not keep the others from the rows: its error,
    naming its file, is returned with the others'.  Any other error is raised at once."""
    errors: list[LogWriteError] = []
    for s in sinks:
        try:
            if hasattr(s, "write_block"):
                s.write_block(rows, columns)
            else:  # a sink with only the one-row method
                for r in rows:
                    s.write(r)
        except LogWriteError as exc:  # named already (the log writer process's sinks)
            errors.append(exc)
        except OSError as exc:
            errors.append(LogWriteError(_sink_name(s), exc))
    return errors


def close_sinks(sinks: list[Sink]) -> tuple[list[str], BaseException | None]:
    """Close every sink, each even if another failed.  Returns the messages of those that could not finish
    their file (an OSError, named), and the first other error (None if there was none)."""
    errors: list[str] = []
    first = None
    for s in sinks:
        try:
            s.close()
        except LogWriteError as exc:  # named already (the log writer process's sinks)
            errors.append(exc.strerror)
        except OSError as exc:
            errors.append(LogWriteError(_sink_name(s), exc).strerror)
        except BaseException as exc:  # noqa: BLE001 - the caller raises it, once every sink is closed
            first = first or exc
    return errors, first


#: the file in an NpzSink's channel folder that gives each vector channel's width (values per row)
WIDTHS_FILE = "widths.json"


def rows_of(columns: dict[str, np.ndarray], schema: Schema = SINGLE) -> list[dict]:
    """A block's rows as the sinks take them (the inverse of :func:`columns_of`): floats for the scalar
    columns, arrays for the vectors."""
    n = len(columns["t"])
    lists = {k: (v if k in schema.vectors else v.tolist()) for k, v in columns.items()}
    return [{k: v[i] for k, v in lists.items()} for i in range(n)]


def read_channels(folder: Path, names=None, schema: Schema = SINGLE) -> dict[str, np.ndarray]:
    """The rows an :class:`NpzSink`'s channel folder holds whole (every channel has them), as columns: what a
    run whose writer died had written.  Empty columns if no row was written."""
    folder = Path(folder)
    names = tuple(names or schema.names)
    vectors = schema.vectors
    widths_file = folder / WIDTHS_FILE
    widths = json.loads(widths_file.read_text()) if widths_file.exists() else {}
    counts = []
    for n in names:
        width = widths.get(n, 0) if n in vectors else 1
        if width:
            counts.append((folder / f"{n}.f64").stat().st_size // (8 * width))
    rows = min(counts) if widths and counts else 0
    out = {}
    for n in names:
        width = widths.get(n, 0) if n in vectors else 1
        data = np.fromfile(folder / f"{n}.f64", dtype=float, count=rows * width)
        out[n] = data.reshape(rows, width) if n in vectors else data
    return out


class NpzSink(BlockSink):
    """Streams the rows to ``trajectory.npz``: each channel is appended to a raw float64 file in a folder
    beside it as the run goes; :meth:`close` assembles the .npz (deflated, as ``np.savez_compressed`` writes it,
    at zlib's fastest level: float data hardly compresses further, and the run waits for this) one channel at a
    time, atomically, and removes the folder.  Memory does not grow with the run.  ``schema``: the rows'
    layout."""

    def __init__(self, path: Path, meta: dict, *, durable: bool = False, schema: Schema = SINGLE):
        self.path = Path(path)
        if self.path.exists():
            raise FileExistsError(f"{self.path} exists: a run never overwrites a file")
        self.meta = meta
        #: flush each block to the channel files at once: for a sink in the log writer process, whose death the
        #: run outlives and mends from those files (slung_mj.io.salvage); in the run's own process the buffers
        #: are written at close, whatever ended the run
        self.durable = durable
        self._dir = self.path.with_name(self.path.name + ".parts")
        self._dir.mkdir()
        self.schema = schema
        self._names = schema.names
        self._fh = {n: open(self._dir / f"{n}.f64", "wb") for n in self._names}  # noqa: SIM115 - closed in close()
        self._width: dict[str, int] = {}
        self._widths_saved = False
        self._n = 0
        self._closed = False

    def write_block(self, rows: list[dict], columns: dict[str, np.ndarray]) -> None:
        blobs = {}
        for n in self._names:
            a = columns[n]
            if n in self.schema.vectors and self._width.setdefault(n, a.shape[1]) != a.shape[1]:
                raise ValueError(f"{n}: {a.shape[1]} values in these rows, {self._width[n]} before")
            blobs[n] = np.ascontiguousarray(a, dtype=float).tobytes()
        if not self._widths_saved:  # what a salvage needs to read the channels back (slung_mj.io.salvage)
            (self._dir / WIDTHS_FILE).write_text(json.dumps(self._width))
            self._widths_saved = True
        for n, b in blobs.items():  # a failure part-way leaves some channels longer: close() keeps _n rows
            self._fh[n].write(b)
            if self.durable:
                self._fh[n].flush()
        self._n += len(rows)

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        errors = []
        for fh in self._fh.values():
            try:
                fh.close()
            except OSError as exc:  # its buffered tail could not be written: the rows counted are on disk
                errors.append(exc)
        fd, tmp = temporary_beside(self.path)  # nothing planted at a predictable name is followed
        os.close(fd)
        try:
            self._assemble(tmp)
        except BaseException:
            tmp.unlink(missing_ok=True)  # never a trajectory.npz that is not whole
            raise
        if errors:
            raise errors[0]

    def _assemble(self, tmp: Path) -> None:
        """The .npz from the rows every channel holds (``_n``; a failed write may have left some longer)."""
        units = json.dumps({n: self.schema.unit_doc(n)[0] for n in self._names})
        vectors = self.schema.vectors
        with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
            for n in self._names:
                width = self._width.get(n, 0) if n in vectors else 1
                data = np.fromfile(self._dir / f"{n}.f64", dtype=float, count=self._n * width)
                if data.size < self._n * width:
                    raise OSError(f"{self._dir / n}.f64: {data.size} values, {self._n * width} written")
                if n in vectors:
                    data = data.reshape(self._n, self._width.get(n, 0)) if self._n else np.zeros((0, 0))
                _zip_array(zf, n, data)
            _zip_array(zf, "__units__", np.array(units))
            _zip_array(zf, "__meta__", np.array(dumps(self.meta)))
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, self.path)
        shutil.rmtree(self._dir)


def _zip_array(zf: zipfile.ZipFile, name: str, data: np.ndarray) -> None:
    with zf.open(f"{name}.npy", "w", force_zip64=True) as fh:
        np.lib.format.write_array(fh, np.asanyarray(data), allow_pickle=False)


class CsvSink(BlockSink):
    """Streams rows to CSV as they come, flushed after each block (the Record's 50 rows): a crash loses at
    most the block being written, and never leaves part of a row.  It holds the scalar columns of ``schema``."""

    def __init__(self, path: Path, schema: Schema = SINGLE):
        self.path = Path(path)
        self._columns = tuple(schema.columns)
        # never overwrite a file already written; the sink owns the handle and closes it in close()
        self._fh = open(self.path, "x", newline="")  # noqa: SIM115
        csv.writer(self._fh).writerow([f"{n} [{schema.columns[n][0]}]" for n in self._columns])
        self._n = 0

    def write_block(self, rows: list[dict], columns: dict[str, np.ndarray]) -> None:
        # the same text as csv.writer with repr(): shortest round-trip floats, "\r\n" line ends
        m = np.column_stack([columns[n] for n in self._columns]).tolist()
        self._fh.flush()
        end = self._fh.tell()
        try:
            self._fh.write("".join(",".join(map(repr, r)) + "\r\n" for r in m))
            self._fh.flush()
        except OSError:
            # a full disk: cut the file back to its last whole row, so that it never ends mid-row
            self._fh = _reopen_truncated(self._fh, end)
            raise
        self._n += len(rows)

    def close(self) -> None:
        """Flush, fsync and close the file (idempotent)."""
        if not self._fh.closed:
            self._fh.flush()
            os.fsync(self._fh.fileno())
            self._fh.close()


def _reopen_truncated(fh, size: int):
    """Drop what the text file ``fh`` could not write (its buffer) and cut the file to ``size`` bytes; returns a
    handle open at its end."""
    path = fh.name
    with contextlib.suppress(OSError):
        fh.close()  # its buffer cannot be written either; the file is cut below
    fd = os.open(path, os.O_WRONLY)
    try:
        os.ftruncate(fd, size)
    finally:
        os.close(fd)
    return open(path, "a", newline="")  # noqa: SIM115 - the sink closes it


def load_npz(path: Path) -> tuple[dict[str, np.ndarray], dict]:
    """Read a trajectory written by :class:`NpzSink`: (arrays, metadata)."""
    with np.load(path) as z:
        meta = json.loads(str(z["__meta__"]))
        arrays = {k: z[k] for k in z.files if not k.startswith("__")}
    return arrays, meta
