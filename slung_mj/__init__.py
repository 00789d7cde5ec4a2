"""slung-mj: a helicopter carrying an external slung load, simulated in MuJoCo.

Quick start::

    from slung_mj import make_config, override, Simulator, hover_trim
    cfg = override(make_config("bo105"), ["sling.kind=elastic", "load.mass=500kg"])
    sim = Simulator(cfg)
    trim = hover_trim(sim)
    sim.step(500)
    print(sim.flight_state(), sim.sling_state())

The names below are imported on first use, so that ``MUJOCO_GL`` can still be chosen (for offscreen
rendering) after ``import slung_mj`` and before anything imports ``mujoco``.
"""
from __future__ import annotations

import importlib

__version__ = "0.1.0"

_LAZY = {
    "Config": "config", "ConfigError": "config", "load_airframe": "config", "make_config": "config",
    "override": "config",
    "Simulator": "model.sim",
    "PilotControls": "model.state", "FlightState": "model.state", "SlingState": "model.state",
    "RotorState": "model.state",
    "trim": "analysis.trim", "hover_trim": "analysis.trim", "HoverTrim": "analysis.trim", "TrimPoint": "analysis.trim",
    "TrimError": "analysis.trim",
    "linearize": "analysis.linearize", "LinearModel": "analysis.linearize",
    "Scenario": "runs.scenario", "doublet": "runs.scenario", "vertical_profile": "runs.scenario",
    "run_scenario": "runs.runner", "RunResult": "runs.runner", "RunStatus": "runs.status",
}
__all__ = list(_LAZY)


def __getattr__(name):
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module 'slung_mj' has no attribute {name!r}")
