"""The airframe's configuration: main and tail rotor, lifting surfaces, fuselage, control travel, geometry,
and the :class:`Airframe` that holds them with its mass and inertia.

SI throughout; positions and vectors are body axes FRD (x forward, y right, z down) relative to the CG.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

from .base import NAME_PATTERN, ConfigError, _f, _short

CONTROL_NAMES = ("theta_0", "theta_1s", "theta_1c", "theta_0t")
CONTROL_INDEX = {name: i for i, name in enumerate(CONTROL_NAMES)}

#: ``only`` of the fuselage fields that the polynomial model alone uses
POLYNOMIAL = ("model", "polynomial")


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
                              doc="first-harmonic inflow lambda_1c = k_x lambda_0 of the quasi-steady inflow: "
                                  "coleman k_x = tan(chi/2) (Helisim), pitt-peters k_x = 15 pi/32 tan(chi/2), none "
                                  "k_x = 0 (with dynamic_inflow, Pitt and Peters' own gains)")
    dynamic_inflow: bool = _f(default=False,
                              doc="Pitt and Peters' dynamic inflow: the uniform and first-harmonic inflow are three "
                                  "states with their own time constants (about 0.85 / (4 lambda_0 Omega) for the "
                                  "uniform one in hover), driven by the thrust and the aerodynamic hub moments; "
                                  "false: solved to equilibrium at every step (quasi-steady, Helisim)")
    flap_dynamics: bool = _f(default=False,
                             doc="first-harmonic tip-path-plane dynamics (Chen's first-order flapping): the disc "
                                 "tilts beta_1c, beta_1s are two states with the rotor's flap time constant, about "
                                 "16 / (gamma Omega); false: quasi-steady (Helisim)")
    compressibility: bool = _f(default=True,
                               doc="profile-drag rise with blade Mach number (Lock's fourth-power law above "
                                   "drag_divergence_mach); Helisim has none")
    drag_divergence_mach: float = _f(ge=0.5, le=0.95, default=0.75,
                                     doc="M_dd of the blade section at zero lift (NACA 0012 and 23012: about 0.75)")
    ground_effect: bool = _f(default=True,
                             doc="Cheeseman and Bennett's ground effect: the image rotor's upwash reduces the inflow "
                                 "by (R/4z)^2 / (1 + (mu/lambda)^2), z the hub's height above the ground "
                                 "(Helisim has none)")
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
    # the polynomials' fields: used by model = polynomial only
    reference_speed: float = _f("speed", gt=0, default=30.48, only=POLYNOMIAL,
                                doc="V_ref of the polynomials (Padfield: 100 ft/s)")
    reference_density: float = _f("density", gt=0, default=1.225, only=POLYNOMIAL, doc="rho_ref of the polynomials")
    X_alpha: tuple[float, ...] = _f("force", length=4, default=(0.0, 0.0, 0.0, 0.0), only=POLYNOMIAL,
                                    doc="X_f(alpha_f) at the reference dynamic pressure, cubic coefficients")
    Z_alpha: tuple[float, ...] = _f("force", length=4, default=(0.0, 0.0, 0.0, 0.0), only=POLYNOMIAL,
                                    doc="Z_f(alpha_f), cubic")
    M_alpha: tuple[float, ...] = _f("moment", length=4, default=(0.0, 0.0, 0.0, 0.0), only=POLYNOMIAL,
                                    doc="M_f(alpha_f), cubic")
    Y_beta: tuple[float, ...] = _f("force", length=4, default=(0.0, 0.0, 0.0, 0.0), only=POLYNOMIAL,
                                   doc="Y_f(beta_f), cubic")
    N_beta: tuple[float, ...] = _f("moment", length=4, default=(0.0, 0.0, 0.0, 0.0), only=POLYNOMIAL,
                                   doc="N_f(beta_f), cubic")
    polynomial_limit: float = _f("angle", gt=0, le=0.7, default=0.349, only=POLYNOMIAL,
                                 doc="polynomials used up to this |angle|")
    blend_width: float = _f("angle", gt=0, le=0.7, default=0.175, only=POLYNOMIAL,
                            doc="blend into the tables over this width")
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

    def _check(self, path: str) -> None:
        """Each travel runs from a minimum up to a larger maximum."""
        for f in fields(self):
            lo, hi = getattr(self, f.name)
            if not lo < hi:
                raise ConfigError(f"{path}{f.name} = ({lo:g}, {hi:g}): the minimum must be below the maximum")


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

    def _check(self, path: str) -> None:
        """A rigid body's inertia, and a name that can be part of a run folder's name."""
        self._check_inertia(path)
        if not NAME_PATTERN.fullmatch(self.name) or ".." in self.name:
            raise ConfigError(f"{path}name = {_short(self.name)}: not usable in a file name (it names run folders, "
                              f"e.g. autopilot-NAME-TIME); allowed: 1 to 64 ASCII letters, digits, '_', '-', "
                              f"'.' and '+', beginning with a letter or digit (no '/', '\\', spaces or '..')")

    def _check_inertia(self, path: str) -> None:
        """The inertia tensor of a rigid body: positive definite, and each principal-axis moment at most the sum
        of the other two (the triangle inequality every real mass distribution satisfies)."""
        ixx, iyy, izz, ixz = self.Ixx, self.Iyy, self.Izz, self.Ixz
        for a, b, c, names in ((ixx, iyy, izz, "Izz <= Ixx + Iyy"), (iyy, izz, ixx, "Ixx <= Iyy + Izz"),
                               (ixx, izz, iyy, "Iyy <= Ixx + Izz")):
            if c > a + b:
                raise ConfigError(f"{path}Ixx, Iyy, Izz = {ixx:g}, {iyy:g}, {izz:g} kg m^2: not a rigid body's "
                                  f"inertia (needs {names})")
        if ixx * izz <= ixz * ixz:
            raise ConfigError(f"{path}Ixz = {ixz:g} kg m^2: the inertia tensor is not positive definite "
                              f"(needs Ixz^2 < Ixx Izz = {ixx * izz:g})")
