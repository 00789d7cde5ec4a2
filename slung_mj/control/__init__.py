"""Control: the controller protocol and the minimal hover stabiliser."""
from .base import Controller, Reference
from .stabiliser import HoverStabiliser, control_sensitivity

__all__ = ["Controller", "Reference", "HoverStabiliser", "control_sensitivity"]
