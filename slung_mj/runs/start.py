"""A run's start condition: its configuration, the simulator trimmed where the scenario starts (over the ground
in wind, or at an airspeed), the controller for it, and the reference it holds (the scenario's path, shaped
where it asks for it).  :mod:`slung_mj.runs.runner` flies from here; the task suite starts its episodes
from the same trim and controllers.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..analysis.trim import TrimPoint
from ..analysis.trim import trim as trim_flight
from ..config import Config, ConfigError, make_config, override
from ..control import Controller, HoverStabiliser, Reference, control_sensitivity
from ..model.sim import Simulator
from ..model.sling import start_altitude_for_clearance
from .scenario import Scenario


def scenario_config(scenario: Scenario, assignments: Sequence[str] = ()) -> Config:
    """The scenario's configuration with the user's ``--set`` assignments on top."""
    cfg = override(make_config("bo105"), list(scenario.overrides))
    return override(cfg, list(assignments)) if assignments else cfg


def make_controller(cfg: Config, sim: Simulator, trim: TrimPoint, scenario: Scenario) -> Controller:
    """The controller ``cfg.controller`` names, for the trimmed simulator."""
    if cfg.controller == "autopilot":
        from ..control.autopilot.law import AutopilotLaw
        from ..control.autopilot.schedule import load_or_design

        return AutopilotLaw(load_or_design(cfg), sim, cfg, alds=scenario.alds, trim=trim)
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
    if scenario.shaped_path is None:
        return scenario.path, None
    from ..control.autopilot.schedule import load_or_design
    from ..control.shaping import shape_path, shaper
    from .scenario import add_paths

    sched = load_or_design(override(cfg, ["controller=autopilot"]))
    k = int(np.argmin(np.abs(sched.speeds - scenario.airspeed)))
    omega, zeta = sched.pendulum_frequency[k], sched.pendulum_damping_open[k]
    if omega is None:
        raise ConfigError("scenario shaped_path: the configuration has no pendulum to shape for (no load)")
    amps, times = shaper(scenario.shaper, omega, zeta)
    info = {"kind": scenario.shaper, "omega": omega, "zeta": zeta, "amplitudes": list(amps), "times": list(times)}
    return add_paths(scenario.path, shape_path(scenario.shaped_path, amps, times)), info


def start(scenario: Scenario, cfg: Config, controller=None) -> tuple[Simulator, TrimPoint, Controller, Reference,
                                                                      float, dict | None]:
    """The simulator trimmed at the scenario's start, its controller and the reference it holds, the start
    height [m], and the input shaper applied to the reference (None without one)."""
    altitude = scenario.altitude
    if scenario.load_clearance is not None:
        altitude = start_altitude_for_clearance(cfg, scenario.load_clearance)
    sim = Simulator(cfg, altitude=altitude)
    position = (0.0, 0.0, -altitude)
    try:
        if scenario.airspeed == 0.0 and any(w != 0.0 for w in cfg.wind.velocity):
            # hover over the ground in wind: the helicopter holds its position and the air blows past it
            trim = trim_flight(sim, ground_velocity=(0.0, 0.0, 0.0), position=position, psi=scenario.heading)
        else:
            trim = trim_flight(sim, airspeed=scenario.airspeed, position=position, psi=scenario.heading)
        if controller is None:
            stab = make_controller(cfg, sim, trim, scenario)
        elif isinstance(controller, Controller):
            stab = controller
        else:
            stab = controller(sim, trim, cfg)
        path, shaper_info = reference_path(scenario, cfg)
    except BaseException:
        sim.close()
        raise
    v_ground = sim.flight_state().velocity_earth
    ref = Reference(position=position, psi=scenario.heading, trim=trim.controls, phi=trim.phi, theta=trim.theta,
                    velocity=tuple(v_ground), path=path, heading=scenario.heading_path, attitude=scenario.attitude)
    return sim, trim, stab, ref, altitude, shaper_info


__all__ = ["scenario_config", "make_controller", "controller_name", "reference_path", "start"]
