"""Files every layer writes: atomic replacement and strict JSON.

``write_atomic`` is how slung-mj writes a file that readers may look at while it is written (``summary.json``,
``config.json``, the autopilot cache): readers see the old file or the whole new one, never half of one.
``to_json`` / ``dumps`` write strict JSON (RFC 8259): a non-finite number, which Python's ``json`` would
write as the bare words ``NaN`` or ``Infinity`` that strict parsers reject, is written as ``null``. In
slung-mj's outputs ``null`` always means "no value": not computed, not defined for this run (a load-free
run's tension ratio), or not finite (a diverged run's last state).
"""
from __future__ import annotations

import contextlib
import json
import math
import os
from pathlib import Path
from typing import Any

__all__ = ["temporary_beside", "write_atomic", "to_json", "dumps"]


def _umask() -> int:
    # os.umask can only be read by setting it; the process is single-threaded where files are written, and
    # the value is put back at once
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def temporary_beside(path: str | os.PathLike) -> tuple[int, Path]:
    """A new, empty temporary file in ``path``'s folder, to be renamed over ``path``: (open descriptor, path).

    It is created exclusively (``O_CREAT | O_EXCL``, through :func:`tempfile.mkstemp`) with a unique name, so a
    link planted at a predictable name cannot redirect the write, and two writers of the same file never share
    a temporary. It gets the mode a plain ``open(path, "w")`` would give (0666 less the umask), not
    ``mkstemp``'s 0600.
    """
    import tempfile  # here: tempfile imports shutil, random and the compressors, which start-up need not

    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~_umask())
    except BaseException:
        os.close(fd)
        os.unlink(tmp)
        raise
    return fd, Path(tmp)


def write_atomic(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename: readers never see half a file.

    The data goes to a :func:`temporary_beside` file; ``os.replace`` then renames it over ``path``: a symbolic
    link at ``path`` is itself replaced, never followed, so its target is untouched.
    """
    fd, tmp = temporary_beside(path)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def to_json(obj: Any) -> Any:
    """``obj`` with every non-finite float replaced by ``None`` (recursively, through dicts, lists, tuples
    and NumPy scalars and arrays), ready for ``json.dumps(..., allow_nan=False)``."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: to_json(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_json(v) for v in obj]
    tolist = getattr(obj, "tolist", None)  # NumPy scalars and arrays, without importing NumPy here
    if tolist is not None and type(obj).__module__ == "numpy":
        return to_json(tolist())
    return obj


def dumps(obj: Any, **kwargs) -> str:
    """Strict JSON text of ``obj`` (``json.dumps``' keywords apply): non-finite numbers become ``null``."""
    return json.dumps(to_json(obj), allow_nan=False, **kwargs)
