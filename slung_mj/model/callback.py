"""The force callback's registry: MuJoCo's process-global ``mjcb_control`` hook, shared by every simulation.

slung-mj installs one dispatcher that looks the owner of an ``MjData`` up in a registry of weak references (a
:class:`~slung_mj.model.sim.Simulator` or a :class:`~slung_mj.model.rig.Rig`: anything with ``data`` and
``_apply_forces``) and calls its ``_apply_forces``; an ``MjData`` that no simulation owns passes through to
whatever callback was installed before.  Where the compiled callback is built (:mod:`slung_mj.model.hotpath`) it
is installed instead, with the same lookup by ``MjData`` in C.

MuJoCo's default warning handler appends to ``MUJOCO_LOG.TXT`` in the working directory;
:func:`install_warning_handler` sends the text to the ``slung_mj.mujoco`` logger instead.
"""
from __future__ import annotations

import logging
import weakref

import mujoco

from . import hotpath

_log = logging.getLogger("slung_mj.mujoco")

#: id(MjData) -> the simulation that owns it (weak: a simulation's end unregisters it)
_REGISTRY: weakref.WeakValueDictionary[int, object] = weakref.WeakValueDictionary()
_PREVIOUS_CALLBACK = None


class SimulatorClosedError(RuntimeError):
    """A closed :class:`~slung_mj.model.sim.Simulator` (or :class:`~slung_mj.model.rig.Rig`) was asked to step
    or to run ``mj_forward``: its ``close`` released its force callback, so MuJoCo would advance it without
    rotor, sling or load forces (the helicopter would fall)."""


class CallbackOwner:
    """What a simulation that owns an ``MjData`` in the force callback shares (the
    :class:`~slung_mj.model.sim.Simulator` and the :class:`~slung_mj.model.rig.Rig`): its registration, stepping
    with the error of a compiled callback's Python part raised after the step, and its end.

    A subclass sets ``model``, ``data`` and ``helicopters`` (its :class:`~slung_mj.model.parts.HelicopterPart`),
    defines ``_apply_forces`` (the callback's work) and ``_python_part`` (what the compiled callback hands back),
    and calls :meth:`_register` once its parts exist.
    """

    #: the word for it in messages ("simulator", "rig")
    _noun = "simulation"
    #: the compiled callback's structure (slung_mj.model.hotpath), while it is attached
    _fast = None
    _closed = False
    #: an exception of the Python part the compiled callback called (it cannot propagate through MuJoCo's C
    #: frames as the Python callback's does): raised by the next step, forward or state read
    _callback_error: BaseException | None = None

    def _register(self, attach) -> bool:
        """Enter the registry and install the dispatcher; ``attach(self)`` gives the compiled callback's
        structure where the compiled callback is in use (None: Python).  Returns whether it is."""
        self._closed = False
        self._callback_error = None
        _REGISTRY[id(self.data)] = self
        if _install_dispatcher():
            self._fast = attach(self)
            return True
        return False

    def reset_inflow(self) -> None:
        """Start each rotor's inflow iteration from its first warm start again (``INITIAL_INFLOW``), in the Python
        models and the compiled twin: the next evaluation is then a function of the state alone, not of the
        evaluations before it (a trim read from the cache leaves the state the solver left, to the bit)."""
        for part in self.helicopters:
            h = part.helicopter
            h.rotor.lam, h.tail.lam = h.rotor.INITIAL_INFLOW, h.tail.INITIAL_INFLOW
        if self._fast is not None:  # the structure of a simulation with one helicopter
            h = self.helicopters[0].helicopter
            self._fast.lam, self._fast.lam_t = h.rotor.lam, h.tail.lam

    def forward_steady_inflow(self) -> None:
        """``mj_forward`` with every rotor's states (``MjData.act``, ``names.rotor_actuators``: a dynamic inflow's,
        a flapping's) first put at their equilibrium for the state and controls: a steady flight condition's
        (a trim's, and where a run starts from it).  With a quasi-steady rotor, :meth:`forward`.

        Raises:
            SimulatorClosedError: after :meth:`close`; or what the force callback raised.
        """
        rotors = [part.helicopter.rotor for part in self.helicopters if part.rotor_act is not None]
        if rotors:
            self._forward_holding(rotors)
        # then the state's evaluation as any other (the rates zero to round-off), whichever callback held them
        self.forward()

    def _forward_holding(self, rotors) -> None:
        """``mj_forward`` with ``rotors`` solving their states' equilibrium (and writing it to act).  The solve is
        Python's (RotorStates._steady_state): a compiled callback hands the evaluation back whole,
        from its warm starts, which then take the Python models'."""
        f = self._fast
        compiled = f is not None and f.mode != hotpath.MODE_PYTHON
        if compiled:
            mode, f.mode = f.mode, hotpath.MODE_PYTHON
            hotpath.sync(f, self.helicopters[0].helicopter)
        for rotor in rotors:
            rotor.hold_steady = True
        try:
            self.forward()
        finally:
            for rotor in rotors:
                rotor.hold_steady = False
            if compiled:
                h = self.helicopters[0].helicopter
                f.mode, f.lam, f.lam_t = mode, h.rotor.lam, h.tail.lam

    def close(self) -> None:
        """Unregister from the callback dispatcher (idempotent).  The state stays readable; stepping and
        ``mj_forward`` raise :class:`SimulatorClosedError` from now on."""
        self._closed = True
        _REGISTRY.pop(id(self.data), None)
        if self._fast is not None:
            hotpath.detach(self._fast)
            self._fast = None

    @property
    def closed(self) -> bool:
        """Whether :meth:`close` was called (it no longer steps)."""
        return self._closed

    def _check_open(self, what: str) -> None:
        if self._closed:
            cls = type(self).__name__
            raise SimulatorClosedError(
                f"{cls}.{what}: the {self._noun} is closed; close() released its force callback, so MuJoCo "
                f"would advance it without rotor, sling or load forces. Build a new {cls}.")

    def _raise_callback_error(self) -> None:
        exc, self._callback_error = self._callback_error, None
        raise exc

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps (the callback applies the rotor, sling and load forces at each).

        Raises:
            SimulatorClosedError: after :meth:`close`; or what the force callback raised (the compiled
                callback's Python part cannot pass an exception through MuJoCo's C frames: it is raised here).
        """
        self._check_open("step")
        m, d = self.model, self.data
        for _ in range(n):
            mujoco.mj_step(m, d)
        if self._callback_error is not None:
            self._raise_callback_error()

    def forward(self) -> None:
        """Recompute everything derived from the current state (no time advance).

        Raises:
            SimulatorClosedError: after :meth:`close`; or what the force callback raised.
        """
        self._check_open("forward")
        mujoco.mj_forward(self.model, self.data)
        if self._callback_error is not None:
            self._raise_callback_error()

    @property
    def time(self) -> float:
        """Sim time [s]."""
        return float(self.data.time)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _dispatch(m, d):
    sim = _REGISTRY.get(id(d))
    if sim is not None and sim.data is d:
        sim._apply_forces()
    elif _PREVIOUS_CALLBACK is not None:
        _PREVIOUS_CALLBACK(m, d)


def _install_dispatcher() -> bool:
    """Install the force callback: the compiled one (:mod:`slung_mj.model.hotpath`) where it is built and no
    other callback was installed before, else the Python dispatcher.  Returns whether the compiled one is in
    use."""
    global _PREVIOUS_CALLBACK
    current = mujoco.get_mjcb_control()
    if current is _dispatch:
        return False
    if hotpath.available():
        if hotpath.is_callback(current):
            return True
        if current is None:
            mujoco.set_mjcb_control(hotpath.callback())
            return True
    _PREVIOUS_CALLBACK = current
    mujoco.set_mjcb_control(_dispatch)
    return False


def _mujoco_warning(text: str) -> None:
    _log.warning("MuJoCo: %s", text)


def install_warning_handler() -> None:
    """Route MuJoCo's warnings to the ``slung_mj.mujoco`` logger instead of ``MUJOCO_LOG.TXT``."""
    if mujoco.get_mju_user_warning() is None:
        mujoco.set_mju_user_warning(_mujoco_warning)
