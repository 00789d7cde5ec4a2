"""The environment variables slung-mj reads, each validated where it is read.

A bad value raises :class:`~slung_mj.config.ConfigError` (exit 2 on the command line) that names the
variable, its value and what is allowed, instead of a ValueError from deep inside a run or a silent
fallback.  An empty value counts as unset, as it always has.

* ``SLUNG_MJ_RRD_FLUSH_TIMEOUT``: how long closing an .rrd file waits for the Rerun SDK [s]
  (:func:`rrd_flush_timeout`).
* ``MUJOCO_GL``: MuJoCo's OpenGL backend, which mujoco reads when it is first imported (:func:`mujoco_gl`).
* ``SLUNG_MJ_CACHE``: the cache folder of the autopilot's gain schedules (:func:`cache_folder`).

``SLUNG_MJ_HOTPATH`` is read and checked in :mod:`slung_mj.model.hotpath`; ``SLUNG_MJ_DEBUG`` takes any value.
"""
from __future__ import annotations

import math
import os
import platform
from pathlib import Path

from .config import ConfigError

RRD_FLUSH_TIMEOUT = "SLUNG_MJ_RRD_FLUSH_TIMEOUT"
#: its default and largest value [s]: beyond an hour a stuck SDK is no longer told from a slow disk
RRD_FLUSH_TIMEOUT_DEFAULT = 30.0
RRD_FLUSH_TIMEOUT_MAX = 3600.0

#: MUJOCO_GL values that turn mujoco's rendering off, and those that mean its default (glfw), as
#: mujoco 3's ``mujoco/rendering/classic/gl_context.py`` reads them (lower case, stripped)
GL_OFF = ("disable", "disabled", "off", "false", "0")
GL_DEFAULT = ("enable", "enabled", "on", "true", "1")


def gl_backends() -> tuple[str, ...]:
    """The OpenGL backends mujoco offers on this system (it refuses any other MUJOCO_GL at import)."""
    return {"Linux": ("osmesa", "egl", "glfw", "glx"), "Windows": ("glfw", "wgl"),
            "Darwin": ("glfw", "cgl")}.get(platform.system(), ("glfw",))


def rrd_flush_timeout() -> float:
    """``SLUNG_MJ_RRD_FLUSH_TIMEOUT`` [s]: 30 when unset or empty, else a number of seconds above 0 and at most
    3600 (a trailing ``s`` allowed)."""
    raw = os.environ.get(RRD_FLUSH_TIMEOUT, "")
    text = raw.strip().removesuffix("s").strip()
    if not text:
        return RRD_FLUSH_TIMEOUT_DEFAULT
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not 0.0 < value <= RRD_FLUSH_TIMEOUT_MAX:  # NaN and inf fail here too
        raise ConfigError(f"{RRD_FLUSH_TIMEOUT} = {raw!r}: allowed a number of seconds above 0 and at most "
                          f"{RRD_FLUSH_TIMEOUT_MAX:g} (e.g. 30 or 120s), or unset for "
                          f"{RRD_FLUSH_TIMEOUT_DEFAULT:g} s")
    return value


def mujoco_gl(render: bool) -> str | None:
    """``MUJOCO_GL`` as mujoco reads it (stripped, lower case), or None when unset or empty.

    Raises ConfigError for a value mujoco would refuse when first imported, and, when the caller is about to
    ``render``, for one that turns rendering off.
    """
    raw = os.environ.get("MUJOCO_GL", "")
    value = raw.strip().lower()
    if not value:
        return None
    backends = gl_backends()
    if value in GL_OFF:
        if render:
            raise ConfigError(f"MUJOCO_GL = {raw!r} turns MuJoCo's rendering off, and this renders; allowed "
                              f"here: {', '.join(backends)} (or unset it, or give --gl)")
        return value
    if value not in backends and value not in GL_DEFAULT:
        raise ConfigError(f"MUJOCO_GL = {raw!r}: unknown; allowed: {', '.join(backends)}, or disable (no "
                          "rendering), or unset it")
    return value


def cache_folder(value: str | None, name: str = "SLUNG_MJ_CACHE") -> Path | None:
    """The cache folder that environment variable ``name`` (its ``value``) names, or None when unset or empty.

    Allowed: an absolute path of a folder, or of one not made yet whose nearest existing parent is a folder.
    A relative path is refused: it would name another folder in every working directory (a sweep's workers,
    a notebook).
    """
    if not value:
        return None
    path = Path(value)
    allowed = "allowed: the absolute path of a folder (made if missing), or unset for ~/.cache/slung-mj"
    if not path.is_absolute():
        raise ConfigError(f"{name} = {value!r}: a relative path; {allowed}")
    try:
        existing = next(p for p in (path, *path.parents) if p.exists())
        if not existing.is_dir():
            where = "is" if existing == path else f"is below {existing}, which is"
            raise ConfigError(f"{name} = {value!r}: {where} a file, not a folder; {allowed}")
    except OSError:  # a parent we may not look into: the cache's own write reports it (and runs uncached)
        pass
    return path


def cache_dir() -> Path:
    """The cache folder: ``$SLUNG_MJ_CACHE``, or ``~/.cache/slung-mj`` where it is unset; a value that names no
    folder raises ConfigError (:func:`cache_folder` says what is allowed)."""
    env = cache_folder(os.environ.get("SLUNG_MJ_CACHE"))
    return env if env else Path.home() / ".cache" / "slung-mj"
