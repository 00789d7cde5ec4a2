"""The task suite's Gymnasium ids, registered when :mod:`slung_mj.tasks` is imported (where Gymnasium is
installed).

This module imports neither MuJoCo nor dm_control, so importing :mod:`slung_mj.tasks` still leaves
``MUJOCO_GL`` to be chosen before anything imports ``mujoco`` (see :mod:`slung_mj`); an id's entry point,
:class:`slung_mj.tasks.gym.SlungLoadEnv`, is imported by ``gymnasium.make``.

Gymnasium 1.x has no plugin hook: the ``gymnasium.envs`` entry-point group that Gymnasium 0.26 to 0.29 loaded
on ``import gymnasium`` was removed in 1.0, so nothing registers the ids before a package is imported.  A
process that imported only Gymnasium names the module in the id, Gymnasium's ``"module:id"`` form, which
imports it first: ``gymnasium.make("slung_mj.tasks:slung_mj/HoverSwingDamping-v0")``.
"""
from __future__ import annotations

import math

#: the agent's step [s]: the suite's default (``suite.CONTROL_TIMESTEP`` is this one), which the ids'
#: ``max_episode_steps`` count in
CONTROL_TIMESTEP = 0.02
#: task name -> its episode's time limit [s] (each task's ``TIME_LIMIT``; a test holds the two equal)
TIME_LIMITS = {"hover_swing_damping": 30.0, "load_placement": 60.0, "transit_with_load": 40.0}


def _camel(name: str) -> str:
    return "".join(w.capitalize() for w in name.split("_"))


#: Gymnasium ids of the tasks, e.g. ``slung_mj/HoverSwingDamping-v0``
IDS = {name: f"slung_mj/{_camel(name)}-v0" for name in TIME_LIMITS}
#: ``"module:id"`` forms of :data:`IDS`, which ``gymnasium.make`` takes in a process that has not imported slung_mj
MODULE_IDS = {name: f"{__package__}:{gym_id}" for name, gym_id in IDS.items()}


def max_episode_steps(time_limit: float, control_timestep: float = CONTROL_TIMESTEP) -> int:
    """The control steps in an episode of ``time_limit`` [s]: the step at which dm_control's ``Environment``
    ends it (the first step count >= time_limit / control_timestep), so that Gymnasium's ``TimeLimit`` and the
    task's own limit truncate at the same step."""
    return math.ceil(time_limit / control_timestep)


def register_gymnasium() -> None:
    """Register :data:`IDS` with Gymnasium (each once), with their ``max_episode_steps``."""
    import gymnasium

    for name, gym_id in IDS.items():
        if gym_id not in gymnasium.registry:
            gymnasium.register(id=gym_id, entry_point="slung_mj.tasks.gym:SlungLoadEnv",
                               kwargs={"task_name": name}, max_episode_steps=max_episode_steps(TIME_LIMITS[name]))
