"""The tasks' action interfaces: what an agent's action of shape (4,) does to the helicopter.

A helicopter at trim is not stable open loop (the hover phugoid of Padfield's *Helicopter Flight Dynamics*
diverges within seconds), so an action of zero on the raw pilot controls cannot hold anything, and a random
one upsets the aircraft long before an agent has learnt which way is up.  As a flight-control engineer would,
the two learnable interfaces put the agent outside a stabilising inner loop and make zero mean "hold the
trim":

``controls`` (the default): **residual pilot controls** (theta_0, theta_1s, theta_1c, theta_0t) [rad] added
    to the command of a position hold: the gain-scheduled LQR autopilot of
    :mod:`slung_mj.control.autopilot` in its ``position-noalds`` variant (SCAS and position, height and
    heading hold, designed on the model with the load frozen: no load feedback), flying the task's reference.
    The sum goes through the autopilot's servos (first-order lag, rate limit 20 deg/s on the main rotor,
    40 deg/s on the tail rotor, the control travel), which the hold's own loop sees, so the hold never loses
    track of where the swashplate is.  Each residual is bounded by :data:`RESIDUAL_BOUNDS`, the control
    deviations the LQR design itself accepts (Bryson's rule): the unit box spans as much authority as the
    autopilot's ALDS uses to damp a 15 deg swing, no more.  Zero flies the task's reference without load
    damping: the swing is the agent's to damp.
``autopilot``: **offsets of the held point** north, east, down [m] and of the heading [rad] from the task's
    reference, flown by the LQR autopilot with ALDS (the task's mode: position hold, or ALPS load positioning
    for ``load_placement``).  An action is a target for the offset, bounded by :data:`REFERENCE_BOUNDS`; the
    offset follows it through a first-order lag of :data:`REFERENCE_LAG` and a rate limit of
    :data:`REFERENCE_RATE`, so exploration noise at 50 Hz moves the held point by centimetres, not metres.
    Zero is the autopilot flying the task.
``raw_controls``: the pilot controls themselves [rad], bounded by the airframe's travel, open loop (the
    suite's first interface, for studies of the bare aircraft; not learnable from scratch).

Each interface declares its ``dm_env`` spec once (:meth:`ActionInterface.spec`, whose name says what the
action is); the Gymnasium wrapper maps its [-1, 1]^4 Box linearly onto those bounds, so the Box's 0 is the
interface's 0 (mid-travel for ``raw_controls``).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from dm_env import specs

from ..config import override

#: bounds of the residuals on theta_0, theta_1s, theta_1c, theta_0t [rad]: the LQR design's acceptable control
#: deviations (``slung_mj.control.autopilot.design.CONTROL_SCALES``: 2.3 deg on the main rotor, 4.6 deg on
#: the tail rotor)
RESIDUAL_BOUNDS = np.array([0.04, 0.04, 0.04, 0.08])
#: bounds of the reference offsets: north, east, down [m] and heading [rad]
REFERENCE_BOUNDS = np.array([5.0, 5.0, 2.0, math.radians(15.0)])
#: first-order lag [s] of the reference offset behind the action
REFERENCE_LAG = 0.5
#: rate limits of the reference offset: north, east, down [m/s] and heading [rad/s]
REFERENCE_RATE = np.array([2.0, 2.0, 1.0, math.radians(10.0)])


def checked(action, name) -> np.ndarray:
    """``action`` as float64, shape (4,), finite.

    Raises:
        ValueError: not numeric, not of shape (4,) (a scalar is not broadcast: each axis is the agent's own
            choice) or not finite; ``name`` (the spec's name, or a function giving it: called only for the
            message, since building a spec every step costs more than the check) says what was expected.
    """
    def expected() -> str:
        return name() if callable(name) else name

    try:
        a = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"action = {action!r}: expected a numeric array of shape (4,) ({expected()})") from None
    if a.shape != (4,):
        raise ValueError(f"action: expected shape (4,) ({expected()}), got shape {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"action = {a.tolist()}: every value must be finite ({expected()})")
    return a


class ServoTap:
    """The hold's servos with the agent's residual added to every command.

    :class:`~slung_mj.control.autopilot.law.Autopilot` reads its servos' ``position`` (the actuator states of
    its feedback) and calls ``step(command, dt)``; this wrapper keeps the command the autopilot computed
    (``command``) and does not move them: the hold's command is computed once, when the state is sampled
    (:meth:`ResidualControls.command`), and the servos move when the action arrives
    (:meth:`ResidualControls.apply`).
    """

    def __init__(self, servos):
        self.servos = servos
        self.command = np.array(servos.position, dtype=float)

    @property
    def position(self) -> np.ndarray:
        return self.servos.position

    def step(self, command, dt: float) -> np.ndarray:
        self.command = np.asarray(command, dtype=float).copy()
        return self.servos.position.copy()


class ActionInterface:
    """What an action does; one per task, built for its mode (see the module's text).

    Subclasses set :attr:`MODE` and implement :meth:`spec` and :meth:`apply`.
    """

    MODE = ""

    def __init__(self, task):
        self.task = task
        #: the action's state in its unit box, shape (4,): the observation ``action_state``
        self.state = np.zeros(4)

    def spec(self, physics) -> specs.BoundedArray:
        """The action's ``dm_env`` spec: shape (4,), float64, bounded, named by what it is."""
        raise NotImplementedError

    def start(self, physics) -> None:
        """Begin an episode (after the task's trim and start): the zero action holds from here."""
        self.state = np.zeros(4)

    def apply(self, action: np.ndarray, physics) -> None:
        """Set the pilot controls of the coming control step from ``action`` (checked, shape (4,))."""
        raise NotImplementedError


class RawControls(ActionInterface):
    """The pilot controls [rad], open loop, within the airframe's travel."""

    MODE = "raw_controls"

    def spec(self, physics) -> specs.BoundedArray:
        sim = physics.sim
        return specs.BoundedArray((4,), np.float64, np.array(sim.control_min), np.array(sim.control_max),
                                  name="theta_0,theta_1s,theta_1c,theta_0t [rad], open loop")

    def apply(self, action, physics) -> None:
        physics.set_control(action)


class ResidualControls(ActionInterface):
    """Residuals [rad] on the command of the LQR position hold without load feedback (``position-noalds``).

    Attributes:
        hold: the episode's :class:`~slung_mj.control.autopilot.law.Autopilot` (mode ``position``, ALDS off),
            flying the task's reference; its servos carry the residual.
    """

    MODE = "controls"

    def __init__(self, task):
        super().__init__(task)
        self.hold = None
        self._sampled: tuple | None = None
        self._last_t: float | None = None

    def spec(self, physics) -> specs.BoundedArray:
        return specs.BoundedArray((4,), np.float64, -RESIDUAL_BOUNDS, RESIDUAL_BOUNDS,
                                  name="theta_0,theta_1s,theta_1c,theta_0t [rad], residuals on the "
                                       "position hold's command")

    def start(self, physics) -> None:
        super().start(physics)
        from ..control.autopilot.law import Autopilot

        sim = physics.sim
        cfg = override(sim.config, ["autopilot.mode=position", "autopilot.alds=false"])
        hold = Autopilot(self.task.schedule(), sim, cfg, trim=self.task.trim)
        hold.actuators = ServoTap(hold.actuators)
        self.hold = hold
        self._sampled = None
        self._last_t = None

    def command(self, physics) -> np.ndarray:
        """The hold's servo command [rad], shape (4,), for the state now: computed once per state (the hold's
        integrators and its sensor move on once), as a flight computer samples its sensors once a frame."""
        sim, t = physics.sim, physics.time()
        s = self._sampled
        if s is None or s[0] is not sim or s[1] != t:
            st = self.task.measured(physics)[0]
            self.hold.update(st.t, st, self.task.reference)
            s = self._sampled = (sim, t, self.hold.actuators.command.copy())
        return s[2].copy()

    def apply(self, action, physics) -> None:
        a = np.clip(action, -RESIDUAL_BOUNDS, RESIDUAL_BOUNDS)
        self.state = a / RESIDUAL_BOUNDS
        command = self.command(physics) + a
        # the servos move over the time since the last command, as the autopilot's own do (none at the
        # episode's first step), so that a residual of (autopilot's command - hold's command) flies the
        # autopilot exactly
        t = physics.time()
        dt = 0.0 if self._last_t is None else max(0.0, t - self._last_t)
        self._last_t = t
        physics.set_control(self.hold.actuators.servos.step(command, dt))


class ReferenceOffsets(ActionInterface):
    """Offsets of the autopilot's held point (north, east, down [m]) and heading [rad], low-passed and
    rate-limited (see the module's text).

    Attributes:
        autopilot: the episode's LQR/ALDS autopilot.
        offset: the offset flown now, shape (4,) (north, east, down [m], heading [rad]).
    """

    MODE = "autopilot"

    def __init__(self, task):
        super().__init__(task)
        self.autopilot = None
        self.offset = np.zeros(4)

    def spec(self, physics) -> specs.BoundedArray:
        return specs.BoundedArray((4,), np.float64, -REFERENCE_BOUNDS, REFERENCE_BOUNDS,
                                  name="north,east,down [m],heading [rad]: targets of the autopilot "
                                       "reference's offset")

    def start(self, physics) -> None:
        super().start(physics)
        self.autopilot = self.task.make_autopilot(physics)
        self.offset = np.zeros(4)

    def apply(self, action, physics) -> None:
        dt = self.task.control_timestep
        target = np.clip(action, -REFERENCE_BOUNDS, REFERENCE_BOUNDS)
        step = (1.0 - math.exp(-dt / REFERENCE_LAG)) * (target - self.offset)
        self.offset = self.offset + np.clip(step, -REFERENCE_RATE * dt, REFERENCE_RATE * dt)
        self.state = self.offset / REFERENCE_BOUNDS
        a, ref = self.offset, self.task.reference
        shifted = dataclasses.replace(ref, position=tuple(np.asarray(ref.position) + a[:3]), psi=ref.psi + a[3],
                                      heading=None if ref.heading is None else (lambda t: ref.heading(t) + a[3]))
        st = self.task.measured(physics)[0]
        physics.set_control(self.autopilot.update(st.t, st, shifted).as_tuple())


#: the interfaces by ``action`` mode, the default first
INTERFACES = {cls.MODE: cls for cls in (ResidualControls, ReferenceOffsets, RawControls)}
