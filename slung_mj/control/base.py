"""The controller protocol, after RotorPy: ``update(t, state, reference) -> controls``."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from ..sim import FlightState, PilotControls


@dataclass(frozen=True)
class Reference:
    """What the controller should hold: earth-axes position (NED) [m], heading [rad], trim controls and attitude."""

    position: tuple[float, float, float]
    psi: float
    trim: PilotControls
    phi: float
    theta: float


@runtime_checkable
class Controller(Protocol):
    """Runs at the control rate.  ``update`` returns the pilot controls [rad]."""

    def update(self, t: float, state: FlightState, reference: Reference) -> PilotControls: ...
