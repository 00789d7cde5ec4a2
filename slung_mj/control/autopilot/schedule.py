"""The gain schedule: the designs of :mod:`.design` at each airspeed of ``autopilot.schedule_speeds``,
interpolated linearly in airspeed, and its cache.

The schedule is computed by :func:`design_schedule` (``slung-mj autopilot design``) and cached as a JSON file
keyed to everything the design depends on (:func:`schedule_key`): the airframe, sling, load, hook,
environment, the actuator lag, the speeds, the design weights and the package version.  A run with
``controller = "autopilot"`` reads the cache, or designs and caches the schedule when it is missing (a few
seconds).  The cache folder is ``$SLUNG_MJ_CACHE`` or ``~/.cache/slung-mj``; a cache that cannot be
written only costs the design time.

The key names the inputs, not the content, so an entry is checked before it is flown (:func:`verify`): its
SHA-256 over its content (stored with it), every number finite, and each variant's loop closed again on the
design plant stored with it: stable, with the eigenvalues its analysis recorded.  An entry that fails (a
corrupted file, gains edited, NaN) is designed again, with a warning.  The check finds accidents and edits
made without the package; a cache folder is as trusted as its owner's other files.
"""
from __future__ import annotations

import hashlib
import json
import logging
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...config import Config, to_dict
from ...env import cache_dir
from ...files import dumps, write_atomic
from . import design

_log = logging.getLogger("slung_mj.autopilot")
#: raise when the design method changes, so that old caches are not used
DESIGN_VERSION = 5
#: the loops' delay in the margins: half a control period at 100 Hz (zero-order hold)
HOLD_DELAY = 0.005
#: how far past the schedule's last design point [m/s] (about 5 kt) a flight goes before the schedule warns
BEYOND_MARGIN = 2.5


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
    #: per speed: base variant -> the design plant its loops are analysed on (A (m, m), B (m, 4), states)
    plants: list[dict[str, design.Plant]]
    #: the speeds of ``autopilot.schedule_speeds`` left out, and why: [(speed [m/s], reason)] (a trim beyond the
    #: power or control limits, or a loop the design could not make stable there)
    dropped: list[tuple[float, str]] = field(default_factory=list)
    #: (n, 2) the disc's tilt at each trim [rad] (a flapping's states, fed back; zeros without), None: zeros
    trim_flap: np.ndarray | None = None
    #: the schedule was asked for a speed beyond its last design point and said so (once)
    _warned_beyond: bool = field(default=False, init=False, repr=False, compare=False)

    def at(self, speed: float) -> dict:
        """The schedule at airspeed ``speed`` [m/s] (linear interpolation, held beyond the ends; a speed more
        than :data:`BEYOND_MARGIN` past an end point is flown on its gains with one warning)."""
        s = self.speeds
        if (speed > s[-1] + BEYOND_MARGIN or speed < s[0] - BEYOND_MARGIN) and not self._warned_beyond:
            self._warned_beyond = True
            end = s[-1] if speed > s[0] else s[0]
            past = "; ".join(f"{v:.1f} m/s: {why}" for v, why in self.dropped if (v > end) == (speed > end))
            _log.warning("autopilot schedule: flying at %.1f m/s, beyond its design point %.1f m/s at that end, on "
                         "that point's gains%s", speed, end, f" (no design past it: {past})" if past else "")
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
                "trim_cable": lerp(self.trim_cable),
                "trim_flap": lerp(self.trim_flap) if self.trim_flap is not None else np.zeros(2)}

    def to_json(self) -> dict:
        return {"key": self.key, "design_version": DESIGN_VERSION, "speeds": self.speeds.tolist(),
                "states": list(self.states), "gains": {v: k.tolist() for v, k in self.gains.items()},
                "trim_controls": self.trim_controls.tolist(), "trim_attitude": self.trim_attitude.tolist(),
                "trim_velocity_body": self.trim_velocity_body.tolist(), "trim_cable": self.trim_cable.tolist(),
                "analysis": self.analysis, "pendulum_frequency": self.pendulum_frequency,
                "pendulum_damping_open": self.pendulum_damping_open, "has_load": self.has_load,
                "dropped": [[v, why] for v, why in self.dropped],
                "trim_flap": None if self.trim_flap is None else self.trim_flap.tolist(),
                "plants": [{v: {"A": p.A.tolist(), "B": p.B.tolist(), "states": list(p.states)}
                            for v, p in point.items()} for point in self.plants]}

    @classmethod
    def from_json(cls, d: dict) -> Schedule:
        return cls(key=d["key"], speeds=np.array(d["speeds"]), states=tuple(d["states"]),
                   gains={v: np.array(k, dtype=float) for v, k in d["gains"].items()},
                   trim_controls=np.array(d["trim_controls"]), trim_attitude=np.array(d["trim_attitude"]),
                   trim_velocity_body=np.array(d["trim_velocity_body"]), trim_cable=np.array(d["trim_cable"]),
                   analysis=d["analysis"], pendulum_frequency=d["pendulum_frequency"],
                   pendulum_damping_open=d["pendulum_damping_open"], has_load=d["has_load"],
                   plants=[{v: design.Plant(np.array(p["A"], dtype=float), np.array(p["B"], dtype=float),
                                            tuple(p["states"])) for v, p in point.items()} for point in d["plants"]],
                   dropped=[(float(v), str(why)) for v, why in d["dropped"]],
                   trim_flap=None if d.get("trim_flap") is None else np.array(d["trim_flap"], dtype=float))


def design_schedule(cfg: Config) -> Schedule:
    """Design every point of ``cfg.autopilot.schedule_speeds`` (a trim and two linearisations each).  A speed
    that cannot be trimmed, or where a loop comes out unstable on its design plant, is left out of the
    schedule (:attr:`Schedule.dropped` says why, logged at INFO level): the schedule ends below it, and only a
    flight beyond its last point warns (:meth:`Schedule.at`)."""
    from ...analysis.trim import TrimError

    points, dropped = [], []
    for v in sorted(cfg.autopilot.schedule_speeds):
        try:
            points.append(design.design_point(cfg, v, delay=HOLD_DELAY + cfg.autopilot.sensor_delay))
        except TrimError as exc:  # beyond the power or control limits with this load: the schedule ends below
            dropped.append((float(v), f"no trim: {exc}"))
    problems = [_unstable(p) for p in points]
    dropped += [(p.airspeed, why) for p, why in zip(points, problems, strict=True) if why is not None]
    points = [p for p, why in zip(points, problems, strict=True) if why is None]
    for v, why in dropped:
        _log.info("autopilot schedule: no design at %.1f m/s (%s)", v, why)
    if not points:
        raise TrimError("autopilot schedule: no speed of autopilot.schedule_speeds gives a design: "
                        + "; ".join(f"{v:.1f} m/s: {why}" for v, why in dropped))
    return _schedule(cfg, points, sorted(dropped))


def _unstable(point) -> str | None:
    """Why a design point just designed must not be flown: a variant whose loop its analysis found unstable
    (:func:`~slung_mj.control.autopilot.design.analyse` closed it on its design plant), else None."""
    for variant, a in point.analysis.items():
        if not a["stable"]:
            top = max(e[0] for e in a["eigenvalues"])
            return f"the {variant!r} loop at {point.airspeed:g} m/s is unstable (max Re = {top:.3g} 1/s)"
    return None


def _schedule(cfg: Config, points: list, dropped: list[tuple[float, str]]) -> Schedule:
    """The schedule of the design points ``points`` (in speed order)."""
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
                    has_load=cfg.load.kind != "none", plants=[p.plants for p in points], dropped=dropped,
                    trim_flap=np.array([p.trim_flap for p in points]))


def cache_path(cfg: Config) -> Path:
    return cache_dir() / "autopilot" / f"schedule-{schedule_key(cfg)}.json"


def content_hash(entry: dict) -> str:
    """SHA-256 (hex) of a cache entry's content: its canonical JSON without the hash itself."""
    body = {k: v for k, v in entry.items() if k != "content_sha256"}
    return hashlib.sha256(dumps(body, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def save(schedule: Schedule, path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    entry = schedule.to_json()
    entry["content_sha256"] = content_hash(entry)
    write_atomic(path, dumps(entry, indent=1).encode())
    return path


#: how closely a cached loop's eigenvalues, closed again, must equal those its analysis recorded (relative to
#: the largest magnitude; the same LAPACK on the same numbers gives them to rounding)
EIGENVALUE_RTOL = 1e-6


def verify(schedule: Schedule) -> str | None:
    """Why ``schedule`` must not be flown (None if it may): a number that is not finite, or a variant whose
    loop, closed again on its stored design plant, is unstable or has other eigenvalues than its analysis
    recorded (gains edited or corrupted)."""
    for name in ("speeds", "trim_controls", "trim_attitude", "trim_velocity_body", "trim_cable", "trim_flap"):
        if getattr(schedule, name) is not None and not np.all(np.isfinite(getattr(schedule, name))):
            return f"{name} not finite"
    if len(schedule.plants) != len(schedule.speeds) or len(schedule.analysis) != len(schedule.speeds):
        return "design plants or analyses missing"
    for variant, k_all in schedule.gains.items():
        if k_all.shape[:2] != (len(schedule.speeds), 4) or not np.all(np.isfinite(k_all)):
            return f"gains of {variant!r} not finite, or of the wrong shape {k_all.shape}"
    for i in range(len(schedule.speeds)):
        reason = _point_problem(schedule, i)
        if reason is not None:
            return reason
    return None


def _point_problem(schedule: Schedule, i: int) -> str | None:
    """Why design point ``i`` must not be flown (None if it may): a variant whose loop, closed again on its
    stored design plant, is unstable or has other eigenvalues than its analysis recorded."""
    speed = schedule.speeds[i]
    for variant, k_all in schedule.gains.items():
        plant = schedule.plants[i].get(variant.removesuffix("-noalds"))
        if plant is None:
            return f"no design plant for {variant!r} at {speed:g} m/s"
        k = k_all[i][:, [schedule.states.index(s) for s in plant.states]]
        lam = np.linalg.eig(plant.A - plant.B @ k)[0]  # as design.name_modes computes them
        if not np.all(np.isfinite(lam)) or lam.real.max() >= 0.0:
            return f"the {variant!r} loop at {speed:g} m/s is unstable (max Re = {lam.real.max():.3g} 1/s)"
        recorded = np.array([complex(*e) for e in schedule.analysis[i][variant]["eigenvalues"]])
        upper = lam[lam.imag >= -1e-9]  # the analysis keeps one of each conjugate pair, as name_modes does
        if not _same_eigenvalues(upper, recorded):
            return f"the {variant!r} gains at {speed:g} m/s do not give the eigenvalues their analysis recorded"
    return None


def _same_eigenvalues(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether the eigenvalues ``a`` and ``b`` are the same set to :data:`EIGENVALUE_RTOL` (paired by the
    assignment that minimises the total distance: no order is assumed)."""
    from scipy.optimize import linear_sum_assignment

    if a.shape != b.shape:
        return False
    if a.size == 0:
        return True
    dist = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(dist)
    return bool(dist[rows, cols].max() <= EIGENVALUE_RTOL * max(1.0, float(np.abs(b).max())))


def load_cached(cfg: Config) -> Schedule | None:
    """The cached schedule of ``cfg`` if there is one that passes its checks (:func:`verify`); None, with a
    warning for an entry that does not, else quietly."""
    path = cache_path(cfg)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as exc:
        _log.warning("autopilot schedule cache %s unreadable (%s): designing again", path, exc)
        return None
    if not isinstance(data, dict) or data.get("key") != schedule_key(cfg) \
            or data.get("design_version") != DESIGN_VERSION:
        return None  # another design's entry (or an older method's): not this one's
    if data.get("content_sha256") != content_hash(data):
        _log.warning("autopilot schedule cache %s: its content does not match its SHA-256 (corrupted or edited): "
                     "designing again", path)
        return None
    try:
        sched = Schedule.from_json(data)
        reason = verify(sched)
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        reason = f"malformed ({type(exc).__name__}: {exc})"
    if reason is not None:
        _log.warning("autopilot schedule cache %s: %s: designing again", path, reason)
        return None
    return sched


def load_or_design(cfg: Config) -> Schedule:
    """The cached schedule of ``cfg`` (checked: :func:`load_cached`), or a new design (cached when the folder is
    writable)."""
    sched = load_cached(cfg)
    if sched is not None:
        return sched
    path = cache_path(cfg)
    sched = design_schedule(cfg)
    reason = verify(sched)
    if reason is not None:  # flown all the same (it is the design); a cache of it is refused on every load
        _log.warning("autopilot schedule: %s", reason)
    try:
        save(sched, path)
    except OSError as exc:
        _log.warning("autopilot schedule not cached (%s): %s", path, exc)
    return sched
