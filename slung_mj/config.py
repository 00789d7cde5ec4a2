"""Typed, validated configuration: airframe, sling, load, hook, environment, physics.

Every field is SI and carries its unit and allowed range in its metadata, so a
bad value is rejected with a message that names the field, the value and what
is allowed.  Configurations are frozen dataclasses; change them with
:func:`override` (dotted names, as ``--set`` on the command line) or
:func:`dataclasses.replace`.

Axes: positions and vectors on the airframe are body axes FRD (x forward,
y right, z down) relative to the CG; the wind is in earth axes NED.
"""
from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path
from typing import Any

from .units import FOOT, G0, SI_UNIT, UnitError, parse_quantity

CONTROL_NAMES = ("theta_0", "theta_1s", "theta_1c", "theta_0t")
CONTROL_INDEX = {name: i for i, name in enumerate(CONTROL_NAMES)}


class ConfigError(ValueError):
    """A configuration value is missing, unknown or out of range.  The message names the field."""


def _f(unit: str = "dimensionless", *, gt: float | None = None, ge: float | None = None,
       le: float | None = None, lt: float | None = None, doc: str = "", default: Any = dataclasses.MISSING,
       choices: tuple[str, ...] | None = None, length: int | None = None):
    meta = {"unit": unit, "gt": gt, "ge": ge, "le": le, "lt": lt, "doc": doc, "choices": choices, "length": length}
    if default is dataclasses.MISSING:
        return field(metadata=meta)
    if isinstance(default, (list, dict)):
        raise TypeError("use tuples for defaults")
    return field(default=default, metadata=meta)


# ----------------------------------------------------------------------------- airframe


@dataclass(frozen=True)
class MainRotor:
    """Main-rotor data (Padfield 2007, ch. 3 and the configuration tables, pp. 277-291)."""

    # upper bounds: beyond any helicopter built (the Mi-26: R = 16 m, 8 blades, 56 t), to refuse absurd input
    radius: float = _f("length", ge=0.5, le=20, doc="rotor radius R")
    blades: int = _f("dimensionless", ge=2, le=12, doc="number of blades N_b")
    chord: float = _f("length", ge=0.01, le=3, doc="blade chord c (constant)")
    omega: float = _f("rate", gt=0, le=100, doc="rotor speed Omega")
    lift_slope: float = _f("1/rad", gt=0, doc="blade section lift-curve slope a_0")
    twist: float = _f("angle", ge=-0.6, le=0.6, doc="linear twist theta_tw, root to tip (negative = washout)")
    flap_inertia: float = _f("inertia", gt=0, doc="blade flap moment of inertia I_beta about the hub")
    flap_spring: float = _f("moment_stiffness", ge=0, doc="equivalent centre-spring stiffness K_beta")
    delta0: float = _f(gt=0, doc="profile drag coefficient delta_0")
    delta2: float = _f(ge=0, doc="lift-dependent profile drag delta_2: delta = delta_0 + delta_2 C_T^2")
    shaft_tilt: float = _f("angle", ge=-0.35, le=0.35, doc="forward shaft tilt gamma_s")
    hub_position: tuple[float, float, float] = _f("length", length=3, doc="hub centre relative to the CG, body FRD")
    rotation: str = _f(choices=("anticlockwise", "clockwise"), doc="sense of rotation seen from above")
    induced_power_factor: float = _f(ge=1.0, le=2.0, default=1.15,
                                     doc="kappa: induced power = kappa T v_i (non-uniform inflow, tip loss)")
    profile_power_factor: float = _f(ge=3.0, le=6.0, default=4.65,
                                     doc="K in the profile power sigma delta (1 + K mu^2) / 8: 3 is blade-element "
                                         "theory without radial flow (Helisim), 4.65 adds the radial and reversed "
                                         "flow (Stepniewski and Keys)")
    inflow_gradient: str = _f(choices=("coleman", "pitt-peters", "none"), default="coleman",
                              doc="first-harmonic inflow lambda_1c = k_x lambda_0: coleman k_x = tan(chi/2) "
                                  "(Helisim), pitt-peters k_x = 15 pi/32 tan(chi/2), none k_x = 0")
    compressibility: bool = _f(default=True,
                               doc="profile-drag rise with blade Mach number (Lock's fourth-power law above "
                                   "drag_divergence_mach); Helisim has none")
    drag_divergence_mach: float = _f(ge=0.5, le=0.95, default=0.75,
                                     doc="M_dd of the blade section at zero lift (NACA 0012 and 23012: about 0.75)")
    shaft_rate_coupling: bool = _f(default=False,
                                   doc="resolve the yaw rate into shaft axes (r sin gamma_s acts as a roll rate "
                                       "on the rotor); Helisim omits it, see README")
    helisim_yaw_arm: bool = _f(default=False,
                               doc="give the rotor's lateral hub force Y_R the yawing-moment arm h_R sin(gamma_s) "
                                   "(Helisim's form, the shaft-axes rolling moment Y_R h_R resolved into body yaw) "
                                   "instead of the hub's own x; see README")

    @property
    def solidity(self) -> float:
        return self.blades * self.chord / (math.pi * self.radius)

    @property
    def disc_area(self) -> float:
        return math.pi * self.radius**2

    def lock_number(self, air_density: float) -> float:
        """gamma = rho a0 c R^4 / I_beta [-]."""
        return air_density * self.lift_slope * self.chord * self.radius**4 / self.flap_inertia

    @property
    def flap_frequency_ratio_sq(self) -> float:
        """lambda_beta^2 = 1 + K_beta / (I_beta Omega^2) for a centre-spring rotor."""
        return 1.0 + self.flap_spring / (self.flap_inertia * self.omega**2)


@dataclass(frozen=True)
class TailRotor:
    """Tail-rotor data.  Thrust acts along +y body (to starboard) for positive theta_0T."""

    radius: float = _f("length", ge=0.1, le=5, doc="tail-rotor radius R_T")
    blades: int = _f(ge=2, le=20, doc="number of blades (a fenestron has up to 18)")
    chord: float = _f("length", ge=0.01, le=1, doc="blade chord")
    omega: float = _f("rate", gt=0, le=1000, doc="tail-rotor speed Omega_T")
    lift_slope: float = _f("1/rad", gt=0, doc="lift-curve slope a_0T")
    twist: float = _f("angle", ge=-0.6, le=0.6, doc="linear twist")
    delta0: float = _f(gt=0, doc="profile drag coefficient")
    delta2: float = _f(ge=0, doc="lift-dependent profile drag coefficient")
    hub_position: tuple[float, float, float] = _f("length", length=3, doc="hub centre relative to CG, body FRD")
    induced_power_factor: float = _f(ge=1.0, le=2.0, default=1.2, doc="kappa_T")
    flap_inertia: float = _f("inertia", ge=0, default=0.0,
                             doc="blade flap inertia about its hinge; 0 = no coning (a teetering or rigid rotor)")
    delta3: float = _f("angle", ge=0.0, le=1.2, default=0.0,
                       doc="pitch-flap coupling delta_3: blade pitch falls by tan(delta_3) per radian of flap")
    fin_blockage: float = _f(ge=0.3, le=1.0, default=1.0,
                             doc="thrust factor for the fin's blockage of the tail-rotor wake "
                                 "(Padfield: 1 - 3 S_fn / (4 pi R_T^2))")
    torque_sign: float = _f(ge=-1.0, le=1.0, default=1.0,
                            doc="+1: the rotor drag torque on the airframe acts about +y body "
                                "(sense not in the source data)")
    pitch_rate_coupling: bool = _f(default=True,
                                   doc="the hub's fore-aft velocity includes the pitch rate's q z_T (the hub is "
                                       "above the CG); Helisim's tail rotor sees u alone, see README")

    @property
    def solidity(self) -> float:
        return self.blades * self.chord / (math.pi * self.radius)


@dataclass(frozen=True)
class Surface:
    """A lifting surface: tailplane half (roll_angle 0) or fin (roll_angle pi/2)."""

    name: str = _f(doc="surface name")
    position: tuple[float, float, float] = _f("length", length=3, doc="centre of pressure relative to CG, body FRD")
    area: float = _f("area", ge=0, doc="planform area")
    lift_slope: float = _f("1/rad", ge=0, doc="lift-curve slope dC_L/dalpha")
    incidence: float = _f("angle", ge=-0.5, le=0.5, doc="incidence added to the local flow angle")
    roll_angle: float = _f("angle", ge=-3.2, le=3.2, default=0.0, doc="0 = horizontal, pi/2 = vertical fin")
    cl_max: float = _f(gt=0, default=2.0, doc="|C_L| is capped here (stall)")


@dataclass(frozen=True)
class Fuselage:
    """Fuselage aerodynamics.

    ``model = "tables"``: the large-angle coefficient tables of the HEROES toolbox (Padfield's g(alpha)) at all
    angles.  ``model = "polynomial"``: Padfield's Helisim form, cubic polynomials in the fuselage incidence
    alpha_f and sideslip beta_f [rad], loads in N and N m at the reference dynamic pressure
    ``rho_ref V_ref^2 / 2``, used for |angle| up to ``polynomial_limit`` and blended smoothly into the tables
    over the next ``blend_width`` (the polynomials are a small-angle fit; HEROES switches abruptly at 20 deg).
    ``drag_area`` adds the equivalent flat-plate area of what the fuselage data leave out (hub, mast, skids).
    """

    plan_area: float = _f("area", ge=0, doc="S_p, reference area for C_X, C_Z, C_m")
    side_area: float = _f("area", ge=0, doc="S_s, reference area for C_Y, C_n")
    reference_length: float = _f("length", gt=0, doc="l_f, reference length for moments")
    position: tuple[float, float, float] = _f("length", length=3, doc="aerodynamic reference point relative to CG, FRD")
    model: str = _f(choices=("tables", "polynomial"), default="tables",
                    doc="tables: large-angle tables only; polynomial: Padfield's small-angle polynomials")
    reference_speed: float = _f("speed", gt=0, default=30.48, doc="V_ref of the polynomials (Padfield: 100 ft/s)")
    reference_density: float = _f("density", gt=0, default=1.225, doc="rho_ref of the polynomials")
    X_alpha: tuple[float, ...] = _f("force", length=4, default=(0.0, 0.0, 0.0, 0.0),
                                    doc="X_f(alpha_f) at the reference dynamic pressure, cubic coefficients")
    Z_alpha: tuple[float, ...] = _f("force", length=4, default=(0.0, 0.0, 0.0, 0.0), doc="Z_f(alpha_f), cubic")
    M_alpha: tuple[float, ...] = _f("moment", length=4, default=(0.0, 0.0, 0.0, 0.0), doc="M_f(alpha_f), cubic")
    Y_beta: tuple[float, ...] = _f("force", length=4, default=(0.0, 0.0, 0.0, 0.0), doc="Y_f(beta_f), cubic")
    N_beta: tuple[float, ...] = _f("moment", length=4, default=(0.0, 0.0, 0.0, 0.0), doc="N_f(beta_f), cubic")
    polynomial_limit: float = _f("angle", gt=0, le=0.7, default=0.349, doc="polynomials used up to this |angle|")
    blend_width: float = _f("angle", gt=0, le=0.7, default=0.175, doc="blend into the tables over this width")
    drag_area: float = _f("area", ge=0, le=100, default=0.0,
                          doc="extra equivalent flat-plate area (hub, mast, skids), drag along the airflow")


@dataclass(frozen=True)
class ControlLimits:
    """Pilot-control travel [rad of blade pitch]: (min, max) for each control."""

    theta_0: tuple[float, float] = _f("angle", length=2, doc="collective theta_0")
    theta_1s: tuple[float, float] = _f("angle", length=2, doc="longitudinal cyclic theta_1s (positive = aft stick)")
    theta_1c: tuple[float, float] = _f("angle", length=2, doc="lateral cyclic theta_1c")
    theta_0t: tuple[float, float] = _f("angle", length=2, doc="tail-rotor collective theta_0T")

    def as_arrays(self):
        return ([self.theta_0[0], self.theta_1s[0], self.theta_1c[0], self.theta_0t[0]],
                [self.theta_0[1], self.theta_1s[1], self.theta_1c[1], self.theta_0t[1]])


@dataclass(frozen=True)
class Geometry:
    """Dimensions for the visual and collision geoms (not used by the flight model)."""

    # bounds: geoms MuJoCo can build (it refuses near-zero sizes), at most the size of any helicopter
    fuselage_length: float = _f("length", ge=0.1, le=50, doc="cabin length")
    fuselage_width: float = _f("length", ge=0.1, le=20, doc="cabin width")
    fuselage_height: float = _f("length", ge=0.1, le=20, doc="cabin height")
    skid_height: float = _f("length", ge=0.1, le=10, doc="skid bottom below the CG")
    skid_track: float = _f("length", ge=0.1, le=20, doc="lateral distance between skids")
    skid_length: float = _f("length", ge=0.1, le=50, doc="skid tube length")


@dataclass(frozen=True)
class Airframe:
    """A helicopter: mass, inertia, rotors, surfaces, fuselage, controls and geometry.

    Inertia is about the CG in body FRD; ``Ixz`` follows Padfield's sign
    (``Ixz = integral of x z dm``, positive for all three reference aircraft).
    """

    name: str = _f(doc="short name")
    description: str = _f(doc="what this aircraft is, and the source of its data")
    # lower bounds: a small unmanned helicopter (10 kg); MuJoCo refuses bodies of almost no mass or inertia
    mass: float = _f("mass", ge=10, le=1e5, doc="aircraft mass")
    Ixx: float = _f("inertia", ge=0.01, le=1e7, doc="roll inertia about CG")
    Iyy: float = _f("inertia", ge=0.01, le=1e7, doc="pitch inertia about CG")
    Izz: float = _f("inertia", ge=0.01, le=1e7, doc="yaw inertia about CG")
    Ixz: float = _f("inertia", ge=-1e7, le=1e7, doc="roll-yaw product of inertia (Padfield sign)")
    hook_position: tuple[float, float, float] = _f("length", length=3, doc="cargo hook relative to CG, body FRD")
    main_rotor: MainRotor = _f(doc="main rotor")
    tail_rotor: TailRotor = _f(doc="tail rotor")
    surfaces: tuple[Surface, ...] = _f(doc="tailplane and fin")
    fuselage: Fuselage = _f(doc="fuselage aerodynamics")
    controls: ControlLimits = _f(doc="control travel")
    geometry: Geometry = _f(doc="visual/collision dimensions")
    installed_power: float = _f("power", gt=0, default=1e9,
                                doc="engine power available (trim limit on the total power)")
    transmission_efficiency: float = _f(gt=0.5, le=1.0, default=1.0,
                                        doc="main gearbox and tail drive: engine power = rotor shaft power / eta")
    accessory_power: float = _f("power", ge=0, default=0.0,
                                doc="engine power to accessories (generators, hydraulics, oil cooler fan)")
    centreline_tailplane: bool = _f(default=False,
                                    doc="put the horizontal surfaces on the centreline (y = 0), as Helisim's "
                                        "tailplane, which gives Z_tp and M_tp = l_tp Z_tp only (Padfield 2007, "
                                        "ch. 3, the empennage); the Lynx's and Puma's one-sided tailplanes give no "
                                        "rolling moment")


# ----------------------------------------------------------------------------- sling, load, scene

#: Default longline: 15 m of 16 mm (5/8 in) 12-strand HMPE rope, the common
#: synthetic external-load longline.  Linear density 0.17 kg/m and axial
#: stiffness EA = 6.5 MN (about 1 % strain at a quarter of the 25 t minimum
#: breaking load) are representative of manufacturers' data sheets for 5/8 in
#: HMPE 12-strand rope; treat them as typical values, not a specific product.
DEFAULT_SLING_LENGTH = 15.0
DEFAULT_SLING_MASS_PER_LENGTH = 0.17
DEFAULT_SLING_EA = 6.5e6


@dataclass(frozen=True)
class Sling:
    """The sling between the cargo hook and the load.

    kinds: ``rigid`` (inextensible, tension-only tendon), ``elastic`` (HALAS
    appendix eqs. 11-20 spring-damper, tension only), ``chain`` (N capsule links
    with axial spring-dampers and free bending, after Cao's flexible sling).
    """

    kind: str = _f(choices=("rigid", "elastic", "chain"), default="elastic", doc="sling model")
    length: float = _f("length", ge=0.1, le=200, default=DEFAULT_SLING_LENGTH, doc="unstretched length L_0")
    mass_per_length: float = _f("linear_density", ge=0, le=50, default=DEFAULT_SLING_MASS_PER_LENGTH,
                                doc="linear density (chain: distributed; rigid/elastic: massless)")
    axial_stiffness: float = _f("force", ge=1e3, le=1e12, default=DEFAULT_SLING_EA,
                                doc="EA; spring constant c = EA / L_0")
    damping_ratio: float = _f(ge=0, le=2, default=0.05, doc="D in d = 2 D sqrt(c m_L) (HALAS eq. 18)")
    segments: int = _f(ge=2, le=200, default=8, doc="chain: number of capsule links N")
    bend_damping_ratio: float = _f(ge=0, le=2, default=0.1,
                                   doc="chain: bending damping as a damping ratio of one free link's own swing")
    diameter: float = _f("length", ge=1e-3, le=0.5, default=0.016, doc="rope diameter (capsule radius = d/2)")
    hoist: bool = _f(default=False, doc="a rescue hoist pays the sling out and in (elastic sling): its rest "
                                       "length follows hoist_schedule within hoist_speed and hoist_acceleration")
    hoist_schedule: tuple[float, ...] = _f(default=(0.0, DEFAULT_SLING_LENGTH),
                                           doc="commanded length: time [s], length [m] pairs, t0, L0, t1, L1, ... "
                                               "(linear between, held after the last)")
    hoist_speed: float = _f("speed", gt=0, le=5, default=1.0,
                            doc="the winch's largest cable speed (rescue hoists: about 1-1.5 m/s)")
    hoist_acceleration: float = _f("acceleration", gt=0, le=20, default=0.5, doc="the winch's largest acceleration")

    @property
    def stiffness(self) -> float:
        """Spring constant c = EA / L_0 [N/m]."""
        return self.axial_stiffness / self.length


#: 8 x 6 x 6 ft cargo container (the Thanapalan seed's references; Heli-Dyn+'s rigid load)
CONTAINER_SIZE = (8 * FOOT, 6 * FOOT, 6 * FOOT)


@dataclass(frozen=True)
class Load:
    """The slung load: none, a point mass (HALAS) or a rigid box (Heli-Dyn+).

    Drag (HALAS eq. 10, Heli-Dyn+ eqs. 8-9): F = -1/2 rho S C_D |V| V on the
    airspeed V of the load, C_D = C_D0 + C_Dalpha alpha^2 (box; alpha from the
    load-axis airflow), C_D = C_D0 for the point mass.
    """

    kind: str = _f(choices=("none", "point", "box"), default="point", doc="load model")
    mass: float = _f("mass", ge=0.1, le=50000, default=500.0, doc="load mass m_L")
    size: tuple[float, float, float] = _f("length", ge=0.01, le=50, length=3, default=CONTAINER_SIZE,
                                          doc="box length, width, height (point: sphere diameter = size[0] / 2)")
    drag_area: float | None = _f("area", ge=0, default=None,
                                 doc="reference area S_L; None = the load's frontal area (box: width x height; "
                                     "point: the sphere's cross-section)")
    cd0: float = _f(ge=0, le=5, default=1.0, doc="C_D0")
    cd_alpha: float = _f(ge=-5, le=5, default=0.0, doc="C_Dalpha [1/rad^2]")
    swivel: bool = _f(default=True, doc="box: its yaw is tied to the helicopter's by the yaw spring-damper of "
                                        "Heli-Dyn+ eq. 14 (the swivel hook's residual coupling); false: free in yaw")
    yaw_stiffness: float = _f("moment_stiffness", ge=0, default=100.0, doc="K in Heli-Dyn+ eq. 14")
    yaw_damping: float = _f("moment_damping", ge=0, default=200.0, doc="C in Heli-Dyn+ eq. 14")

    @property
    def reference_area(self) -> float:
        """S_L [m^2]: ``drag_area`` if given, else the frontal area of the box or of the sphere."""
        if self.drag_area is not None:
            return self.drag_area
        if self.kind == "box":
            return self.size[1] * self.size[2]
        return math.pi * (self.size[0] / 4) ** 2


@dataclass(frozen=True)
class Hook:
    """The cargo hook.  ``position`` None = the airframe's hook position."""

    position: tuple[float, float, float] | None = _f("length", length=3, default=None,
                                                     doc="hook relative to CG, body FRD (HALAS r_HSP)")


@dataclass(frozen=True)
class Wind:
    """The air's velocity, earth axes NED: steady, plus an optional discrete 1-cos gust,
    ``gust_amplitude (1 - cos(2 pi (t - gust_start) / T)) / 2`` along ``gust_direction`` (T = gust_duration, or
    gust_length over the speed through the air; :class:`slung_mj.model.atmosphere.Gust`), plus optional Dryden
    turbulence (see :mod:`slung_mj.model.atmosphere`), seeded by ``seed``."""

    velocity: tuple[float, float, float] = _f("speed", length=3, default=(0.0, 0.0, 0.0),
                                              doc="steady wind, earth axes NED (the velocity of the air)")
    gust_amplitude: float = _f("speed", ge=0, le=50, default=0.0, doc="peak of the 1-cos gust (0: none)")
    gust_direction: tuple[float, float, float] = _f(length=3, ge=-1, le=1, default=(0.0, 1.0, 0.0),
                                                    doc="direction of the gust's air velocity, NED (normalised)")
    gust_start: float = _f("time", ge=0, default=5.0, doc="sim time the gust begins")
    gust_duration: float = _f("time", gt=0, le=600, default=2.0, doc="length of the 1-cos gust in time")
    gust_length: float = _f("length", ge=0, le=5000, default=0.0,
                            doc="length of the 1-cos gust in space (0: use gust_duration); its duration is this "
                                "over the speed through the air")
    turbulence: str = _f(choices=("none", "dryden"), default="none",
                         doc="continuous turbulence: Dryden, MIL-F-8785C low altitude")
    intensity: str = _f(choices=("speed_20ft", "light", "moderate", "severe"), default="speed_20ft",
                        doc="turbulence intensity: W_20 = speed_20ft, or light 15 kt, moderate 30 kt, severe 45 kt "
                            "(MIL-F-8785C)")
    speed_20ft: float = _f("speed", ge=0, le=50, default=15 * 1852.0 / 3600.0,
                           doc="wind speed at 20 ft, W_20, for the turbulence intensities")
    frozen_field: bool = _f(default=True, doc="each part sees the gusts and turbulence at its own place "
                                              "(Taylor's frozen field); false: all at the CG's")


@dataclass(frozen=True)
class Autopilot:
    """The autopilot (``controller = "autopilot"``): an LQR design on the linear model with the load, gain
    scheduled on airspeed (see :mod:`slung_mj.control.autopilot`), its actuators and its cable-angle sensor."""

    mode: str = _f(choices=("position", "velocity", "load", "attitude"), default="position",
                   doc="position: hold a point (hover) or a point moving at the reference velocity; velocity: "
                       "hold the ground velocity, height and heading; load: hold the load over a point (ALPS); "
                       "attitude: follow the scenario's attitude references (ACAH), height held")
    alds: bool = _f(default=True, doc="automatic load damping: feed the cable angles and rates back (HALAS)")
    schedule_speeds: tuple[float, ...] = _f("speed", ge=0, le=80,
                                            default=tuple(kt * 1852.0 / 3600.0 for kt in (0, 20, 40, 60, 80, 100, 120)),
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


@dataclass(frozen=True)
class Environment:
    air_density: float = _f("density", ge=0.05, le=2, default=1.225, doc="rho (ISA sea level)")
    gravity: float = _f("acceleration", gt=0, le=30, default=G0, doc="g (standard gravity by default)")
    speed_of_sound: float = _f("speed", ge=250, le=400, default=340.294, doc="a (ISA sea level)")


@dataclass(frozen=True)
class Physics:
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
    controller: str = _f(choices=("stabiliser", "autopilot", "none"), default="stabiliser",
                         doc="who flies: the hover stabiliser, the autopilot, or nobody (fixed trim controls)")
    seed: int = _f(ge=0, default=0, doc="random seed for anything random in a run")

    @property
    def hook_position(self) -> tuple[float, float, float]:
        return self.hook.position if self.hook.position is not None else self.airframe.hook_position

    @property
    def load_mass(self) -> float:
        return 0.0 if self.load.kind == "none" else self.load.mass



# ----------------------------------------------------------------------------- validation


#: what a configuration's name may be, where it becomes part of a file or folder name: a path separator or
#: ".." would put the folder elsewhere, a leading dot hide it, a leading dash read as an option, a space or a
#: control character break a shell's use of it
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}")


def _check_number(path: str, value: Any, meta: dict) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{path} = {value!r}: expected a number in {SI_UNIT.get(meta['unit'], meta['unit'])}")
    unit = SI_UNIT.get(meta["unit"], meta["unit"])
    if math.isnan(value) or math.isinf(value):
        raise ConfigError(f"{path} = {value}: must be a finite number ({_range_text(meta)} {unit})")
    for _key, ok in (("gt", value > (meta["gt"] if meta["gt"] is not None else -math.inf)),
                    ("ge", value >= (meta["ge"] if meta["ge"] is not None else -math.inf)),
                    ("lt", value < (meta["lt"] if meta["lt"] is not None else math.inf)),
                    ("le", value <= (meta["le"] if meta["le"] is not None else math.inf))):
        if not ok:
            raise ConfigError(f"{path} = {value:g} {unit}: out of range, allowed {_range_text(meta)} {unit}")


def _check_inertia(af: Airframe, path: str) -> None:
    """The inertia tensor of a rigid body: positive definite, and each principal-axis moment at most the sum
    of the other two (the triangle inequality every real mass distribution satisfies)."""
    ixx, iyy, izz, ixz = af.Ixx, af.Iyy, af.Izz, af.Ixz
    for a, b, c, names in ((ixx, iyy, izz, "Izz <= Ixx + Iyy"), (iyy, izz, ixx, "Ixx <= Iyy + Izz"),
                           (ixx, izz, iyy, "Iyy <= Ixx + Izz")):
        if c > a + b:
            raise ConfigError(f"{path}Ixx, Iyy, Izz = {ixx:g}, {iyy:g}, {izz:g} kg m^2: not a rigid body's "
                              f"inertia (needs {names})")
    if ixx * izz <= ixz * ixz:
        raise ConfigError(f"{path}Ixz = {ixz:g} kg m^2: the inertia tensor is not positive definite "
                          f"(needs Ixz^2 < Ixx Izz = {ixx * izz:g})")


def _check_hook(cfg: Config) -> None:
    """The hook within the airframe: inside the fuselage's length and width (an explicit ``hook.position`` up
    to 1.5 m outboard, on a hoist boom), and from the top of the cabin down to 1.5 m below the skids (a hook
    on a short strop)."""
    g = cfg.airframe.geometry
    x, y, z = cfg.hook_position
    name = "hook.position" if cfg.hook.position is not None else "airframe.hook_position"
    # a hook placed explicitly may sit on a boom beside the cabin door (HALAS's rescue hoist): up to 1.5 m
    # outboard
    boom = 1.5 if cfg.hook.position is not None else 0.0
    for i, v, lo, hi in ((0, x, -g.fuselage_length / 2, g.fuselage_length / 2),
                         (1, y, -g.fuselage_width / 2 - boom, g.fuselage_width / 2 + boom),
                         (2, z, -g.fuselage_height, g.skid_height + 1.5)):
        if not lo <= v <= hi:
            raise ConfigError(f"{name}[{i}] = {v:g} m: outside the airframe, allowed {lo:g} to {hi:g} m "
                              f"(body FRD from the CG)")


def _did_you_mean(name: str, allowed) -> str:
    """`` (did you mean 'x'?)`` for the closest allowed name, or nothing."""
    import difflib

    close = difflib.get_close_matches(name, list(allowed), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def field_unit(cfg: Config, key: str) -> str:
    """The unit dimension (``mass``, ``length``, ...) of the configuration field with dotted name ``key``."""
    obj: Any = cfg
    meta: Any = {}
    for part in key.split("."):
        name, _, idx = part.partition("[")
        if not is_dataclass(obj) or name not in {f.name for f in fields(obj)}:
            raise ConfigError(f"{key}: unknown configuration field")
        meta = {f.name: f for f in fields(obj)}[name].metadata
        obj = getattr(obj, name)
        if idx:
            # an element has its vector's unit; a vector whose default is computed (hook.position: None until
            # the airframe gives it) has no elements to index yet, and needs none for its unit
            try:
                obj = None if obj is None else obj[int(idx.rstrip("]"))]
            except (ValueError, IndexError, TypeError):
                raise ConfigError(f"{key}: no element [{idx} in {name}") from None
    return meta.get("unit", "dimensionless")


def _range_text(meta: dict) -> str:
    lo = f"> {meta['gt']:g}" if meta["gt"] is not None else (f">= {meta['ge']:g}" if meta["ge"] is not None else "")
    hi = f"< {meta['lt']:g}" if meta["lt"] is not None else (f"<= {meta['le']:g}" if meta["le"] is not None else "")
    return " and ".join(t for t in (lo, hi) if t) or "any finite value"


def validate(obj: Any, path: str = "") -> None:
    """Check every field of a configuration dataclass; raise :class:`ConfigError` naming the first bad one."""
    for f in fields(obj):
        value = getattr(obj, f.name)
        name = f"{path}{f.name}"
        meta = f.metadata
        if is_dataclass(value):
            validate(value, name + ".")
            continue
        if isinstance(value, tuple) and value and is_dataclass(value[0]):
            for i, item in enumerate(value):
                validate(item, f"{name}[{i}].")
            continue
        if value is None:
            continue
        if not meta:
            continue
        # the declared type first: a TOML file may give "false" (a string, which is truthy) or 3.5 blades
        if f.type == "bool" and not isinstance(value, bool):
            raise ConfigError(f"{name} = {value!r}: expected true or false")
        if f.type == "int" and (isinstance(value, bool) or not isinstance(value, int)):
            raise ConfigError(f"{name} = {value!r}: expected a whole number")
        if f.type == "str" and not isinstance(value, str):
            raise ConfigError(f"{name} = {value!r}: expected text")
        if f.type in ("float", "float | None") and (isinstance(value, bool) or not isinstance(value, (int, float))):
            unit = SI_UNIT.get(meta.get("unit", ""), meta.get("unit", ""))
            raise ConfigError(f"{name} = {value!r}: expected a number in {unit}")
        if meta.get("choices"):
            if value not in meta["choices"]:
                raise ConfigError(f"{name} = {value!r}: unknown; allowed: {', '.join(meta['choices'])}")
            continue
        if isinstance(value, str):
            continue
        if isinstance(value, bool):
            continue
        if meta.get("length"):
            if not isinstance(value, tuple) or len(value) != meta["length"]:
                raise ConfigError(f"{name} = {value!r}: expected {meta['length']} numbers")
            for i, v in enumerate(value):
                _check_number(f"{name}[{i}]", v, meta)
            continue
        if isinstance(value, tuple):  # a list of any length
            if not value:
                raise ConfigError(f"{name} = (): expected at least one number")
            for i, v in enumerate(value):
                _check_number(f"{name}[{i}]", v, meta)
            continue
        _check_number(name, value, meta)
    if isinstance(obj, Airframe):
        _check_inertia(obj, path)
        if not NAME_PATTERN.fullmatch(obj.name) or ".." in obj.name:
            raise ConfigError(f"{path}name = {_short(obj.name)}: not usable in a file name (it names run folders, "
                              f"e.g. autopilot-NAME-TIME); allowed: 1 to 64 ASCII letters, digits, '_', '-', "
                              f"'.' and '+', beginning with a letter or digit (no '/', '\\', spaces or '..')")
    if isinstance(obj, Wind) and math.hypot(*obj.gust_direction) < 1e-6:
        raise ConfigError(f"{path}gust_direction = {obj.gust_direction}: a zero vector has no direction; "
                          f"allowed: any vector of length > 0 (it is normalised), e.g. 0,1,0; for no gust set "
                          f"{path}gust_amplitude = 0")
    if isinstance(obj, Autopilot) and len(set(obj.schedule_speeds)) < len(obj.schedule_speeds):
        raise ConfigError(f"{path}schedule_speeds = {obj.schedule_speeds}: a speed given twice (the gains are "
                          f"interpolated between design points); allowed: each speed once")
    if isinstance(obj, ControlLimits):
        for f in fields(obj):
            lo, hi = getattr(obj, f.name)
            if not lo < hi:
                raise ConfigError(f"{path}{f.name} = ({lo:g}, {hi:g}): the minimum must be below the maximum")
    if isinstance(obj, Sling) and obj.hoist:
        sch = obj.hoist_schedule
        if len(sch) < 2 or len(sch) % 2:
            raise ConfigError(f"{path}hoist_schedule = {sch}: expected time, length pairs (an even count)")
        times, lengths = sch[0::2], sch[1::2]
        if any(b <= a for a, b in zip(times, times[1:], strict=False)) or times[0] < 0:
            raise ConfigError(f"{path}hoist_schedule times {times}: must start at >= 0 s and increase")
        if any(not (0.5 <= v <= 200) for v in lengths):
            raise ConfigError(f"{path}hoist_schedule lengths {lengths}: allowed 0.5 to 200 m")
        if obj.kind != "elastic":
            why = ("a chain's links are fixed when the model is built" if obj.kind == "chain" else
                   "a rigid sling's length limit is a one-sided constraint that cannot follow a winch paying "
                   "out (the load would free-fall in steps)")
            raise ConfigError(f"{path}hoist = true with sling.kind = {obj.kind}: {why}; the hoist pays out the "
                              f"elastic tendon's rest length (sling.kind = elastic)")
    if isinstance(obj, Config):
        _check_hook(obj)
        if obj.load.kind == "box" and min(obj.load.size) <= 0:
            raise ConfigError(f"load.size = {obj.load.size}: all three dimensions must be > 0 m")
        if obj.load.kind == "point" and obj.load.size[0] <= 0:
            raise ConfigError(f"load.size[0] = {obj.load.size[0]}: must be > 0 m")


# ----------------------------------------------------------------------------- TOML I/O


AIRFRAME_DIR = Path(__file__).parent / "airframes"
BUILTIN_AIRFRAMES = ("bo105", "lynx", "puma")
MAX_AIRFRAME_BYTES = 1_000_000


def _from_dict(cls, data: dict, path: str):
    """Build dataclass ``cls`` from a TOML table, rejecting unknown keys."""
    if not isinstance(data, dict):  # e.g. main_rotor = 5, or a list of numbers where tables belong
        raise ConfigError(f"{path.rstrip('.')} = {_short(data)}: expected a table of {cls.__name__} fields")
    names = {f.name: f for f in fields(cls)}
    unknown = set(data) - set(names)
    if unknown:
        key = sorted(unknown)[0]
        raise ConfigError(f"{path}{key}: unknown key{_did_you_mean(key, names)}; allowed: {', '.join(names)}")
    kwargs = {}
    for name, f in names.items():
        if name not in data:
            if f.default is dataclasses.MISSING:
                raise ConfigError(f"{path}{name}: missing ({f.metadata.get('doc', '')})")
            continue
        value = data[name]
        sub = _FIELD_TYPES.get((cls, name))
        if sub is not None:
            if isinstance(value, list):
                kwargs[name] = tuple(_from_dict(sub, v, f"{path}{name}[{i}].") for i, v in enumerate(value))
            else:
                kwargs[name] = _from_dict(sub, value, f"{path}{name}.")
        elif isinstance(value, list):
            kwargs[name] = tuple(float(v) if isinstance(v, (int, float)) else v for v in value)
        else:
            kwargs[name] = value
    return cls(**kwargs)


_FIELD_TYPES = {
    (Airframe, "main_rotor"): MainRotor,
    (Airframe, "tail_rotor"): TailRotor,
    (Airframe, "surfaces"): Surface,
    (Airframe, "fuselage"): Fuselage,
    (Airframe, "controls"): ControlLimits,
    (Airframe, "geometry"): Geometry,
}


def load_airframe(name_or_path: str | Path) -> Airframe:
    """Load a built-in airframe by name (``bo105``, ``lynx``, ``puma``) or any TOML file with the same schema."""
    text = str(name_or_path)
    if text.lower() in BUILTIN_AIRFRAMES:
        path = AIRFRAME_DIR / f"{text.lower()}.toml"
    else:
        path = Path(text)
        if not path.suffix == ".toml" or not path.exists():
            raise ConfigError(f"airframe = {text!r}: unknown; allowed: {', '.join(BUILTIN_AIRFRAMES)} "
                              f"or the path of an airframe .toml file")
    # a FIFO or a device (/dev/zero) would hang or fill memory: only a regular file of sensible size is read
    if not path.is_file() or path.stat().st_size > MAX_AIRFRAME_BYTES:
        raise ConfigError(f"airframe file {path}: not a regular file of at most {MAX_AIRFRAME_BYTES // 1000} kB")
    try:
        # utf-8-sig: a byte-order mark (Windows editors write one) is not part of the TOML
        source = path.read_text(encoding="utf-8-sig")
        data = tomllib.loads(source)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"airframe file {path}: not valid TOML ({exc})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"airframe file {path}: not a text (UTF-8) file") from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        raise ConfigError(f"airframe file {path}: arrays or inline tables nested too deeply to read") from None
    data.pop("source", None)
    try:
        af = _from_dict(Airframe, data.get("airframe", data), "airframe.")
        validate(af, "airframe.")
    except RecursionError:  # a value nested too deeply even to print in the message
        raise ConfigError(f"airframe file {path}: a value nested too deeply (an airframe's are numbers, text "
                          f"and lists of numbers)") from None
    except ConfigError as exc:
        if path.parent == AIRFRAME_DIR:
            raise
        m = re.search(r"airframe\.([\w.\[\]]+) =", str(exc))
        line = _toml_line(source, m.group(1)) if m else None
        raise ConfigError(f"airframe file {path}{f', line {line}' if line else ''}: {exc}") from None
    return af


def _short(value: Any, limit: int = 60) -> str:
    """``repr(value)``, cut to ``limit`` characters (a value from a file may be long, or nested deeply)."""
    try:
        text = repr(value)
    except RecursionError:
        text = f"<a {type(value).__name__} nested too deeply>"
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _toml_line(text: str, field: str) -> int | None:
    """The line (1-based) of TOML ``text`` that sets ``field`` (``mass``, ``main_rotor.omega``,
    ``surfaces[1].area``; optionally under an ``[airframe]`` table), or None."""
    want = [(name, int(i) if i else None) for name, i in re.findall(r"([A-Za-z_][\w-]*)(?:\[(\d+)\])?", field)]
    current: list[tuple[str, int | None]] = []
    counts: dict[str, int] = {}
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if m := re.match(r"\[\[\s*([\w.-]+)\s*\]\]", line):
            names = m.group(1).split(".")
            counts[m.group(1)] = counts.get(m.group(1), -1) + 1
            current = [(n, None) for n in names[:-1]] + [(names[-1], counts[m.group(1)])]
        elif m := re.match(r"\[\s*([\w.-]+)\s*\]", line):
            current = [(n, None) for n in m.group(1).split(".")]
        elif m := re.match(r"([\w.-]+)\s*=", line):
            path = current + [(n, None) for n in m.group(1).split(".")]
            if path and path[0] == ("airframe", None):
                path = path[1:]
            if path == want:
                return number
    return None


def make_config(airframe: str | Path | Airframe = "bo105", **sections) -> Config:
    """A validated :class:`Config`; ``sections`` are dataclass instances or dicts of fields."""
    af = airframe if isinstance(airframe, Airframe) else load_airframe(airframe)
    kwargs = {}
    types = {"sling": Sling, "load": Load, "hook": Hook, "wind": Wind, "environment": Environment, "physics": Physics,
             "envelope": Envelope, "autopilot": Autopilot}
    for key, value in sections.items():
        if key in ("seed", "controller"):
            kwargs[key] = value
        elif key not in types:
            hint = _did_you_mean(key.split(".")[0], [*types, "airframe", "controller", "seed"])
            raise ConfigError(f"{key}: unknown section{hint}; allowed: airframe, {', '.join(types)}, controller, seed")
        elif isinstance(value, dict):
            kwargs[key] = _from_dict(types[key], {k: tuple(v) if isinstance(v, list) else v for k, v in value.items()},
                                     key + ".")
        else:
            kwargs[key] = value
    cfg = Config(airframe=af, **kwargs)
    validate(cfg)
    return cfg


# ----------------------------------------------------------------------------- --set overrides


def _parse_value(path: str, text: str, f: dataclasses.Field, current: Any) -> Any:
    meta = f.metadata
    unit = meta.get("unit", "dimensionless")
    dim = None if unit in ("dimensionless", "1/rad") else unit
    try:
        if meta.get("choices"):
            return text.strip().lower()
        if isinstance(current, bool) or f.type in ("bool",):
            low = text.strip().lower()
            if low in ("1", "true", "yes", "on"):
                return True
            if low in ("0", "false", "no", "off"):
                return False
            raise ConfigError(f"{path} = {text!r}: expected true or false")
        if meta.get("length"):
            parts = [p for p in text.strip().strip("[]()").split(",")]
            if len(parts) != meta["length"]:
                raise ConfigError(f"{path} = {text!r}: expected {meta['length']} comma-separated values")
            return tuple(_quantity(p, dim) for p in parts)
        if isinstance(current, tuple):  # a list of any length
            return tuple(_quantity(p, dim) for p in text.strip().strip("[]()").split(","))
        if isinstance(current, str):
            return text
        value = _quantity(text, dim)
        if isinstance(current, int) and not isinstance(current, bool):
            if not math.isfinite(value) or value != int(value):
                raise ConfigError(f"{path} = {text!r}: expected a whole number")
            return int(value)
        return value
    except UnitError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def _quantity(text: str, dim: str | None) -> float:
    try:
        return parse_quantity(text, dim)
    except UnitError:
        if dim is None:
            raise
        # allow a bare number for a dimensioned field, and a suffix of the same dimension
        raise


def override(cfg: Config, assignments: list[str] | dict[str, str]) -> Config:
    """Apply ``key=value`` overrides by dotted field name; return a new validated Config.

    ``airframe=NAME_OR_PATH`` replaces the airframe; ``airframe.main_rotor.omega=42``
    changes one field.  Values take unit suffixes (``60kt``, ``1100lb``, ``50ft``).
    """
    items = list(assignments.items()) if isinstance(assignments, dict) else [_split(a) for a in assignments]
    # a new airframe first, so that airframe.<field> overrides given with it apply to it, in any order
    items = [kv for kv in items if kv[0].strip() == "airframe"] + [kv for kv in items if kv[0].strip() != "airframe"]
    for key, text in items:
        key = key.strip()
        if key == "airframe":
            cfg = dataclasses.replace(cfg, airframe=load_airframe(text.strip()))
            continue
        if key.startswith("hook.position[") and cfg.hook.position is None:
            # one element of the hook's position: the others are the airframe's hook, which None stands for
            cfg = dataclasses.replace(cfg, hook=dataclasses.replace(cfg.hook, position=cfg.airframe.hook_position))
        cfg = _set_path(cfg, key.split("."), text, key, "")
    validate(cfg)
    return cfg


def _split(assignment: str) -> tuple[str, str]:
    if "=" not in assignment:
        raise ConfigError(f"--set {assignment!r}: expected key=value, e.g. load.mass=900kg")
    key, _, value = assignment.partition("=")
    return key, value


def _set_path(obj: Any, parts: list[str], text: str, full: str, prefix: str) -> Any:
    name = parts[0]
    index = None
    if name.endswith("]") and "[" in name:
        name, _, idx = name[:-1].partition("[")
        index = int(idx)
    names = {f.name: f for f in fields(obj)}
    if name not in names:
        raise ConfigError(f"--set {full}: unknown key {prefix}{name}{_did_you_mean(name, names)}; "
                          f"allowed here: {', '.join(names)}")
    f = names[name]
    current = getattr(obj, name)
    if index is not None:
        if current is None and f.metadata.get("length"):
            raise ConfigError(f"--set {full}: {name} is not set yet; set the whole vector first, e.g. "
                              f"{prefix}{name}=0,0,1")
        if not isinstance(current, tuple) or not (0 <= index < len(current)):
            raise ConfigError(f"--set {full}: {name} has no element [{index}]")
        if len(parts) == 1 and f.metadata.get("length"):  # one element of a vector, e.g. hook.position[2]=1.5m
            unit = f.metadata.get("unit", "dimensionless")
            try:
                value = _quantity(text, None if unit in ("dimensionless", "1/rad") else unit)
            except UnitError as exc:
                raise ConfigError(f"{full}: {exc}") from None
            return dataclasses.replace(obj, **{name: current[:index] + (value,) + current[index + 1:]})
        item = _set_path(current[index], parts[1:], text, full, f"{prefix}{name}[{index}].") if len(parts) > 1 else None
        if item is None:
            raise ConfigError(f"--set {full}: name a field of {name}[{index}]")
        new = current[:index] + (item,) + current[index + 1:]
        return dataclasses.replace(obj, **{name: new})
    if len(parts) > 1:
        if not is_dataclass(current):
            raise ConfigError(f"--set {full}: {name} has no fields")
        return dataclasses.replace(obj, **{name: _set_path(current, parts[1:], text, full, f"{prefix}{name}.")})
    if is_dataclass(current):
        raise ConfigError(f"--set {full}: {name} is a section; "
                          f"set one of its fields, e.g. {full}.{fields(current)[0].name}")
    if current is None and f.metadata.get("length"):
        current = (0.0,) * f.metadata["length"]
    return dataclasses.replace(obj, **{name: _parse_value(full, text, f, current)})


def from_dict(data: dict) -> Config:
    """The inverse of :func:`to_dict` for a whole :class:`Config` (e.g. read back from a log's metadata)."""
    types = {"sling": Sling, "load": Load, "hook": Hook, "wind": Wind, "environment": Environment, "physics": Physics,
             "envelope": Envelope, "autopilot": Autopilot}
    af = _from_dict(Airframe, data["airframe"], "airframe.")
    kwargs = {k: _from_dict(t, {n: tuple(v) if isinstance(v, list) else v for n, v in data[k].items()}, k + ".")
              for k, t in types.items() if k in data}
    cfg = Config(airframe=af, seed=int(data.get("seed", 0)), controller=data.get("controller", "stabiliser"),
                 **kwargs)
    validate(cfg)
    return cfg


def to_dict(obj: Any) -> Any:
    """A configuration as plain JSON-able data (for summaries and log metadata)."""
    if is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in fields(obj)}
    if isinstance(obj, tuple):
        return [to_dict(v) for v in obj]
    return obj
