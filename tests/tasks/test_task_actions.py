"""The task suite's action interfaces and what makes the tasks learnable: a zero action holds the trim for a
whole episode in every task and both learnable interfaces; random residuals do not upset the hold; the
residual interface flies the autopilot exactly when the autopilot's residuals fit its bounds; reference
offsets are low-passed and rate-limited; the Gymnasium wrapper's observations are the dm_env's divided by
their declared scales and its Box's 0 is the interface's 0."""
from __future__ import annotations

import math

import numpy as np
import pytest

from slung_mj.tasks import actions, policies, suite
from slung_mj.tasks.base import OBSERVATIONS


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("SLUNG_MJ_CACHE", str(tmp_path_factory.getbasetemp() / "cache"))


#: how far the CG may stray from the task's reference [m] and the attitude from the trim's [rad] under a zero
#: action; the transit's reference decelerates at 1.5 m/s^2, which the hold flies by pitching up ~9 deg
HOLD_LIMITS = {"hover_swing_damping": (2.0, math.radians(5.0)), "load_placement": (2.0, math.radians(5.0)),
               "transit_with_load": (10.0, math.radians(20.0))}


@pytest.mark.parametrize("action", ["controls", "autopilot"])
@pytest.mark.parametrize("task", suite.ALL_TASKS)
def test_a_zero_action_holds_trim_for_the_whole_episode(task, action):
    env = suite.load(task, task_kwargs={"random": 1, "action": action})
    try:
        ts = env.reset()
        trim = env.task.trim
        far, tilt, steps = 0.0, 0.0, 0
        while not ts.last():
            ts = env.step(np.zeros(4))
            steps += 1
            obs = ts.observation
            far = max(far, float(np.linalg.norm(obs["position"])))
            tilt = max(tilt, abs(obs["euler"][0] - trim.phi), abs(obs["euler"][1] - trim.theta))
        assert env.task.status is None, (env.task.status, env.task.reason)
        assert ts.discount == 1.0 and steps == round(env.task.TIME_LIMIT / suite.CONTROL_TIMESTEP)
        assert far < HOLD_LIMITS[task][0] and tilt < HOLD_LIMITS[task][1], (far, math.degrees(tilt))
    finally:
        env.close()


def test_the_raw_controls_keep_the_open_loop_interface():
    """``raw_controls`` is the old interface: the airframe's travel, and the trim held open loop diverges (the
    hover phugoid, excited by the swing) where the hold keeps the CG within 2 m."""
    env = suite.load("hover_swing_damping", task_kwargs={"random": 0, "action": "raw_controls"})
    try:
        spec = env.action_spec()
        sim = env.physics.sim
        assert np.array_equal(spec.minimum, sim.control_min) and np.array_equal(spec.maximum, sim.control_max)
        assert "open loop" in spec.name
        policy = policies.TrimPolicy(env)
        ts = env.reset()
        far = 0.0
        while not ts.last():
            ts = env.step(policy(ts))
            far = max(far, float(np.linalg.norm(ts.observation["position"])))
        assert far > 5 * HOLD_LIMITS["hover_swing_damping"][0], far
    finally:
        env.close()


def test_uniformly_random_residuals_do_not_upset_the_hold():
    """What exploration looks like to the agent at first: every residual drawn uniformly over its bounds, each
    control step, for whole episodes."""
    env = suite.load("hover_swing_damping", task_kwargs={"random": 2})
    try:
        policy = policies.RandomPolicy(env, seed=4)
        for _ in range(2):
            _, steps, status = policies.episode_return(env, policy)
            assert status == "time limit" and steps == 1500
    finally:
        env.close()


def _controls(action: str, steps: int) -> np.ndarray:
    env = suite.load("hover_swing_damping", task_kwargs={"random": 6, "action": action})
    try:
        policy = policies.AutopilotPolicy(env)
        ts = env.reset()
        out = []
        for _ in range(steps):
            ts = env.step(policy(ts))
            out.append(env.physics.sim.controls.as_tuple())
        return np.array(out)
    finally:
        env.close()


def test_residuals_of_autopilot_minus_hold_fly_the_autopilot_exactly(monkeypatch):
    """The residual reaches the servos that the hold's feedback reads: with bounds wide enough for the
    autopilot's residuals, the residual interface flies the same controls as the autopilot itself."""
    raw = _controls("raw_controls", 150)
    monkeypatch.setattr(actions, "RESIDUAL_BOUNDS", np.full(4, 10.0))
    residual = _controls("controls", 150)
    assert np.abs(raw[1:] - raw[:-1]).max() > 1e-3  # the autopilot is working, not holding still
    np.testing.assert_allclose(residual, raw, rtol=0, atol=1e-9)


def test_residual_bounds_clip_and_the_hold_carries_the_rest():
    """Within the declared bounds the autopilot policy still damps the swing better than the zero action."""
    returns = {}
    for name, make in (("autopilot", policies.AutopilotPolicy), ("zero", policies.ZeroPolicy)):
        env = suite.load("hover_swing_damping", task_kwargs={"random": 100}, environment_kwargs={"time_limit": 20.0})
        try:
            np.testing.assert_array_equal(env.action_spec().maximum, actions.RESIDUAL_BOUNDS)
            returns[name] = np.mean([policies.episode_return(env, make(env))[0] for _ in range(3)])
        finally:
            env.close()
    assert returns["autopilot"] > returns["zero"] + 20.0, returns


def test_reference_offsets_are_low_passed_and_rate_limited():
    env = suite.load("hover_swing_damping", task_kwargs={"random": 3, "action": "autopilot"})
    try:
        env.reset()
        iface = env.task.actions
        dt = suite.CONTROL_TIMESTEP
        bound = actions.REFERENCE_BOUNDS
        # a full step north: the offset moves at the rate limit, then settles on the lag towards 5 m
        env.step(np.array([bound[0], 0.0, 0.0, 0.0]))
        assert iface.offset[0] == pytest.approx(actions.REFERENCE_RATE[0] * dt)
        path = [iface.offset[0]]
        for _ in range(749):  # 15 s
            env.step(np.array([1e3, 0.0, 0.0, 0.0]))  # beyond the bound: clipped to it
            path.append(iface.offset[0])
        assert np.all(np.diff(path) >= 0) and np.all(np.diff(path) <= actions.REFERENCE_RATE[0] * dt + 1e-12)
        assert path[-1] == pytest.approx(bound[0], abs=1e-3)
        assert env.task.get_observation(env.physics)["action_state"][0] == pytest.approx(1.0, abs=1e-3)
        # the autopilot flew the shifted point: the CG sits 5 m north of the task's reference
        pos = env.task.get_observation(env.physics)["position"]
        assert pos[0] == pytest.approx(bound[0], abs=1.0) and abs(pos[1]) < 1.0
        # exploration noise: uniform over the whole box at 50 Hz moves the held point by decimetres
        env.reset()
        rnd = np.random.RandomState(0)
        reach = 0.0
        for _ in range(500):
            env.step(rnd.uniform(-bound, bound))
            reach = max(reach, float(np.abs(iface.offset[:3]).max()))
        assert reach < 1.5, reach
    finally:
        env.close()


def test_the_gymnasium_box_zero_is_the_interface_zero_and_observations_are_scaled():
    pytest.importorskip("gymnasium")
    from slung_mj.tasks.gym import SlungLoadEnv

    gym_env = SlungLoadEnv("hover_swing_damping")
    dm_env = suite.load("hover_swing_damping", task_kwargs={"random": 5})
    try:
        obs, _ = gym_env.reset(seed=5)
        ts = dm_env.reset()
        for _ in range(3):
            for k, o in OBSERVATIONS.items():
                np.testing.assert_allclose(obs[k] * o.scale, ts.observation[k], rtol=1e-12, atol=1e-12)
                assert gym_env.observation_space[k].contains(obs[k])
            obs, *_ = gym_env.step(np.zeros(4, np.float32))
            ts = dm_env.step(np.zeros(4))
        # a unit action is the bound of each residual
        gym_env.step(np.ones(4, np.float32))
        np.testing.assert_allclose(gym_env.dm_env.task.actions.state, 1.0)
        raw = SlungLoadEnv("hover_swing_damping", normalise=False)
        try:
            obs_raw, _ = raw.reset(seed=5)
            assert obs_raw["tension"][0] > 1000.0  # newtons, not scaled
        finally:
            raw.close()
    finally:
        gym_env.close()
        dm_env.close()
