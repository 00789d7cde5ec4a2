"""Reference policies for the tasks: the LQR/ALDS autopilot, holding the trim, zero and uniform random.

A policy maps a ``dm_env.TimeStep`` to an action conforming to the environment's ``action_spec()``.
"""
from __future__ import annotations

import numpy as np


class AutopilotPolicy:
    """The gain-scheduled LQR autopilot with ALDS (:mod:`slung_mj.control.autopilot`) flying the task's own
    reference (in ``load_placement``, ALPS load positioning), as a policy for every action interface:

    * ``raw_controls``: the autopilot's pilot controls;
    * ``controls``: the residual that turns the position hold's command into the autopilot's (both computed
      on the same state, the autopilot's feedback reading the hold's servos), so that the servos fly the
      autopilot's command, to within the residual's bounds;
    * ``autopilot``: zero (the interface's autopilot flies the reference).

    It reads the simulator, as a flight-control computer reads its sensors: the state feedback is the
    autopilot's, with its cable-angle sensor, not the observation vector.
    """

    def __init__(self, env):
        self.env = env
        self._autopilot = None
        self._sim = None

    def _start(self, task, physics) -> None:
        from .actions import ServoTap

        self._autopilot = task.make_autopilot(physics)
        self._sim = physics.sim
        if task.action == "controls":
            # command only: the servos that move are the hold's, which this autopilot's feedback reads
            self._autopilot.actuators = ServoTap(task.actions.hold.actuators.servos)

    def __call__(self, time_step) -> np.ndarray:
        task, physics = self.env.task, self.env.physics
        if task.action == "autopilot":
            return np.zeros(4)
        if time_step.first() or self._sim is not physics.sim:
            self._start(task, physics)
        st = task.measured(physics)[0]
        controls = np.asarray(self._autopilot.update(st.t, st, task.reference).as_tuple())
        if task.action == "controls":
            return self._autopilot.actuators.command - task.actions.command(physics)
        return controls


class TrimPolicy:
    """Hands off: the episode's trim controls, held (``raw_controls``); with the other interfaces, whose zero
    holds the trim through their inner loop, the zero action."""

    def __init__(self, env):
        self.env = env

    def __call__(self, time_step) -> np.ndarray:
        task = self.env.task
        if task.action != "raw_controls":
            return np.zeros(4)
        return np.asarray(task.trim.controls.as_tuple())


class ZeroPolicy:
    """All zeros, clipped into the action's bounds: the trim held by the inner loop (``controls``,
    ``autopilot``), or mid-travel open loop (``raw_controls``)."""

    def __init__(self, env):
        spec = env.action_spec()
        self.action = np.clip(np.zeros(spec.shape), spec.minimum, spec.maximum)

    def __call__(self, time_step) -> np.ndarray:
        return self.action


class RandomPolicy:
    """Uniform over the action's bounds, seeded."""

    def __init__(self, env, seed: int = 0):
        self.spec = env.action_spec()
        self.random = np.random.RandomState(seed)

    def __call__(self, time_step) -> np.ndarray:
        s = self.spec
        return self.random.uniform(s.minimum, s.maximum, size=s.shape)


def episode_return(env, policy, on_step=None) -> tuple[float, int, str]:
    """Run one episode: (the sum of rewards, the number of agent steps, the end's status or ``time limit``).
    ``on_step(time_step)`` is called after every step (e.g. to record frames)."""
    ts = env.reset()
    total, n = 0.0, 0
    while not ts.last():
        ts = env.step(policy(ts))
        total += ts.reward
        n += 1
        if on_step is not None:
            on_step(ts)
    status = env.task.status
    return total, n, (status.value if status is not None else "time limit")
