"""A dm_control task suite for learned load stabilisation (the ``rl`` extra: ``pip install slung-mj[rl]``).

Tasks (``suite.ALL_TASKS``): ``hover_swing_damping``, ``load_placement``, ``transit_with_load``; each a
``dm_control.rl.control.Task`` on :class:`~slung_mj.tasks.physics.SlungPhysics`, the simulator with its rotor
callback as the physics.  ``suite.load(name, task_kwargs={"random": seed})`` builds one;
:mod:`slung_mj.tasks.gym` wraps it for Gymnasium; :mod:`slung_mj.tasks.policies` holds the autopilot and
trivial reference policies.  Observations, actions, rewards and termination: :mod:`slung_mj.tasks.base` and
each task's module.

Importing this package registers the Gymnasium ids (``slung_mj/HoverSwingDamping-v0`` and the others, see
:mod:`slung_mj.tasks.registration`) where Gymnasium is installed; it imports neither MuJoCo nor dm_control.
"""
import importlib.util

if importlib.util.find_spec("gymnasium") is not None:
    from .registration import register_gymnasium

    register_gymnasium()
