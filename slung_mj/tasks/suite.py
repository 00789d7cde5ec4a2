"""The task registry, in the style of ``dm_control.suite``: ``load(task_name, task_kwargs, environment_kwargs)``.

>>> from slung_mj.tasks import suite
>>> env = suite.load("hover_swing_damping", task_kwargs={"random": 0})
>>> time_step = env.reset()

``task_kwargs``: ``random`` (a seed, a ``numpy.random.RandomState`` or None), ``action`` (``controls`` or
``autopilot``), ``assignments`` (configuration overrides), ``randomisation``
(:class:`~slung_mj.tasks.base.Randomisation`).  ``environment_kwargs`` go to ``control.Environment``
(``time_limit`` [s], ``control_timestep`` [s], ``flat_observation``); the defaults are the task's time limit
and :data:`CONTROL_TIMESTEP`.
"""
from __future__ import annotations

from dm_control.rl import control

from ..config import ConfigError
from .base import SlungLoadTask
from .hover_swing_damping import HoverSwingDamping
from .load_placement import LoadPlacement
from .physics import SlungPhysics
from .transit_with_load import TransitWithLoad

#: the agent's step [s]: 50 Hz (10 physics steps of 2 ms), a flight-control computer's rate
CONTROL_TIMESTEP = 0.02

TASKS: dict[str, type[SlungLoadTask]] = {t.NAME: t for t in (HoverSwingDamping, LoadPlacement, TransitWithLoad)}
ALL_TASKS = tuple(TASKS)


class SlungEnvironment(control.Environment):
    """``control.Environment`` whose ``close`` releases the simulator (its callback registration, renderers)."""

    def close(self) -> None:
        self.physics.close()


def load(task_name: str, task_kwargs: dict | None = None, environment_kwargs: dict | None = None
         ) -> SlungEnvironment:
    """The environment of ``task_name`` (one of :data:`ALL_TASKS`)."""
    cls = TASKS.get(task_name)
    if cls is None:
        raise ConfigError(f"task {task_name!r}: allowed {', '.join(ALL_TASKS)}")
    task = cls(**dict(task_kwargs or {}))
    kind = task.nominal.sling.kind
    if kind not in ("rigid", "elastic"):
        raise ConfigError(f"sling.kind = {kind!r}: the tasks use tendon slings (rigid or elastic); a chain's "
                          "physics step depends on its links, which a fixed control step cannot follow")
    altitude = task.ALTITUDE if task.ALTITUDE is not None else 50.0
    physics = SlungPhysics(task.nominal, altitude=altitude)
    kwargs = {"time_limit": cls.TIME_LIMIT, "control_timestep": CONTROL_TIMESTEP, **dict(environment_kwargs or {})}
    return SlungEnvironment(physics, task, **kwargs)
