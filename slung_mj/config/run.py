"""The run: who flies (the autopilot's configuration), the physics step, the envelope that ends a run, and
:class:`Config`, everything a run needs.  SI throughout."""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..units import knots
from .air import Environment, Wind
from .airframe import Airframe
from .base import ConfigError, _f
from .sling import Hook, Load, Sling


@dataclass(frozen=True)
class Autopilot:
    """The autopilot (``controller = "autopilot"``): an LQR design on the linear model with the load, gain
    scheduled on airspeed (see :mod:`slung_mj.control.autopilot`), its actuators and its cable-angle sensor."""

    mode: str = _f(choices=("position", "velocity", "load", "attitude"), default="position",
                   doc="position: hold a point (hover) or a point moving at the reference velocity; velocity: "
                       "hold the ground velocity, height and heading; load: hold the load over a point (ALPS); "
                       "attitude: follow the scenario's attitude references (ACAH), height held")
    alds: bool = _f(default=True, doc="automatic load damping: feed the cable angles and rates back (HALAS)")
    # knots(), not kt * KNOT: that rounds twice, and 100 kt would move by a bit (and the cached designs with it)
    schedule_speeds: tuple[float, ...] = _f("speed", ge=0, le=80,
                                            default=tuple(knots(kt) for kt in (0, 20, 40, 60, 80, 100, 120)),
                                            doc="airspeeds of the gain schedule (design points)")
    actuator_lag: float = _f("time", gt=0, le=1, default=0.05, doc="first-order lag of every actuator")
    actuator_rate: float = _f("rate", gt=0, le=10, default=0.35,
                              doc="rate limit of the main-rotor actuators, of blade pitch (0.35 rad/s = 20 deg/s)")
    tail_actuator_rate: float = _f("rate", gt=0, le=10, default=0.7, doc="rate limit of the tail-rotor actuator")
    velocity_time_constant: float = _f("time", gt=0, le=30, default=2.5,
                                       doc="first-order command model of velocity commands (ADS-33 TRC: 2.5-5 s)")
    heading_time_constant: float = _f("time", gt=0, le=30, default=3.0,
                                      doc="first-order command model of heading commands")
    max_heading_rate: float = _f("rate", gt=0, le=1, default=0.1,
                                 doc="turn-rate limit of the command model (0.1 rad/s = 5.7 deg/s, twice a "
                                     "standard-rate turn)")
    sensor_noise: float = _f("angle", ge=0, le=0.5, default=0.0, doc="cable-angle sensor noise, 1 sigma")
    sensor_rate_noise: float = _f("rate", ge=0, le=1, default=0.0, doc="cable-angle-rate noise, 1 sigma")
    sensor_bias: float = _f("angle", ge=-0.5, le=0.5, default=0.0, doc="cable-angle sensor bias (both angles)")
    sensor_delay: float = _f("time", ge=0, le=1, default=0.0, doc="cable-angle sensor latency")
    sensor_rate: float = _f("frequency", ge=0, le=1000, default=0.0,
                            doc="cable-angle sensor update rate (0: every control tick)")

    def _check(self, path: str) -> None:
        """Each design point of the schedule once."""
        if len(set(self.schedule_speeds)) < len(self.schedule_speeds):
            raise ConfigError(f"{path}schedule_speeds = {self.schedule_speeds}: a speed given twice (the gains are "
                              f"interpolated between design points); allowed: each speed once")


@dataclass(frozen=True)
class Physics:
    """MuJoCo's step and integrator."""

    timestep: float = _f("time", ge=1e-5, le=0.02, default=0.002, doc="physics step (chain slings may use less)")
    integrator: str = _f(choices=("euler", "implicitfast", "rk4"), default="implicitfast", doc="MuJoCo integrator")


@dataclass(frozen=True)
class Envelope:
    """The limits that end a run (status ``upset`` or ``crashed``), checked at every log tick."""

    max_roll: float = _f("angle", gt=0, le=math.pi, default=math.radians(80.0), doc="|phi| beyond this: upset")
    max_pitch: float = _f("angle", gt=0, le=math.pi / 2, default=math.radians(80.0), doc="|theta| beyond this: upset")
    max_airspeed: float = _f("speed", gt=0, le=200, default=100.0,
                             doc="true airspeed beyond this: upset (the airframe data cover 0-140 kt = 72 m/s)")
    min_skid_clearance: float = _f("length", ge=-5, le=100, default=0.0,
                                   doc="skids this high above the ground or lower (CG height - skid height): crashed")
    max_rate: float = _f("rate", gt=0, le=50, default=2.0, doc="|p|, |q| or |r| beyond this: upset")
    max_saturation: float = _f("time", gt=0, default=5.0,
                               doc="a pilot control held at its travel limit longer than this: saturated")


@dataclass(frozen=True)
class Sweep:
    """A piloted frequency sweep on one control, added to the controller's command (flight-test practice, as in
    Tischler and Remple, Aircraft and Rotorcraft System Identification, ch. 5): two periods at the lowest
    frequency, then a sweep with exponentially rising frequency to the highest; the other axes are held by the
    controller.  ``axis = none``: no sweep."""

    axis: str = _f(choices=("none", "theta_0", "theta_1s", "theta_1c", "theta_0t"), default="none",
                   doc="the swept control (collective, longitudinal or lateral cyclic, tail-rotor collective)")
    f_min_hz: float = _f("frequency", gt=0, le=2, default=0.1, doc="lowest frequency (its two periods first)")
    f_max_hz: float = _f("frequency", gt=0, le=10, default=2.0, doc="highest frequency, at the sweep's end")
    amplitude: float = _f("angle", gt=0, le=0.1, default=0.004363,
                          doc="the input's amplitude (0.25 deg: in the linear range of the Bo105's hingeless rotor "
                              "with a 500 kg load on 15 m, whose pendulum the long periods excite)")
    duration: float = _f("time", gt=0, le=1000, default=90.0,
                         doc="the whole input, the two long periods included; a run lasts at least start + "
                             "duration + 20 s")
    start: float = _f("time", ge=0, le=1000, default=3.0, doc="when the input begins, after the trimmed start")

    def _check(self, path: str) -> None:
        """The band rises, and the duration holds the two long periods and a sweep after them."""
        if self.f_max_hz <= self.f_min_hz:
            raise ConfigError(f"{path}f_max_hz = {self.f_max_hz:g} Hz: must be above {path}f_min_hz = "
                              f"{self.f_min_hz:g} Hz")
        if self.duration <= 3.0 / self.f_min_hz:
            raise ConfigError(f"{path}duration = {self.duration:g} s: must exceed three periods of {path}f_min_hz "
                              f"({3.0 / self.f_min_hz:g} s): two long periods, then the sweep")


@dataclass(frozen=True)
class SpreaderBar:
    """A rigid bar between the helicopters of a twin lift (the CH-54 demonstrations flew one): each helicopter's
    rope (the ``sling`` section) holds one end of the bar, and one line from the bar's middle holds the load.  A
    bar as long as the separation hangs the ropes plumb, so that neither helicopter carries the other's pull
    sideways.  ``length = 0``: no bar, each rope holds the load itself."""

    length: float = _f("length", ge=0, le=500, default=0.0,
                       doc="between the bar's two rope lugs (0: no bar, the ropes meet at the load)")
    mass: float = _f("mass", gt=0, le=5000, default=120.0,
                     doc="the bar's mass, spread along its length (a 20 m aluminium tube of 15 cm with 5 mm walls "
                         "weighs about 120 kg)")
    diameter: float = _f("length", gt=0, le=2, default=0.15, doc="the bar's diameter (its drag and its drawing)")
    lug_height: float = _f("length", gt=0, le=2, default=0.15,
                           doc="the rope lugs above, and the load line's lug below, the bar's axis (the bar hangs "
                               "upright: its axis below the lugs of its ropes)")
    line_length: float = _f("length", gt=0, le=200, default=5.0,
                            doc="unstretched line from the bar's lower lug to the load (elastic, the rope's EA and "
                                "damping ratio)")
    cd: float = _f(ge=0, le=3, default=1.2,
                   doc="drag coefficient of the bar's cross-flow, on its diameter times its length (a circular "
                       "cylinder's, subcritical)")


@dataclass(frozen=True)
class Formation:
    """Several helicopters carrying one load between them (twin lift: the CH-54 demonstrations; Li, Horn and
    Langelaan's coordinated transport): each of the same airframe, with its own hook and its own rope (the
    ``sling`` section) to the one load (the ``load`` section).  ``helicopters = 1``: the single helicopter."""

    helicopters: int = _f(ge=1, le=2, default=1, doc="how many helicopters carry the load (2: twin lift)")
    separation: float = _f("length", gt=0, le=500, default=20.0,
                           doc="the distance between the helicopters' CGs (twin lift)")
    formation: str = _f(choices=("side", "trail"), default="side",
                        doc="side by side (abreast, the line between them across the flight path) or in trail "
                            "(one behind the other)")
    min_separation: float = _f("length", ge=0, le=500, default=0.0,
                               doc="the closest the helicopters' CGs may come in plan (0: no limit but their rotor "
                                   "tips' 1 m clearance): a run that comes closer ends upset")
    spreader_bar: SpreaderBar = _f(default=SpreaderBar(),
                                   doc="a bar between the helicopters' ropes, the load on one line below it")


@dataclass(frozen=True)
class Config:
    """Everything a run needs, SI throughout."""

    airframe: Airframe
    sling: Sling = Sling()
    load: Load = Load()
    hook: Hook = Hook()
    wind: Wind = Wind()
    environment: Environment = Environment()
    physics: Physics = Physics()
    envelope: Envelope = Envelope()
    autopilot: Autopilot = Autopilot()
    sweep: Sweep = Sweep()
    rig: Formation = Formation()
    controller: str = _f(choices=("stabiliser", "autopilot", "none"), default="stabiliser",
                         doc="who flies: the hover stabiliser, the autopilot, or nobody (fixed trim controls)")
    seed: int = _f(ge=0, default=0, doc="random seed for anything random in a run")

    @property
    def hook_position(self) -> tuple[float, float, float]:
        return self.hook.position if self.hook.position is not None else self.airframe.hook_position

    @property
    def load_mass(self) -> float:
        return 0.0 if self.load.kind == "none" else self.load.mass

    def _check(self, path: str) -> None:
        """The hook within the airframe: inside the fuselage's length and width (an explicit ``hook.position`` up
        to 1.5 m outboard, on a hoist boom), and from the top of the cabin down to 1.5 m below the skids (a hook
        on a short strop).  Body FRD from the CG [m]."""
        g = self.airframe.geometry
        name = f"{path}hook.position" if self.hook.position is not None else f"{path}airframe.hook_position"
        # a hook placed explicitly may sit on a boom beside the cabin door (HALAS's rescue hoist): up to 1.5 m
        # outboard
        boom = 1.5 if self.hook.position is not None else 0.0
        points = [(name, self.hook_position, boom)]
        if self.hook.count == 2:
            points += [(f"{path}hook.positions[{k}]", p, 0.0) for k, p in enumerate(self.hook_positions)]
        for name, (x, y, z), boom in points:
            for i, v, lo, hi in ((0, x, -g.fuselage_length / 2, g.fuselage_length / 2),
                                 (1, y, -g.fuselage_width / 2 - boom, g.fuselage_width / 2 + boom),
                                 (2, z, -g.fuselage_height, g.skid_height + 1.5)):
                if not lo <= v <= hi:
                    raise ConfigError(f"{name}[{i}] = {v:g} m: outside the airframe, allowed {lo:g} to {hi:g} m "
                                      f"(body FRD from the CG)")
        self._check_rigging(path)
        self._check_formation(path)

    def _check_formation(self, path: str) -> None:
        """Twin lift (rig.helicopters = 2): one point load on one elastic rope from each helicopter's one hook, long
        enough to reach below the middle of the formation.  Elastic: two rigid ropes would hold the load on a
        circle by MuJoCo's soft length limits, slack above the length and millimetres from millions of newtons
        below, where the formation's trim cannot converge (a rope of the default EA stretches 36 mm on 30 m under
        the 7.8 kN of half a 1,500 kg load)."""
        if self.rig.helicopters == 1:
            if self.rig.spreader_bar.length > 0:
                raise ConfigError(f"{path}rig.spreader_bar.length = {self.rig.spreader_bar.length:g} m with "
                                  f"{path}rig.helicopters = 1: a spreader bar joins two helicopters' ropes; allowed: "
                                  f"{path}rig.spreader_bar.length = 0, or {path}rig.helicopters = 2")
            return
        allowed = {"load.kind": ("point",), "sling.kind": ("elastic",), "sling.legs": (1,), "hook.count": (1,)}
        for key, ok in allowed.items():
            section, name = key.split(".")
            value = getattr(getattr(self, section), name)
            if value not in ok:
                raise ConfigError(f"{path}{key} = {value} with {path}rig.helicopters = {self.rig.helicopters}: twin "
                                  f"lift hangs one point load on one rope from each helicopter's hook; allowed: "
                                  f"{path}{key} = {' or '.join(str(v) for v in ok)}")
        if self.rig.min_separation >= self.rig.separation:
            raise ConfigError(f"{path}rig.min_separation = {self.rig.min_separation:g} m with {path}rig.separation = "
                              f"{self.rig.separation:g} m: allowed below the separation (0: no limit)")
        bar = self.rig.spreader_bar
        if bar.length == 0:
            reach, to = self.rig.separation / 2, "the load below the middle of the formation"
        else:
            reach, to = abs(self.rig.separation - bar.length) / 2, f"its end of the {bar.length:g} m spreader bar"
        if self.sling.length <= reach * 1.05:
            raise ConfigError(f"{path}sling.length = {self.sling.length:g} m with {path}rig.separation = "
                              f"{self.rig.separation:g} m: each rope must reach {to}, {reach:g} m sideways; allowed: "
                              f"sling.length above {1.05 * reach:g} m (18 deg from the horizontal), or a smaller "
                              "separation")

    def _check_rigging(self, path: str) -> None:
        """A bridle (sling.legs > 1) holds a box by its attach points; two hooks split a bridle's legs."""
        legs, load = self.sling.legs, self.load
        if legs > 1 and load.kind != "box" and load.kind != "none":
            raise ConfigError(f"{path}sling.legs = {legs} with {path}load.kind = {load.kind}: a bridle's legs "
                              f"hold a box by its attach points; allowed: {path}load.kind = box, or "
                              f"{path}sling.legs = 1")
        if load.attach_points is not None and len(load.attach_points) != 3 * legs:
            raise ConfigError(f"{path}load.attach_points: {len(load.attach_points) // 3} points for "
                              f"{path}sling.legs = {legs}; give one point (x, y, z) per leg")
        if self.hook.count == 2 and legs == 1:
            raise ConfigError(f"{path}hook.count = 2 with {path}sling.legs = 1: tandem hooks share a bridle's "
                              f"legs (one or two to each hook); allowed: {path}sling.legs = 2 or 4")

    @property
    def hook_positions(self) -> tuple[tuple[float, float, float], ...]:
        """Each cargo hook relative to the CG, body FRD [m]: ``hook.count`` of them, fore first (one: the hook
        position; two: ``hook.positions``, or the hook position +- a quarter of the cabin's length along x)."""
        if self.hook.count == 1:
            return (self.hook_position,)
        p = self.hook.positions
        if p is not None:
            return ((p[0], p[1], p[2]), (p[3], p[4], p[5]))
        x, y, z = self.hook_position
        d = self.airframe.geometry.fuselage_length / 4
        return ((x + d, y, z), (x - d, y, z))
