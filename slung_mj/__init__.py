"""slung-mj: a helicopter carrying an external slung load, simulated in MuJoCo.

Quick start::

    from slung_mj import make_config, override, Simulator, hover_trim
    cfg = override(make_config("bo105"), ["sling.kind=elastic", "load.mass=500kg"])
    sim = Simulator(cfg)
    trim = hover_trim(sim)
    sim.step(500)
    print(sim.flight_state(), sim.sling_state())
"""
from .config import Config, ConfigError, load_airframe, make_config, override
from .sim import FlightState, PilotControls, RotorState, Simulator, SlingState
from .trim import HoverTrim, TrimError, hover_trim

__version__ = "0.1.0"
__all__ = ["Config", "ConfigError", "load_airframe", "make_config", "override", "Simulator", "PilotControls",
           "FlightState", "SlingState", "RotorState", "hover_trim", "HoverTrim", "TrimError"]
