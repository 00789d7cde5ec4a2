"""The schema of a run's record: its columns, array channels and topics, with units and frames.

No physics here: the sinks (CSV, NPZ, MCAP, Rerun, MP4) and the readers share these names; the run loop
fills the rows (:func:`slung_mj.runs.sampling.sample`).  Quantities are in flight-mechanics terms (body
FRD, earth NED, Euler 3-2-1, SI).

A record's layout is a :class:`Schema`: :data:`SINGLE` is the one of a run with one helicopter (the
:data:`COLUMNS`, :data:`VECTORS` and :data:`TOPICS` below); :func:`formation_schema` gives a twin-lift run's,
each helicopter's channels under its own name (``/helicopter_1/state``, ...).  The sinks take the schema of
the rows they are given.
"""
from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING

from ..config import CONTROL_NAMES, LEG_COUNTS, Config

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

#: the leg tension columns, ``leg_tension_<i>``: one per leg of the largest bridle (NaN beyond the sling's legs)
LEG_TENSIONS = tuple(f"leg_tension_{i}" for i in range(max(LEG_COUNTS)))

#: name -> (unit, description)
COLUMNS: dict[str, tuple[str, str]] = {
    "t": ("s", "sim time"),
    "x": ("m", "CG north, earth NED"), "y": ("m", "CG east"), "z": ("m", "CG down (altitude = -z)"),
    "phi": ("rad", "roll, Euler 3-2-1"), "theta": ("rad", "pitch"), "psi": ("rad", "heading"),
    "u": ("m/s", "body FRD inertial velocity"), "v": ("m/s", ""), "w": ("m/s", ""),
    "p": ("rad/s", "body FRD rates"), "q": ("rad/s", ""), "r": ("rad/s", ""),
    "airspeed": ("m/s", "true airspeed of the CG"),
    "theta_0": ("rad", "collective"), "theta_1s": ("rad", "longitudinal cyclic"),
    "theta_1c": ("rad", "lateral cyclic"), "theta_0t": ("rad", "tail-rotor collective"),
    "thrust": ("N", "main-rotor thrust"), "ct": ("-", "thrust coefficient"),
    "inflow_ratio": ("-", "lambda_0"), "beta_0": ("rad", "coning"),
    "beta_1c": ("rad", "longitudinal flapping (+ forward)"), "beta_1s": ("rad", "lateral flapping"),
    "power": ("W", "main-rotor shaft power"), "induced_power": ("W", ""), "torque": ("N m", "main-rotor torque"),
    "tail_thrust": ("N", "tail-rotor thrust (+ starboard)"),
    "tension": ("N", "sling tension at the hook (a bridle: the magnitude of its lines' force on the hook(s))"),
    **{name: ("N", "tension in leg i (one rope: leg 0 is the rope; NaN beyond sling.legs)" if i == 0 else "")
       for i, name in enumerate(LEG_TENSIONS)},
    "sling_length": ("m", "hook-to-load distance; with a hoist, its commanded length"),
    "hoist_length": ("m", "the hoist's payout (NaN without a hoist)"), "hoist_rate": ("m/s", "paying out > 0"),
    "cable_angle_long": ("rad", "theta_C, HALAS eq. 22"), "cable_angle_lat": ("rad", "phi_C, HALAS eq. 23"),
    "load_x": ("m", "load CG, earth NED"), "load_y": ("m", ""), "load_z": ("m", ""),
    "load_vx": ("m/s", "load velocity, earth NED"), "load_vy": ("m/s", ""), "load_vz": ("m/s", ""),
    "hook_x": ("m", "hook, earth NED"), "hook_y": ("m", ""), "hook_z": ("m", ""),
    "hook_fx": ("N", "sling force on the helicopter at the hook, body FRD"), "hook_fy": ("N", ""), "hook_fz": ("N", ""),
    "hook_mx": ("N m", "its moment about the CG, body FRD"), "hook_my": ("N m", ""), "hook_mz": ("N m", ""),
    "ap_theta_0": ("rad", "autopilot (stabiliser) command"), "ap_theta_1s": ("rad", ""), "ap_theta_1c": ("rad", ""),
    "ap_theta_0t": ("rad", ""),
    "pilot_theta_0": ("rad", "pilot input added to the autopilot"), "pilot_theta_1s": ("rad", ""),
    "pilot_theta_1c": ("rad", ""), "pilot_theta_0t": ("rad", ""),
    "wind_n": ("m/s", "the air's velocity at the CG, earth NED"), "wind_e": ("m/s", ""), "wind_d": ("m/s", ""),
    **{f"wind_{part}_{c}": ("m/s", f"the air's velocity at the {what}, earth NED" if c == "n" else "")
       for part, what in (("rotor", "main-rotor hub"), ("tail", "tail rotor"), ("fuselage", "fuselage point"),
                          ("load", "load, with the rotor's slipstream there (wind.rotor_wake)")) for c in "ned"},
}

#: name -> (unit, description) of the array-valued channels (one array per row)
VECTORS: dict[str, tuple[str, str]] = {
    "qpos": ("SI", "MuJoCo generalized positions (world frame, quaternions w-x-y-z): for exact replay"),
    "sling_points": ("m", "sling polyline hook -> load, earth NED, flattened (K x 3)"),
    "segment_tensions": ("N", "tension in each chain link, hook first (one tendon: one value; a bridle: each "
                              "line, main lines then legs)"),
    "leg_points": ("m", "a bridle's lines (main lines, then legs) as their two ends, top first, earth NED, "
                        "flattened (lines x 2 x 3); empty for one rope"),
    "load_quat": ("-", "load attitude, MuJoCo world, quaternion w-x-y-z"),
}


#: channel -> the record fields it carries (MCAP topics and Rerun plot groups use the same grouping)
TOPICS: dict[str, tuple[str, ...]] = {
    "/helicopter/state": ("t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "airspeed"),
    "/load/state": ("t", "load_x", "load_y", "load_z", "load_vx", "load_vy", "load_vz", "load_quat"),
    "/sling/state": ("t", "tension", "sling_length", "hoist_length", "hoist_rate", "cable_angle_long",
                     "cable_angle_lat", "hook_x", "hook_y", "hook_z", *LEG_TENSIONS, "sling_points",
                     "segment_tensions", "leg_points"),
    "/controls/pilot": ("t", *(f"pilot_{c}" for c in CONTROL_NAMES)),
    "/controls/autopilot": ("t", *(f"ap_{c}" for c in CONTROL_NAMES)),
    "/controls/applied": ("t", *CONTROL_NAMES),
    "/rotor/main": ("t", "thrust", "ct", "inflow_ratio", "beta_0", "beta_1c", "beta_1s", "power", "induced_power",
                    "torque"),
    "/rotor/tail": ("t", "tail_thrust"),
    "/hook/reaction": ("t", "hook_fx", "hook_fy", "hook_fz", "hook_mx", "hook_my", "hook_mz"),
    "/wind": ("t", "wind_n", "wind_e", "wind_d",
              *(f"wind_{part}_{c}" for part in ("rotor", "tail", "fuselage", "load") for c in "ned")),
    "/mujoco/qpos": ("t", "qpos"),
}


@dataclass(frozen=True, eq=False)
class Schema:
    """The layout of a record: its scalar columns, its array channels, and the channels (MCAP topics, Rerun plot
    groups) that carry them.

    Attributes:
        columns: record column -> (unit, description), one float per row.
        vectors: record channel -> (unit, description), one array per row (its length fixed for a run).
        topics: topic -> ((message field, record column), ...): a topic's fields in order, each with the record
            column it carries (a field's name may be shorter than its column's: ``x`` of ``/helicopter_1/state``
            is ``helicopter_1.x``).  A topic's array fields come after its scalars.
        kind: ``single`` (one helicopter) or ``formation``; the 3D sinks draw the scene it describes.
        helicopters: the helicopters' names, in the record's order (``("helicopter",)`` for one).
    """

    columns: Mapping[str, tuple[str, str]]
    vectors: Mapping[str, tuple[str, str]]
    topics: Mapping[str, tuple[tuple[str, str], ...]]
    kind: str = "single"
    helicopters: tuple[str, ...] = ("helicopter",)

    def __post_init__(self):
        for name in ("columns", "vectors", "topics"):  # read-only views: a schema is shared by every sink
            object.__setattr__(self, name, MappingProxyType(dict(getattr(self, name))))
        clash = set(self.columns) & set(self.vectors)
        if clash:
            raise ValueError(f"schema: {sorted(clash)} are both columns and array channels")
        for topic, fields in self.topics.items():
            for _, column in fields:
                if column not in self.columns and column not in self.vectors:
                    raise ValueError(f"schema topic {topic}: column {column!r} is not in the schema")

    @property
    def names(self) -> tuple[str, ...]:
        """Every record name: the columns, then the array channels."""
        return (*self.columns, *self.vectors)

    def unit_doc(self, name: str) -> tuple[str, str]:
        """(unit, description) of a record column or array channel."""
        return self.vectors[name] if name in self.vectors else self.columns[name]

    def __reduce__(self):  # pickles (the log writer process gets it) as plain dicts
        return (Schema, (dict(self.columns), dict(self.vectors), dict(self.topics), self.kind, self.helicopters))


def _same_names(topics: Mapping[str, Sequence[str]]) -> dict[str, tuple[tuple[str, str], ...]]:
    return {topic: tuple((f, f) for f in fields) for topic, fields in topics.items()}


#: the record of a run with one helicopter
SINGLE = Schema(COLUMNS, VECTORS, _same_names(TOPICS))

#: each helicopter's topics in a formation (under ``/<name>``): topic tail -> its fields
FORMATION_HELICOPTER_TOPICS = {
    "state": ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "airspeed"),
    "controls": CONTROL_NAMES,
    "rotor": ("thrust", "ct", "inflow_ratio", "power", "torque", "tail_thrust"),
    "line": ("tension", "hook_x", "hook_y", "hook_z"),
}
#: the columns each helicopter of a formation has under its name (``helicopter_1.x``), its topics' fields in
#: order, units as :data:`COLUMNS` says
FORMATION_HELICOPTER_COLUMNS = tuple(f for fields in FORMATION_HELICOPTER_TOPICS.values() for f in fields)
#: the formation's own column and array channel
FORMATION_CHANNELS = {
    "separation": ("m", "distance between the first two helicopters' CGs"),
    "line_points": ("m", "each line's two ends, top first, earth NED, flattened (lines x 2 x 3): each helicopter's "
                         "rope; with a spreader bar, then the load's line and the bar itself (lug to lug)"),
}


def formation_schema(names: Sequence[str]) -> Schema:
    """The record of a formation whose helicopters are ``names`` (``helicopter_1``, ...): ``t``, each
    helicopter's columns under its name (``helicopter_1.x``, :data:`FORMATION_HELICOPTER_COLUMNS`, units as in
    :data:`COLUMNS`; ``tension`` is its own line's, ``hook_*`` its hook's), the load's columns as in a single
    run, the separation, and the array channels ``qpos``, ``load_quat`` and ``line_points``.

    Topics: ``/<name>/state``, ``/<name>/controls``, ``/<name>/rotor``, ``/<name>/line`` per helicopter, the
    message fields named as in a single run (``x``, ``theta_0``, ...); ``/load/state``, ``/formation`` and
    ``/mujoco/qpos``."""
    names = tuple(names)
    columns: dict[str, tuple[str, str]] = {"t": COLUMNS["t"]}
    topics: dict[str, tuple[tuple[str, str], ...]] = {}
    for name in names:
        for c in FORMATION_HELICOPTER_COLUMNS:
            unit, doc = COLUMNS[c]
            if c == "tension":
                doc = "its line's tension at the hook"
            columns[f"{name}.{c}"] = (unit, doc)
        for tail, fields in FORMATION_HELICOPTER_TOPICS.items():
            topics[f"/{name}/{tail}"] = (("t", "t"), *((f, f"{name}.{f}") for f in fields))
    load = ("load_x", "load_y", "load_z", "load_vx", "load_vy", "load_vz")
    columns |= {c: COLUMNS[c] for c in load}
    columns["separation"] = FORMATION_CHANNELS["separation"]
    vectors = {"qpos": VECTORS["qpos"], "load_quat": VECTORS["load_quat"],
               "line_points": FORMATION_CHANNELS["line_points"]}
    topics["/load/state"] = tuple((f, f) for f in ("t", *load, "load_quat"))
    topics["/formation"] = (("t", "t"), ("separation", "separation"), ("line_points", "line_points"))
    topics["/mujoco/qpos"] = (("t", "t"), ("qpos", "qpos"))
    return Schema(columns, vectors, topics, kind="formation", helicopters=names)


def scene_info(cfg: Config) -> dict:
    """Geometry the 3D sinks draw (MCAP scene, Rerun), from a configuration: sizes [m], MuJoCo body axes (FLU)."""
    af = cfg.airframe
    g = af.geometry
    hub, tail = af.main_rotor.hub_position, af.tail_rotor.hub_position
    return {
        "fuselage": (g.fuselage_length, g.fuselage_width, g.fuselage_height),
        "hub_flu": (hub[0], -hub[1], -hub[2]),
        "tail_flu": (tail[0], -tail[1], -tail[2]),
        "rotor_radius": af.main_rotor.radius, "tail_radius": af.tail_rotor.radius,
        "load_kind": cfg.load.kind, "load_size": tuple(cfg.load.size),
    }
