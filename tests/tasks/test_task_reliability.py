"""Reliability of the simulator's lifecycle and of the task suite's edges: a closed simulator (or task physics)
refuses to step, the Gymnasium wrapper refuses malformed actions and a step outside an episode, suite.load
names a bad argument, and the Gymnasium ids work from a fresh interpreter that imported only Gymnasium."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from slung_mj import Simulator, make_config
from slung_mj.config import ConfigError
from slung_mj.model.sim import SimulatorClosedError
from slung_mj.tasks import registration, suite


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("SLUNG_MJ_CACHE", str(tmp_path_factory.getbasetemp() / "cache"))


# ----------------------------------------------------------------------------- a closed simulator


def test_a_closed_simulator_refuses_to_step_and_keeps_its_state_readable():
    sim = Simulator(make_config("bo105"))
    sim.step(5)
    qpos, t = sim.data.qpos.copy(), sim.time
    sim.close()
    sim.close()  # idempotent
    assert sim.closed
    for call, name in ((lambda: sim.step(), "step"), (lambda: sim.step(10), "step"), (sim.forward, "forward"),
                       (lambda: sim.set_state(position=(0.0, 0.0, -40.0)), "set_state")):
        with pytest.raises(SimulatorClosedError, match=rf"Simulator\.{name}: the simulator is closed.*rotor"):
            call()
    # nothing moved: no step ran without the rotor forces, and set_state did not touch the state
    assert sim.time == t and np.array_equal(sim.data.qpos, qpos)
    assert sim.flight_state().t == t  # reading the last state is still fine
    with Simulator(make_config("bo105")) as other:
        pass
    with pytest.raises(SimulatorClosedError):
        other.step()


def test_a_closed_task_environment_refuses_to_step_reset_or_render():
    env = suite.load("hover_swing_damping", task_kwargs={"random": 0})
    env.reset()
    env.step(np.zeros(4))
    t = env.physics.time()
    env.close()
    env.close()  # idempotent
    with pytest.raises(SimulatorClosedError, match="SlungPhysics.set_control: the physics is closed"):
        env.step(np.zeros(4))
    with pytest.raises(SimulatorClosedError, match="SlungPhysics.step: the physics is closed"):
        env.physics.step(1)
    with pytest.raises(SimulatorClosedError, match="SlungPhysics.reset: the physics is closed"):
        env.reset()
    with pytest.raises(SimulatorClosedError, match="SlungPhysics.render"):
        env.physics.render()
    assert env.physics.time() == t


def test_task_physics_whose_simulator_was_closed_refuses_to_step_until_the_next_episode_rebuilds_it():
    env = suite.load("hover_swing_damping", task_kwargs={"random": 0})
    try:
        env.reset()
        env.physics.sim.close()
        with pytest.raises(SimulatorClosedError, match="its simulator is closed"):
            env.physics.step(1)
        with pytest.raises(SimulatorClosedError, match="its simulator is closed"):
            env.step(np.zeros(4))
        env.reset()  # a new episode builds a new simulator
        assert not env.physics.sim.closed
        assert env.step(np.zeros(4)).mid()
    finally:
        env.close()


# ----------------------------------------------------------------------------- actions


def test_the_dm_env_refuses_wrong_shaped_and_non_finite_actions():
    env = suite.load("hover_swing_damping", task_kwargs={"random": 0})
    try:
        env.reset()
        t = env.physics.time()
        for bad, got in ((0.1, r"\(\)"), (np.zeros(1), r"\(1,\)"), (np.zeros(3), r"\(3,\)"),
                         (np.zeros((2, 2)), r"\(2, 2\)"), (np.zeros(5), r"\(5,\)")):
            with pytest.raises(ValueError, match=rf"expected shape \(4,\).*got shape {got}"):
                env.step(bad)
        with pytest.raises(ValueError, match="must be finite"):
            env.step([0.1, 0.0, math.nan, 0.0])
        with pytest.raises(ValueError, match="numeric array of shape"):
            env.step(["a", "b", "c", "d"])
        assert env.physics.time() == t  # no step was taken
    finally:
        env.close()


@pytest.fixture(scope="module")
def gym_env():
    gymnasium = pytest.importorskip("gymnasium")
    # a 0.06 s episode: three control steps, then truncated
    env = gymnasium.make(registration.IDS["hover_swing_damping"], environment_kwargs={"time_limit": 0.06})
    yield env.unwrapped
    env.close()


def test_the_gymnasium_wrapper_refuses_wrong_shaped_and_non_finite_actions(gym_env):
    env = gym_env
    env.reset(seed=1)
    t = env.dm_env.physics.time()
    for bad, got in ((0.5, r"\(\)"), (np.float32(0.5), r"\(\)"), ([0.5], r"\(1,\)"), (np.zeros(3), r"\(3,\)"),
                     (np.zeros((1, 4)), r"\(1, 4\)"), (np.zeros(8), r"\(8,\)")):
        with pytest.raises(ValueError, match=rf"expected shape \(4,\).*got shape {got}"):
            env.step(bad)
    for bad in ([0.0, math.nan, 0.0, 0.0], [math.inf, 0.0, 0.0, 0.0], np.full(4, -np.inf, np.float32)):
        with pytest.raises(ValueError, match="must be finite"):
            env.step(bad)
    assert env.dm_env.physics.time() == t  # the episode is as it was
    obs, reward, terminated, truncated, info = env.step(np.zeros(4, np.float32))
    assert info["t"] == pytest.approx(t + suite.CONTROL_TIMESTEP) and not (terminated or truncated)


def test_the_gymnasium_wrapper_asks_for_reset_before_the_first_step_and_after_the_end(gym_env):
    from gymnasium.error import ResetNeeded

    gymnasium = pytest.importorskip("gymnasium")
    fresh = gymnasium.make(registration.IDS["hover_swing_damping"]).unwrapped
    try:
        with pytest.raises(ResetNeeded, match=r"before the first reset\(\).*call reset\(\)"):
            fresh.step(np.zeros(4, np.float32))
    finally:
        fresh.close()
    env = gym_env
    env.reset(seed=2)
    flags = [env.step(np.zeros(4, np.float32))[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]  # truncated at the time limit
    with pytest.raises(ResetNeeded, match=r"after the episode ended.*call reset\(\)"):
        env.step(np.zeros(4, np.float32))
    env.reset(seed=2)
    _, reward, terminated, truncated, _ = env.step(np.zeros(4, np.float32))
    assert isinstance(reward, float) and not (terminated or truncated)


def test_the_gymnasium_wrapper_asks_for_reset_after_a_termination():
    gymnasium = pytest.importorskip("gymnasium")
    from gymnasium.error import ResetNeeded

    env = gymnasium.make(registration.IDS["hover_swing_damping"], task_kwargs={"action": "raw_controls"}).unwrapped
    try:
        env.reset(seed=3)
        # open loop, collective and pedal at one stop, cyclic at the other: an upset (or a saturation) within
        # seconds
        action = np.array([-1.0, 1.0, 1.0, -1.0], np.float32)
        for _ in range(500):
            _, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        assert terminated and info["status"], info
        with pytest.raises(ResetNeeded, match=r"call reset\(\)"):
            env.step(action)
    finally:
        env.close()


# ----------------------------------------------------------------------------- suite.load's arguments


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"time_limit": -1}, r"environment_kwargs\['time_limit'\] = -1: must be a finite number of seconds > 0"),
    ({"time_limit": math.nan}, r"'time_limit'\] = nan: must be a finite"),
    ({"time_limit": math.inf}, r"'time_limit'\] = inf: must be a finite"),
    ({"time_limit": 0}, r"'time_limit'\] = 0: must be"),
    ({"time_limit": "30"}, r"'time_limit'\] = '30': must be"),
    ({"time_limit": True}, r"'time_limit'\] = True: must be"),
    ({"control_timestep": -0.02}, r"'control_timestep'\] = -0.02: must be a finite number of seconds > 0"),
    ({"control_timestep": math.nan}, r"'control_timestep'\] = nan"),
    ({"control_timestep": 0.015}, r"'control_timestep'\] = 0.015 s: must be a whole multiple of the physics "
                                  r"step 0.002 s \(the nearest: 0.016 s\)"),
    ({"control_timestep": 0.001}, r"'control_timestep'\] = 0.001 s: must be a whole multiple"),
    ({"n_sub_steps": 0}, r"'n_sub_steps'\] = 0: must be an integer >= 1"),
    ({"n_sub_steps": 2.5}, r"'n_sub_steps'\] = 2.5: must be an integer >= 1"),
    ({"n_sub_steps": 5, "control_timestep": 0.01}, "control_timestep .* or n_sub_steps, not both"),
    ({"flat_observation": "yes"}, r"'flat_observation'\] = 'yes': must be True or False"),
    ({"time_limt": 30}, r"environment_kwargs\['time_limt'\]: unknown; allowed time_limit"),
])
def test_suite_load_names_a_bad_environment_argument(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        suite.load("hover_swing_damping", environment_kwargs=kwargs)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"seed": 0}, r"task_kwargs\['seed'\]: unknown; allowed random, action"),
    ({"random": True}, "random = True: expected a non-negative integer seed"),
    ({"random": 1.5}, "random = 1.5"),
    ({"assignments": "airframe=puma"}, r"assignments = 'airframe=puma': expected a list .*\['airframe=puma'\]"),
    ({"assignments": ["airframe=puma", 3]}, "assignments: 3 is not a 'key=value' string"),
])
def test_suite_load_names_a_bad_task_argument(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        suite.load("hover_swing_damping", task_kwargs=kwargs)


def test_suite_load_wants_its_keyword_groups_as_dicts():
    with pytest.raises(ConfigError, match="environment_kwargs = 30: expected a dict with keys from time_limit"):
        suite.load("hover_swing_damping", environment_kwargs=30)
    with pytest.raises(ConfigError, match=r"task_kwargs = \[0\]: expected a dict with keys from random"):
        suite.load("hover_swing_damping", task_kwargs=[0])


def test_suite_load_takes_n_sub_steps_in_place_of_the_default_control_step():
    env = suite.load("hover_swing_damping", task_kwargs={"random": 0}, environment_kwargs={"n_sub_steps": 5})
    try:
        assert env.control_timestep() == pytest.approx(5 * env.physics.timestep())
    finally:
        env.close()


# ----------------------------------------------------------------------------- Gymnasium registration


def _bare_environment() -> dict:
    """The environment without MUJOCO_GL (and the PyOpenGL platform conftest sets with it)."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    env["SLUNG_MJ_CACHE"] = os.environ["SLUNG_MJ_CACHE"]
    return env


def test_the_registration_tables_match_the_tasks():
    assert {name: cls.TIME_LIMIT for name, cls in suite.TASKS.items()} == registration.TIME_LIMITS
    assert registration.CONTROL_TIMESTEP == suite.CONTROL_TIMESTEP
    assert set(registration.IDS) == set(suite.ALL_TASKS)


def test_importing_the_tasks_package_registers_the_ids_without_importing_mujoco():
    pytest.importorskip("gymnasium")
    code = textwrap.dedent("""
        import sys
        import slung_mj.tasks
        import gymnasium
        assert "mujoco" not in sys.modules and "dm_control" not in sys.modules, "MUJOCO_GL could not be chosen"
        print(gymnasium.spec("slung_mj/HoverSwingDamping-v0").max_episode_steps)
    """)
    out = subprocess.run([sys.executable, "-c", code], env=_bare_environment(), capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["1500"]


def test_every_id_makes_a_check_env_clean_env_in_an_interpreter_that_imported_only_gymnasium():
    """Gymnasium 1.x loads no plugins, so the ids' ``module:id`` form is what such a process uses.  No
    MUJOCO_GL is set: the env still declares ``rgb_array``, check_env renders it (in a render process), the
    calling process is left without a GL backend, and PyTorch's ``torch._dynamo`` imports after it (where
    torch is installed)."""
    pytest.importorskip("gymnasium")
    expected = {registration.MODULE_IDS[name]: math.ceil(cls.TIME_LIMIT / suite.CONTROL_TIMESTEP)
                for name, cls in suite.TASKS.items()}
    code = textwrap.dedent("""
        import importlib.util, json, math, os, sys, warnings
        import gymnasium
        from gymnasium.utils.env_checker import check_env

        assert not [m for m in sys.modules if m.startswith("slung_mj")]
        for module_id, steps in json.loads(sys.argv[1]).items():
            env = gymnasium.make(module_id)
            assert env.spec.max_episode_steps == steps, (module_id, env.spec.max_episode_steps)
            dm = env.unwrapped.dm_env
            # Gymnasium's TimeLimit and the task's own time limit end the episode at the same step
            assert math.ceil(dm._step_limit) == steps, (module_id, dm._step_limit)
            assert env.unwrapped.metadata["render_modes"] == ["rgb_array"]
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                check_env(env.unwrapped)
            env.close()
            # the plain id, now that the package is imported
            gymnasium.make(module_id.split(":")[1]).close()
        env = gymnasium.make(module_id, render_mode="rgb_array")
        env.reset(seed=0)
        frame = env.render()
        assert frame.shape == (240, 320, 3) and frame.dtype.name == "uint8" and frame.std() > 5, frame.std()
        worker = env.unwrapped.dm_env.physics._worker._proc
        env.close()
        assert worker.poll() is not None, "the render process outlived its env"
        assert "MUJOCO_GL" not in os.environ and "OpenGL.osmesa" not in sys.modules
        if importlib.util.find_spec("torch") is not None:
            import torch._dynamo  # noqa: F401
        print("ok")
    """)
    out = subprocess.run([sys.executable, "-c", code, json.dumps(expected)], env=_bare_environment(),
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.split() == ["ok"]


def test_an_env_built_with_rendering_turned_off_declares_no_render_mode():
    pytest.importorskip("gymnasium")
    code = textwrap.dedent("""
        from slung_mj.tasks.gym import SlungLoadEnv
        env = SlungLoadEnv("hover_swing_damping")
        print(env.metadata["render_modes"])
        env.close()
    """)
    out = subprocess.run([sys.executable, "-c", code], env={**_bare_environment(), "MUJOCO_GL": "disable"},
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.split() == ["[]"]
