"""A Gymnasium view of the task suite (the ``gym`` extra: ``pip install slung-mj[gym]``).

>>> from slung_mj.tasks.gym import SlungLoadEnv
>>> env = SlungLoadEnv("hover_swing_damping")  # or gymnasium.make("slung_mj/HoverSwingDamping-v0")
>>> obs, info = env.reset(seed=0)

Observations: a ``spaces.Dict`` of the suite's observations (float64, units and bounds in
:data:`slung_mj.tasks.base.OBSERVATIONS`, clipped to those bounds).  Actions: a ``Box`` in [-1, 1]^4
(float32), mapped linearly onto the task's bounded action spec (the pilot controls' travel, or the
autopilot references' bounds), as Gymnasium recommends.  ``terminated``: the run envelope ended the episode
(``info["status"]`` says how); ``truncated``: the time limit.  ``reset(seed=S)`` reseeds the task's draws,
so a seed gives the same episode.
"""
from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces

from . import suite
from .base import OBSERVATIONS


class SlungLoadEnv(gymnasium.Env):
    """A task of :mod:`slung_mj.tasks.suite` as a ``gymnasium.Env``.

    Args:
        task_name: one of ``suite.ALL_TASKS``.
        task_kwargs, environment_kwargs: as for :func:`slung_mj.tasks.suite.load` (``random`` is replaced by
            the seed given to ``reset``).
        render_mode: None or ``rgb_array`` (the chase camera, 320 x 240).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}

    def __init__(self, task_name: str = "hover_swing_damping", task_kwargs: dict | None = None,
                 environment_kwargs: dict | None = None, render_mode: str | None = None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode = {render_mode!r}: allowed None or 'rgb_array'")
        self.render_mode = render_mode
        self._env = suite.load(task_name, task_kwargs, environment_kwargs)
        spec = self._env.action_spec()
        self._low, self._high = np.asarray(spec.minimum, float), np.asarray(spec.maximum, float)
        self.action_space = spaces.Box(-1.0, 1.0, shape=spec.shape, dtype=np.float32)
        self._bounds = {k: b for k, (_, _, _, b) in OBSERVATIONS.items()}
        self.observation_space = spaces.Dict({
            k: spaces.Box(-self._bounds[k], self._bounds[k], shape=s.shape, dtype=np.float64)
            for k, s in self._env.observation_spec().items()})
        self.metadata = {**self.metadata, "render_fps": int(round(1.0 / self._env.control_timestep()))}

    @property
    def dm_env(self) -> suite.SlungEnvironment:
        """The wrapped dm_control environment."""
        return self._env

    def _obs(self, observation) -> dict:
        # clipped to the Box: a non-finite or absurd value can only come with a diverged state, which the
        # envelope ends the episode on (terminated) in the same step
        return {k: np.clip(np.nan_to_num(np.asarray(v, dtype=np.float64)), -self._bounds[k], self._bounds[k])
                for k, v in observation.items()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._env.task._random = np.random.RandomState(seed)
        ts = self._env.reset()
        return self._obs(ts.observation), self._info()

    def step(self, action):
        a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        ts = self._env.step(self._low + (a + 1.0) * 0.5 * (self._high - self._low))
        terminated = bool(ts.last() and ts.discount == 0.0)
        truncated = bool(ts.last() and not terminated)
        return self._obs(ts.observation), float(ts.reward), terminated, truncated, self._info()

    def _info(self) -> dict:
        task = self._env.task
        return {"status": task.status.value if task.status is not None else "", "reason": task.reason,
                "t": self._env.physics.time()}

    def render(self):
        if self.render_mode == "rgb_array":
            return self._env.physics.render(240, 320)
        return None

    def close(self) -> None:
        self._env.close()


def _camel(name: str) -> str:
    return "".join(w.capitalize() for w in name.split("_"))


#: Gymnasium ids of the tasks, e.g. ``slung_mj/HoverSwingDamping-v0`` (``gymnasium.make(id)``)
IDS = {name: f"slung_mj/{_camel(name)}-v0" for name in suite.ALL_TASKS}
for _name, _id in IDS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point="slung_mj.tasks.gym:SlungLoadEnv", kwargs={"task_name": _name})
