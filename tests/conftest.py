"""Shared helpers for the physics tests: fixed-hook rigs and period measurement."""
from __future__ import annotations

import os

# offscreen rendering: MuJoCo reads this when it is first imported, which happens below
os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"] if os.environ["MUJOCO_GL"] != "glfw" else "")

import numpy as np
import pytest

from slung_mj import Simulator, make_config, override


def measure_period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean period [s] from the upward zero crossings of x - mean(x), linearly interpolated."""
    y = x - np.mean(x)
    idx = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    if len(idx) < 3:
        raise AssertionError(f"only {len(idx)} upward zero crossings: no oscillation to measure")
    tc = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return float(np.mean(np.diff(tc)))


def fixed_hook_sim(*assignments, mount="fixed"):
    """A simulator with the helicopter welded to the world (or translating) and no aerodynamics on it."""
    cfg = override(make_config("bo105"), ["load.drag_area=0", *assignments])
    sim = Simulator(cfg, mount=mount, aero=False, altitude=40.0)
    sim.set_state(position=(0.0, 0.0, -40.0))
    return sim


def record(sim: Simulator, duration: float, fn, every: int = 1):
    """Step ``sim`` for ``duration`` s, returning (t, values) with values = fn(sim) after each ``every`` steps."""
    n = int(round(duration / sim.timestep))
    ts, vs = [], []
    for k in range(n):
        sim.step(1)
        if k % every == 0:
            ts.append(sim.time)
            vs.append(fn(sim))
    return np.array(ts), np.array(vs)


@pytest.fixture(scope="session")
def padfield_reference():
    """Padfield's hover matrices, read from the package's data (the one copy, cited in its header)."""
    from slung_mj.studies.validation import reference_data

    return reference_data()
