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
