"""The gain schedule: the designs of :mod:`.design` at each airspeed of ``autopilot.schedule_speeds``,
interpolated linearly in airspeed, and its cache.

The schedule is computed by :func:`design_schedule` (``slung-mj autopilot design``) and cached as a JSON file
keyed to everything the design depends on (:func:`schedule_key`): the airframe, sling, load, hook,
environment, the actuator lag, the speeds, the design weights and the package version.  A run with
``controller = "autopilot"`` reads the cache, or designs and caches the schedule when it is missing (a few
seconds).  The cache folder is ``$SLUNG_MJ_CACHE`` or ``~/.cache/slung-mj``; a cache that cannot be
written only costs the design time.
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...config import Config, to_dict
from ...files import dumps, write_atomic
from . import design

_log = logging.getLogger("slung_mj.autopilot")
#: raise when the design method changes, so that old caches are not used
DESIGN_VERSION = 2
#: the loops' delay in the margins: half a control period at 100 Hz (zero-order hold)
HOLD_DELAY = 0.005


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("slung-mj")
    except PackageNotFoundError:  # pragma: no cover - source checkout without install
        return "unknown"


def schedule_key(cfg: Config) -> str:
    """SHA-256 (hex, 16 characters) of what the design depends on."""
    ap = cfg.autopilot
    data = {"airframe": to_dict(cfg.airframe), "sling": to_dict(cfg.sling), "load": to_dict(cfg.load),
            "hook": to_dict(cfg.hook), "environment": to_dict(cfg.environment),
            "actuator_lag": ap.actuator_lag, "speeds": list(ap.schedule_speeds), "sensor_delay": ap.sensor_delay,
            "scales": design.SCALES, "forward_scales": design.FORWARD_SCALES, "control_scales": design.CONTROL_SCALES,
            "velocity_scales": design.VELOCITY_SCALES, "attitude_scales": design.ATTITUDE_SCALES,
            "version": DESIGN_VERSION,
            "package": _version()}
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


@dataclass
class Schedule:
    """Design points over airspeed; :meth:`at` interpolates.  Arrays SI, gains on :attr:`states`."""

    key: str
    speeds: np.ndarray  # (n,) [m/s]
    states: tuple[str, ...]
    gains: dict[str, np.ndarray]  # variant -> (n, 4, len(states))
    trim_controls: np.ndarray  # (n, 4) [rad]
    trim_attitude: np.ndarray  # (n, 2) phi, theta [rad]
    trim_velocity_body: np.ndarray  # (n, 3) [m/s]
    trim_cable: np.ndarray  # (n, 2) [rad]
    analysis: list[dict]  # per speed: variant -> closed-loop analysis
    pendulum_frequency: list[float | None]
    pendulum_damping_open: list[float | None]
    has_load: bool

    def at(self, speed: float) -> dict:
        """The schedule at airspeed ``speed`` [m/s] (linear interpolation, held beyond the ends)."""
        s = self.speeds
        if len(s) == 1 or speed <= s[0]:
            i, t = 0, 0.0
        elif speed >= s[-1]:
            i, t = len(s) - 2, 1.0
        else:
            i = int(np.searchsorted(s, speed) - 1)
            t = (speed - s[i]) / (s[i + 1] - s[i])
        j = min(i + 1, len(s) - 1)

        def lerp(a):
            return a[i] + t * (a[j] - a[i])

        return {"gains": {v: lerp(k) for v, k in self.gains.items()}, "trim_controls": lerp(self.trim_controls),
                "trim_attitude": lerp(self.trim_attitude), "trim_velocity_body": lerp(self.trim_velocity_body),
                "trim_cable": lerp(self.trim_cable)}

    def to_json(self) -> dict:
        return {"key": self.key, "design_version": DESIGN_VERSION, "speeds": self.speeds.tolist(),
                "states": list(self.states), "gains": {v: k.tolist() for v, k in self.gains.items()},
                "trim_controls": self.trim_controls.tolist(), "trim_attitude": self.trim_attitude.tolist(),
                "trim_velocity_body": self.trim_velocity_body.tolist(), "trim_cable": self.trim_cable.tolist(),
                "analysis": self.analysis, "pendulum_frequency": self.pendulum_frequency,
                "pendulum_damping_open": self.pendulum_damping_open, "has_load": self.has_load}

    @classmethod
    def from_json(cls, d: dict) -> Schedule:
        return cls(key=d["key"], speeds=np.array(d["speeds"]), states=tuple(d["states"]),
                   gains={v: np.array(k) for v, k in d["gains"].items()},
                   trim_controls=np.array(d["trim_controls"]), trim_attitude=np.array(d["trim_attitude"]),
                   trim_velocity_body=np.array(d["trim_velocity_body"]), trim_cable=np.array(d["trim_cable"]),
                   analysis=d["analysis"], pendulum_frequency=d["pendulum_frequency"],
                   pendulum_damping_open=d["pendulum_damping_open"], has_load=d["has_load"])


def design_schedule(cfg: Config) -> Schedule:
    """Design every point of ``cfg.autopilot.schedule_speeds`` (a trim and two linearisations each)."""
    from ...analysis.trim import TrimError

    points = []
    for v in sorted(cfg.autopilot.schedule_speeds):
        try:
            points.append(design.design_point(cfg, v, delay=HOLD_DELAY + cfg.autopilot.sensor_delay))
        except TrimError as exc:  # beyond the power or control limits with this load: the schedule ends below
            _log.warning("autopilot schedule: no design at %.1f m/s (%s)", v, exc)
    if not points:
        raise TrimError("autopilot schedule: no speed of autopilot.schedule_speeds can be trimmed")
    speeds = [p.airspeed for p in points]
    variants = list(points[0].gains)

    def _clean(a):
        """JSON-ready: infinities (an infinite margin) as None."""
        if isinstance(a, dict):
            return {k: _clean(v) for k, v in a.items()}
        if isinstance(a, list):
            return [_clean(v) for v in a]
        if isinstance(a, float) and not np.isfinite(a):
            return None
        return a

    return Schedule(key=schedule_key(cfg), speeds=np.array(speeds), states=points[0].states,
                    gains={v: np.array([p.gains[v] for p in points]) for v in variants},
                    trim_controls=np.array([p.trim_controls for p in points]),
                    trim_attitude=np.array([p.trim_attitude for p in points]),
                    trim_velocity_body=np.array([p.trim_velocity_body for p in points]),
                    trim_cable=np.array([p.trim_cable for p in points]),
                    analysis=[_clean(p.analysis) for p in points],
                    pendulum_frequency=[p.pendulum_frequency for p in points],
                    pendulum_damping_open=[p.pendulum_damping_open for p in points],
                    has_load=cfg.load.kind != "none")


def cache_dir() -> Path:
    """``$SLUNG_MJ_CACHE`` or ``~/.cache/slung-mj``; a value that names no folder raises ConfigError
    (:func:`slung_mj.env.cache_folder` says what is allowed)."""
    from ...env import cache_folder

    env = cache_folder(os.environ.get("SLUNG_MJ_CACHE"))
    return env if env else Path.home() / ".cache" / "slung-mj"


def cache_path(cfg: Config) -> Path:
    return cache_dir() / "autopilot" / f"schedule-{schedule_key(cfg)}.json"


def save(schedule: Schedule, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomic(path, dumps(schedule.to_json(), indent=1).encode())
    return path


def load_or_design(cfg: Config) -> Schedule:
    """The cached schedule of ``cfg``, or a new design (cached when the folder is writable)."""
    path = cache_path(cfg)
    try:
        data = json.loads(path.read_text())
        if data.get("key") == schedule_key(cfg) and data.get("design_version") == DESIGN_VERSION:
            return Schedule.from_json(data)
    except FileNotFoundError:
        pass
    except (OSError, ValueError, KeyError) as exc:
        _log.warning("autopilot schedule cache %s unreadable (%s): designing again", path, exc)
    sched = design_schedule(cfg)
    try:
        save(sched, path)
    except OSError as exc:
        _log.warning("autopilot schedule not cached (%s): %s", path, exc)
    return sched
