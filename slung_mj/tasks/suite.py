"""The task registry, in the style of ``dm_control.suite``: ``load(task_name, task_kwargs, environment_kwargs)``.

>>> from slung_mj.tasks import suite
>>> env = suite.load("hover_swing_damping", task_kwargs={"random": 0})
>>> time_step = env.reset()

``task_kwargs``: ``random`` (a seed, a ``numpy.random.RandomState`` or None), ``action`` (``controls`` or
``autopilot``), ``assignments`` (configuration overrides), ``randomisation``
(:class:`~slung_mj.tasks.base.Randomisation`).  ``environment_kwargs`` go to ``control.Environment``
(``time_limit`` [s], ``control_timestep`` [s] or ``n_sub_steps``, ``flat_observation``, ``legacy_step``); the
defaults are the task's time limit and :data:`CONTROL_TIMESTEP`.  Every argument is checked here, so a bad one
is a :class:`~slung_mj.config.ConfigError` naming it, its value and what is allowed.
"""
from __future__ import annotations

import math
import numbers
from collections.abc import Mapping

import numpy as np
from dm_control.rl import control

from ..config import ConfigError
from .base import CONTROL_TIMESTEP, SlungLoadTask
from .hover_swing_damping import HoverSwingDamping
from .load_placement import LoadPlacement
from .physics import SlungPhysics
from .transit_with_load import TransitWithLoad

# CONTROL_TIMESTEP (declared in registration), the agent's step [s]: 50 Hz (10 physics steps of 2 ms), a flight-control
# computer's rate

TASKS: dict[str, type[SlungLoadTask]] = {t.NAME: t for t in (HoverSwingDamping, LoadPlacement, TransitWithLoad)}
ALL_TASKS = tuple(TASKS)
#: what ``task_kwargs`` may hold (the arguments of :class:`~slung_mj.tasks.base.SlungLoadTask`)
TASK_KWARGS = ("random", "action", "assignments", "randomisation")
#: what ``environment_kwargs`` may hold (the arguments of ``control.Environment``)
ENVIRONMENT_KWARGS = ("time_limit", "control_timestep", "n_sub_steps", "flat_observation", "legacy_step")


class SlungEnvironment(control.Environment):
    """``control.Environment`` that tells its task the control step (the action filters run at it) and whose
    ``close`` releases the simulator (its callback registration, renderers)."""

    def __init__(self, physics, task, **kwargs):
        super().__init__(physics, task, **kwargs)
        task.control_timestep = self.control_timestep()

    def close(self) -> None:
        self.physics.close()


def _kwargs(name: str, value, allowed: tuple[str, ...]) -> dict:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise ConfigError(f"{name} = {value!r}: expected a dict with keys from {', '.join(allowed)}")
    unknown = [k for k in value if k not in allowed]
    if unknown:
        raise ConfigError(f"{name}[{unknown[0]!r}]: unknown; allowed {', '.join(allowed)}")
    return dict(value)


def _positive_seconds(name: str, value) -> float:
    """``value`` as a finite number of seconds > 0 (bool, NaN, inf, 0 and negatives refused)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (math.isfinite(value) and value > 0):
        raise ConfigError(f"environment_kwargs[{name!r}] = {value!r}: must be a finite number of seconds > 0")
    return float(value)


def _check_environment_kwargs(kw: dict) -> dict:
    """Check the ``control.Environment`` arguments whose values do not depend on the physics."""
    if "time_limit" in kw:
        kw["time_limit"] = _positive_seconds("time_limit", kw["time_limit"])
    if "control_timestep" in kw and "n_sub_steps" in kw:
        raise ConfigError("environment_kwargs: give control_timestep [s] or n_sub_steps, not both")
    if "control_timestep" in kw:
        kw["control_timestep"] = _positive_seconds("control_timestep", kw["control_timestep"])
    if "n_sub_steps" in kw:
        n = kw["n_sub_steps"]
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
            raise ConfigError(f"environment_kwargs['n_sub_steps'] = {n!r}: must be an integer >= 1 "
                              "(physics steps per control step)")
        kw["n_sub_steps"] = int(n)
    for flag in ("flat_observation", "legacy_step"):
        if flag in kw and not isinstance(kw[flag], bool | np.bool_):
            raise ConfigError(f"environment_kwargs[{flag!r}] = {kw[flag]!r}: must be True or False")
    return kw


def _check_control_timestep(control_timestep: float, physics_timestep: float) -> None:
    """The control step must hold a whole number of physics steps (dm_control's own tolerance, 1e-8)."""
    ratio = control_timestep / physics_timestep
    if ratio < 1.0 or abs(ratio - round(ratio)) > 1e-8:
        nearest = max(1, round(ratio)) * physics_timestep
        raise ConfigError(f"environment_kwargs['control_timestep'] = {control_timestep!r} s: must be a whole "
                          f"multiple of the physics step {physics_timestep!r} s (the nearest: {nearest:.6g} s)")


def load(task_name: str, task_kwargs: dict | None = None, environment_kwargs: dict | None = None
         ) -> SlungEnvironment:
    """The environment of ``task_name`` (one of :data:`ALL_TASKS`).

    Raises:
        ConfigError: an unknown task or argument, or a value out of range (the message names it).
    """
    cls = TASKS.get(task_name)
    if cls is None:
        raise ConfigError(f"task {task_name!r}: allowed {', '.join(ALL_TASKS)}")
    env_kw = _check_environment_kwargs(_kwargs("environment_kwargs", environment_kwargs, ENVIRONMENT_KWARGS))
    task = cls(**_kwargs("task_kwargs", task_kwargs, TASK_KWARGS))
    kind = task.nominal.sling.kind
    if kind not in ("rigid", "elastic"):
        raise ConfigError(f"sling.kind = {kind!r}: the tasks use tendon slings (rigid or elastic); a chain's "
                          "physics step depends on its links, which a fixed control step cannot follow")
    altitude = task.ALTITUDE if task.ALTITUDE is not None else 50.0
    physics = SlungPhysics(task.nominal, altitude=altitude)
    kwargs = {"time_limit": cls.TIME_LIMIT, **env_kw}
    if "n_sub_steps" not in kwargs:  # dm_control refuses both
        kwargs.setdefault("control_timestep", CONTROL_TIMESTEP)
        try:
            _check_control_timestep(kwargs["control_timestep"], physics.timestep())
        except ConfigError:
            physics.close()
            raise
    return SlungEnvironment(physics, task, **kwargs)
