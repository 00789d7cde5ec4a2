"""A run's start condition: its configuration, the simulator trimmed where the scenario starts (over the ground
in wind, or at an airspeed), the controller for it, and the reference it holds (the scenario's path, shaped
where it asks for it).  :mod:`slung_mj.runs.runner` flies from here; the task suite starts its episodes
from the same trim and controllers.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..analysis.trim import TrimPoint
from ..analysis.trim import trim as trim_flight
from ..config import Config, ConfigError, make_config, override
from ..control import Controller, HoverStabiliser, Reference, control_sensitivity
from ..model.sim import Simulator
from ..model.sling import start_altitude_for_clearance
from .scenario import Scenario, Start


def scenario_config(scenario: Scenario, assignments: Sequence[str] = ()) -> Config:
    """The scenario's configuration with the user's ``--set`` assignments on top."""
    cfg = override(make_config("bo105"), list(scenario.overrides))
    return override(cfg, list(assignments)) if assignments else cfg


def make_controller(cfg: Config, sim: Simulator, trim: TrimPoint, scenario: Scenario | None = None) -> Controller:
    """The controller ``cfg.controller`` names, for the trimmed simulator (``scenario``: unused, kept for the
    callers of earlier versions; a scenario's ALDS switch is its :class:`~slung_mj.runs.effects.AldsSwitch`)."""
    if cfg.controller == "autopilot":
        from ..control.autopilot.law import AutopilotLaw
        from ..control.autopilot.schedule import load_or_design

        return AutopilotLaw(load_or_design(cfg), sim, cfg, trim=trim)
    if cfg.controller == "none":
        from ..control.autopilot.law import FixedControls

        return FixedControls(trim.controls)
    return HoverStabiliser(control_sensitivity(sim), gravity=cfg.environment.gravity)


def controller_name(controller: Controller) -> str:
    """What a run records as its ``controller``: the controller's ``record_name`` where it has one (a class
    renamed keeps its earlier name in the records), else its class's name."""
    return getattr(controller, "record_name", type(controller).__name__)


def reference_path(scenario: Scenario, cfg: Config):
    """The scenario's path, with its shaped part convolved with the shaper of the autopilot's closed-loop
    pendulum (the linear model without ALDS, at the start's airspeed); (path, shaper or None)."""
    script = scenario.script
    if script.shaped_path is None:
        return script.path, None
    from ..control.autopilot.schedule import load_or_design
    from ..control.shaping import shape_path, shaper
    from .scenario import add_paths

    sched = load_or_design(override(cfg, ["controller=autopilot"]))
    k = int(np.argmin(np.abs(sched.speeds - scenario.start.airspeed)))
    omega, zeta = sched.pendulum_frequency[k], sched.pendulum_damping_open[k]
    if omega is None:
        raise ConfigError("scenario shaped_path: the configuration has no pendulum to shape for (no load)")
    amps, times = shaper(script.shaper, omega, zeta)
    info = {"kind": script.shaper, "omega": omega, "zeta": zeta, "amplitudes": list(amps), "times": list(times)}
    return add_paths(script.path, shape_path(script.shaped_path, amps, times)), info


def start_altitude(start: Start, cfg: Config) -> float:
    """The CG's start height above the ground [m]: ``start.altitude``, or the height that puts the trimmed
    load ``start.load_clearance`` above it."""
    if start.load_clearance is not None:
        return start_altitude_for_clearance(cfg, start.load_clearance)
    return start.altitude


def trim_start(sim: Simulator, start: Start, altitude: float, cache: bool = False) -> TrimPoint:
    """The simulator trimmed (and left) at the start: over the point ``altitude`` m above the earth origin,
    on ``start.heading``; at ``start.ground_speed`` along it where given, in hover over the ground where the
    start is a hover in wind, else at ``start.airspeed``.  ``cache``: through the trim cache (see
    :func:`slung_mj.analysis.trim.trim`)."""
    position = (0.0, 0.0, -altitude)
    psi = start.heading
    if start.ground_speed is not None:
        v = start.ground_speed
        return trim_flight(sim, ground_velocity=(v * math.cos(psi), v * math.sin(psi), 0.0), position=position,
                           psi=psi, cache=cache)
    if start.airspeed == 0.0 and any(w != 0.0 for w in sim.config.wind.velocity):
        # hover over the ground in wind: the helicopter holds its position and the air blows past it
        return trim_flight(sim, ground_velocity=(0.0, 0.0, 0.0), position=position, psi=psi, cache=cache)
    return trim_flight(sim, airspeed=start.airspeed, position=position, psi=psi, cache=cache)


def start(scenario: Scenario, cfg: Config, controller=None, trim_cache: bool = False) -> tuple[
        Simulator, TrimPoint, Controller, Reference, float, dict | None]:
    """The simulator trimmed at the scenario's start (through the trim cache where ``trim_cache``), its
    controller and the reference it holds, the start height [m], and the input shaper applied to the reference
    (None without one)."""
    st, script = scenario.start, scenario.script
    altitude = start_altitude(st, cfg)
    sim = Simulator(cfg, altitude=altitude)
    try:
        trim = trim_start(sim, st, altitude, trim_cache)
        if controller is None:
            stab = make_controller(cfg, sim, trim)
        elif isinstance(controller, Controller):
            stab = controller
        else:
            stab = controller(sim, trim, cfg)
        path, shaper_info = reference_path(scenario, cfg)
    except BaseException:
        sim.close()
        raise
    v_ground = sim.flight_state().velocity_earth
    ref = Reference(position=(0.0, 0.0, -altitude), psi=st.heading, trim=trim.controls, phi=trim.phi,
                    theta=trim.theta, velocity=tuple(v_ground), path=path, heading=script.heading,
                    attitude=script.attitude)
    return sim, trim, stab, ref, altitude, shaper_info


__all__ = ["scenario_config", "make_controller", "controller_name", "reference_path", "start_altitude", "trim_start",
           "start"]
