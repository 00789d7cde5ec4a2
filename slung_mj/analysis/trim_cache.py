"""Solved trims kept on disk, so that a command-line run of a configuration trimmed before starts without
importing ``scipy.optimize`` (0.4-0.5 s of a 0.8-1.3 s start-up) or solving again.

An entry is the solver's answer (the trim's unknowns, exact: JSON keeps a double's every digit) under a key
that names everything the answer depends on: the configuration, the flight condition, the solver's start and
tolerance, and the package's own files (its Python, C, compiled and data files, hashed once per process: an
edited model never reads an older model's trim).  An answer read back is evaluated once more by the residual of
the simulator in hand and used only if that residual is a trim (:func:`slung_mj.analysis.trim._converged`):
physics changed in memory (a test's monkeypatch) solves again.  The run that reads an entry is bit-identical
to the run that wrote it: the trim's state is set from the same numbers by the same code.

The folder is ``$SLUNG_MJ_CACHE/trim`` (``~/.cache/slung-mj/trim`` by default; see
:func:`slung_mj.env.cache_dir`); a folder that cannot be written leaves runs uncached, quietly.
"""
from __future__ import annotations

import functools
import hashlib
import json
import logging
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from .. import __version__
from ..env import cache_dir
from ..files import dumps, write_atomic

_log = logging.getLogger("slung_mj.analysis")

#: the package's files whose content a trim depends on
_SOURCE_SUFFIXES = (".py", ".c", ".h", ".so", ".pyd", ".toml", ".xml")


@functools.lru_cache(maxsize=1)
def source_hash() -> str:
    """SHA-256 (hex) of the package's own files and its MJCF (:data:`_SOURCE_SUFFIXES`, in path order), and its
    version."""
    from ..model.build import MJCF_DIR

    h = hashlib.sha256(__version__.encode())
    for root in (Path(__file__).resolve().parents[1], Path(MJCF_DIR)):
        for path in sorted(p for p in root.rglob("*") if p.suffix in _SOURCE_SUFFIXES and p.is_file()):
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def key(config: dict, condition: dict, x0: np.ndarray, reference: np.ndarray | None, tol: float) -> str:
    """The entry's name: SHA-256 (hex) of the trim's inputs and :func:`source_hash`."""
    body = {"config": config, "condition": condition, "x0": np.asarray(x0, dtype=float).tolist(),
            "reference": None if reference is None else np.asarray(reference, dtype=float).tolist(), "tol": tol,
            "source": source_hash()}
    return hashlib.sha256(dumps(body, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def folder() -> Path:
    """``trim`` in the cache folder (:func:`slung_mj.env.cache_dir`)."""
    return cache_dir() / "trim"


def read(name: str, size: int) -> SimpleNamespace | None:
    """The cached answer ``name`` (``x``: ``size`` finite numbers) as the solver's result (``x``, ``message``), or
    None where there is none or it is not one (unreadable, another key's, the wrong length)."""
    path = folder() / f"{name}.json"
    try:
        data = json.loads(path.read_text())
        x = np.array(data["x"], dtype=float)
        if data.get("key") != name or x.shape != (size,) or not np.all(np.isfinite(x)):
            raise ValueError("not this trim's answer")
    except FileNotFoundError:
        return None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        _log.warning("trim cache %s unreadable (%s): solving again", path, exc)
        return None
    return SimpleNamespace(x=x, message=f"the cached trim {path}")


def write(name: str, x: np.ndarray) -> None:
    """Keep the answer ``x`` as ``name``; a cache folder that cannot be written is passed over."""
    path = folder() / f"{name}.json"
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, dumps({"key": name, "x": np.asarray(x, dtype=float).tolist()}).encode())
    except OSError as exc:
        _log.debug("trim cache %s not written: %s", path, exc)


__all__ = ["source_hash", "key", "folder", "read", "write"]
