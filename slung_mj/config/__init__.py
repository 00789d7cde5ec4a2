"""Typed, validated configuration: airframe, sling, load, hook, environment, physics.

Every field is SI and carries its unit and allowed range in its metadata, so a
bad value is rejected with a message that names the field, the value and what
is allowed.  Configurations are frozen dataclasses; change them with
:func:`override` (dotted names, as ``--set`` on the command line) or
:func:`dataclasses.replace`.

Axes: positions and vectors on the airframe are body axes FRD (x forward,
y right, z down) relative to the CG; the wind is in earth axes NED.

The modules: :mod:`.base` (fields, :class:`ConfigError`, :func:`validate`), :mod:`.airframe`,
:mod:`.sling` (sling, load and hook), :mod:`.air` (wind and environment), :mod:`.run` (autopilot, physics,
envelope and :class:`Config`) and :mod:`.toml_io` (TOML, ``--set`` overrides, the dict round trip).
Everything is importable from ``slung_mj.config`` itself.
"""
from __future__ import annotations

from .air import DRYDEN, Environment, Wind
from .airframe import (
    CONTROL_INDEX,
    CONTROL_NAMES,
    POLYNOMIAL,
    Airframe,
    ControlLimits,
    Fuselage,
    Geometry,
    MainRotor,
    Surface,
    TailRotor,
)
from .base import NAME_PATTERN, ConfigError, validate
from .run import Autopilot, Config, Envelope, Formation, Physics, SpreaderBar, Sweep
from .sling import (
    BOX,
    CHAIN,
    CONTAINER_SIZE,
    DEFAULT_SLING_EA,
    DEFAULT_SLING_LENGTH,
    DEFAULT_SLING_MASS_PER_LENGTH,
    ELASTIC,
    LEG_COUNTS,
    POINT_OR_BOX,
    TENDON,
    Hook,
    Load,
    Sling,
)
from .toml_io import (
    AIRFRAME_DIR,
    BUILTIN_AIRFRAMES,
    MAX_AIRFRAME_BYTES,
    SECTIONS,
    SETTINGS,
    field_unit,
    from_dict,
    load_airframe,
    make_config,
    override,
    to_dict,
)

__all__ = [
    # base
    "ConfigError", "validate", "NAME_PATTERN",
    # airframe
    "CONTROL_NAMES", "CONTROL_INDEX", "POLYNOMIAL", "MainRotor", "TailRotor", "Surface", "Fuselage",
    "ControlLimits", "Geometry", "Airframe",
    # sling, load and hook
    "DEFAULT_SLING_LENGTH", "DEFAULT_SLING_MASS_PER_LENGTH", "DEFAULT_SLING_EA", "CONTAINER_SIZE", "CHAIN",
    "ELASTIC", "BOX", "POINT_OR_BOX", "TENDON", "LEG_COUNTS", "Sling", "Load", "Hook",
    # air
    "DRYDEN", "Wind", "Environment",
    # run
    "Autopilot", "Physics", "Envelope", "Sweep", "SpreaderBar", "Formation", "Config",
    # TOML, overrides, round trip
    "AIRFRAME_DIR", "BUILTIN_AIRFRAMES", "MAX_AIRFRAME_BYTES", "SECTIONS", "SETTINGS", "load_airframe",
    "make_config", "override", "field_unit", "from_dict", "to_dict",
]
