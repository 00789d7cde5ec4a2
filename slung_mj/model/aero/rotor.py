"""Main- and tail-rotor models at the level of Padfield's Helisim level 1.

Compiled twin: ``slung_mj/model/_hotpath.c`` repeats MainRotorModel.compute (with the steps it calls:
_hub_wind, _thrust_without_inflow, _inflow (its ground effect included: _ground_factor), _vortex_ring_inflow,
_skew_gradient,
_flap_forcing, _flapping, _compressibility_power, and the rotor states' module's), the inflow module's _glauert
and _vortex_ring_blend, and TailRotorModel.compute expression by expression, in Python's order of evaluation
(main_rotor, thrust_without_inflow, inflow_qs, ground_factor, skew_gradient, flap_forcing, flapping,
vortex_ring_blend, glauert and
tail_rotor); the rotor states' steady solve (a trim's) stays in Python. A change here is made
there too, in the same order, or ``tests/model/test_hotpath.py`` fails; a parameter it reads is a field of
``_hotpath_fields.h``.
A change that moves the numbers on purpose: re-record the golden runs with
``python tests/golden/golden.py --write`` and say so in the commit.

Main rotor (Padfield 2007, ch. 3.2):

* blade-element thrust with linear twist, integrated in closed form over span
  and azimuth in hub-wind axes (Padfield eq. 3.87 form)::

      C_T = (a0 s / 2) [theta_0 (1/3 + mu^2/2) + mu/2 (theta_1sw + p_w/2)
                        + (1 + mu^2) theta_tw / 4 + (mu_z - lambda_0) / 2]

* uniform induced inflow from momentum theory (Glauert),
  ``lambda_0 = C_T / (2 sqrt(mu^2 + (lambda_0 - mu_z)^2))``, solved by Newton
  iteration to 1e-10 at every call, warm-started from the last solution; in
  the vortex-ring region of steep descent, where momentum theory has no
  physical solution, Leishman's empirical axial-flow curve is blended in;
* or (``dynamic_inflow``) Pitt and Peters' three inflow states, driven by the thrust and the aerodynamic hub
  moments, their rates written to MuJoCo activations (:mod:`~slung_mj.model.aero.rotor_states`);
* quasi-steady first-harmonic flapping of a centre-spring rotor
  (``lambda_beta^2 = 1 + K_beta / (I_beta Omega^2)``, stiffness number
  ``S_beta = 8 (lambda_beta^2 - 1) / gamma``), from harmonic balance of the
  rigid-blade flap equation with gyroscopic body-rate terms::

      beta'' + lambda_beta^2 beta = gamma/2 int r (U_T^2 theta + U_T U_P) dr
                                    + 2 (p cos psi - q sin psi)

  (derived for this package; the coefficients are Padfield's eqs. 3.70-3.72), or (``flap_dynamics``) the
  first-order tip-path-plane dynamics of its first harmonics (:mod:`~slung_mj.model.aero.rotor_states`);
* thrust normal to the tip-path plane, plus the profile H-force
  ``C_H = s delta mu / 4``; hub moments from the centre spring,
  ``(N_b/2) K_beta beta_1``;
* shaft power from energy: induced ``kappa T v_i`` + the profile dissipation
  ``rho A (Omega R)^3 s delta (1 + 3 mu^2) / 8`` + the work rate of the rotor
  force on the aircraft ``F . V`` (which includes the profile H-force, so the
  profile share of the shaft power is the blade-element ``s delta (1 + mu^2) / 8``),
  with ``delta = delta_0 + delta_2 C_T^2``.  The factor 3 on mu^2 is blade-element theory without radial
  flow (Helisim's); ``profile_power_factor`` K replaces it, 4.65 by default (Stepniewski and Keys' allowance
  for the radial and reversed flow, as quoted by Leishman, Principles of Helicopter Aerodynamics, 2nd ed.,
  ch. 5, who gives 4.5-4.7); the extra profile power is torque only (the H-force stays ``s delta mu / 4``).
  The torque reaction on the airframe is ``P / Omega``.
* first-harmonic inflow ``lambda_1c = k_x lambda_0`` (more downwash at the rear of the disc), with
  ``k_x = tan(chi/2)`` (Coleman, Feingold and Stempin; the form Padfield's Helisim uses, the default) or
  ``k_x = 15 pi/32 tan(chi/2)`` (the static gain of Pitt and Peters' dynamic inflow, from its L matrix with
  zero aerodynamic hub pitch and roll moments), chi the wake skew angle from the disc normal;
* ground effect (switchable, ``ground_effect``): Cheeseman and Bennett's image rotor ("The effect of the
  ground on a helicopter rotor in forward flight", ARC R&M 3021, 1955), a source of the rotor's strength
  mirrored in the ground, whose upwash at the disc reduces the inflow to ``k_G lambda`` with
  ``k_G = 1 - (R/4z)^2 / (1 + (mu/lambda)^2)`` (z the hub's height above the ground): at equal thrust the
  induced power falls by k_G, i.e. their ``T/T_inf = 1 / (1 - (R/4z)^2)`` in hover at equal induced power.  The
  rotor's own inflow lambda (the source's strength) is Glauert's out of ground effect; in forward flight k_G
  takes the out-of-ground-effect inflow at the same controls, then the inflow is solved again with k_G in the
  blade-element thrust.  z is held at 0.3 R or more (k_G >= 0.31), where the hub of a wrecked aircraft might
  reach; Cheeseman and Bennett's model is meant for z/R above about 0.5;
* compressibility (switchable, ``compressibility``): a section profile-drag rise
  ``Delta c_d = 20 (M - M_cr)^4`` above ``M_cr = M_dd - (0.1/80)^(1/3)`` (Lock's fourth-power law, as
  used by Gur, Mason and Schetz, "Full-configuration drag estimation", J. Aircraft 47(4), 2010, which
  makes ``d c_d/dM = 0.1`` at the drag-divergence Mach number M_dd), integrated over the disc with the local
  Mach number ``M_tip (r + mu sin psi)``:
  ``Delta C_P = (s/2) (1/2 pi) int int Delta c_d |u_T|^3 dr dpsi``.  It adds to the profile power and the
  torque; its H-force and its effect on the flapping are left out.

Conventions: shaft axes are body FRD tilted forward by the shaft tilt.
Azimuth psi is measured from the tail in the direction of rotation; blade pitch
``theta(psi) = theta_0 + theta_tw r + theta_1c cos psi + theta_1s sin psi`` and
flapping ``beta(psi) = beta_0 + beta_1c cos psi + beta_1s sin psi`` (beta_1c > 0:
disc tilted forward, Padfield's signs).  A clockwise rotor is computed in the
mirror image (y -> -y) and mirrored back, so that theta_1c keeps Padfield's
meaning for it too.

The hot path uses plain floats: :meth:`MainRotorModel.compute` is called every
physics step.
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ...config import MainRotor, TailRotor
from .inflow import PITT_PETERS_KX, _glauert, _vortex_ring_inflow
from .rotor_states import RotorStates

_INFLOW_KX = {"coleman": 1.0, "pitt-peters": PITT_PETERS_KX, "none": 0.0}
#: the least height of the hub above the ground [in rotor radii] that the ground effect takes (see module docstring)
GROUND_EFFECT_MIN_HEIGHT = 0.3
#: (R/4z)^2 below which the ground effect is left out (z above 250 R: a change of the inflow below 1e-6)
_GROUND_EFFECT_NEGLIGIBLE = 1e-6
#: advance-ratio grid of the compressibility power table
_MU_STEP = 0.005
_MU_MAX = 1.0

def compressibility_power(solidity: float, tip_mach: float, drag_divergence_mach: float,
                          advance_ratios: np.ndarray) -> np.ndarray:
    """Profile-power coefficient increment Delta C_P [-] from compressibility at each advance ratio (see the
    module docstring): Lock's fourth-power drag rise integrated over the disc (201 radial x 360 azimuth
    points, midpoint rule)."""
    m_cr = drag_divergence_mach - (0.1 / 80.0) ** (1.0 / 3.0)
    r = (np.arange(200) + 0.5) / 200.0
    psi = (np.arange(360) + 0.5) * (2.0 * math.pi / 360.0)
    out = np.zeros(len(advance_ratios))
    for k, mu in enumerate(advance_ratios):
        ut = np.abs(r[:, None] + mu * np.sin(psi)[None, :])
        dcd = 20.0 * np.clip(tip_mach * ut - m_cr, 0.0, None) ** 4
        out[k] = 0.5 * solidity * float(np.mean(dcd * ut**3))
    return out


class _CompressibilityTable:
    """:func:`compressibility_power` on the advance-ratio grid of the hot path, each grid point computed
    when first needed (about 2 ms each: a hover run needs two of the 201, not the whole table's 0.4 s at
    start-up); the values are those of the whole table, point for point."""

    def __init__(self, solidity: float, tip_mach: float, drag_divergence_mach: float):
        self.args = (solidity, tip_mach, drag_divergence_mach)
        self.grid = np.arange(0.0, _MU_MAX + _MU_STEP / 2, _MU_STEP)
        self.values: list[float | None] = [None] * len(self.grid)
        #: the same values for the compiled callback (slung_mj.model.hotpath), NaN where not computed yet
        self.buffer = np.full(len(self.grid), np.nan)

    def __len__(self) -> int:
        return len(self.values)

    def __getitem__(self, i: int) -> float:
        v = self.values[i]
        if v is None:
            v = self.values[i] = float(compressibility_power(*self.args, self.grid[i:i + 1])[0])
            self.buffer[i] = v
        return v


@functools.lru_cache(maxsize=32)
def _compressibility_table(solidity: float, tip_mach: float, drag_divergence_mach: float) -> _CompressibilityTable:
    """The table of one rotor and air, shared (a trim or a sweep builds many simulators of the same rotor)."""
    return _CompressibilityTable(solidity, tip_mach, drag_divergence_mach)


class MainRotorModel(RotorStates):
    """The main rotor: quasi-steady, or with the states of :class:`~slung_mj.model.aero.rotor_states.RotorStates`.
    One instance per simulator (it keeps the inflow as warm start)."""

    #: the inflow iteration's first warm start, lambda_0 of C_T = 0.005 in hover (sqrt(C_T / 2))
    INITIAL_INFLOW = math.sqrt(0.005 / 2.0)

    def __init__(self, rotor: MainRotor, air_density: float, speed_of_sound: float = 340.294):
        self.p = rotor
        self.rho = air_density
        r = rotor
        self.R = r.radius
        self.omega = r.omega
        self.tip = r.omega * r.radius
        self.area = math.pi * r.radius**2
        self.sigma = r.solidity
        self.a0 = r.lift_slope
        self.k_ct = 0.5 * r.lift_slope * self.sigma  # a0 s / 2
        self.twist = r.twist
        self.gamma = rotor.lock_number(air_density)
        self.lb2 = r.flap_frequency_ratio_sq
        self.s_beta = 8.0 * (self.lb2 - 1.0) / self.gamma
        self.hub_stiffness = 0.5 * r.blades * r.flap_spring  # N m/rad of disc tilt
        self.kappa = r.induced_power_factor
        self.delta0 = r.delta0
        self.delta2 = r.delta2
        self.mirror = -1.0 if r.rotation == "clockwise" else 1.0
        self.force_scale = air_density * self.area * self.tip**2  # N per unit C_T
        self.power_scale = self.force_scale * self.tip  # W per unit C_P
        self.kx = _INFLOW_KX[r.inflow_gradient]
        self.k_profile = r.profile_power_factor
        self.ground_effect = r.ground_effect
        self.ground_min = GROUND_EFFECT_MIN_HEIGHT * r.radius  # [m]
        self.ground_negligible = _GROUND_EFFECT_NEGLIGIBLE
        self.ground_factor = 1.0  # k_G of the last call [-]
        self.tip_mach = self.tip / speed_of_sound
        # Delta C_P against mu on a uniform grid (interpolated in the hot path); None when switched off
        self._dcp = None
        if r.compressibility:
            self._dcp = _compressibility_table(self.sigma, self.tip_mach, r.drag_divergence_mach)
        self.compressibility_power = 0.0  # [W], of the last call
        self.lam = self.INITIAL_INFLOW  # warm start for the inflow
        # the rotor's states (rotor_states.RotorStates): Pitt and Peters' dynamic inflow, the flapping's dynamics
        self.dynamic_inflow = r.dynamic_inflow
        self.flap_dynamics = r.flap_dynamics
        #: the states [-, rad]: (lambda_0, lambda_1c, lambda_1s) of a dynamic inflow (lambda_0 the rotor's own,
        #: before the ground's k_G), then (beta_1c, beta_1s) of the flapping's; shaft axes of the rotor's own sense
        #: (mirrored for a clockwise one); set from MjData.act before each call
        self.dynamic_state = ([self.INITIAL_INFLOW, 0.0, 0.0] if r.dynamic_inflow else []) + \
            ([0.0, 0.0] if r.flap_dynamics else [])
        self.n_states = len(self.dynamic_state)
        #: their time derivatives [1/s, rad/s] at the last call (their actuators' ctrl)
        self.dynamic_rate = (0.0,) * self.n_states
        #: solve the states' equilibrium at each call instead of taking them as given (a trim)
        self.hold_steady = False
        self.inflow_1c = 0.0  # a dynamic inflow's lambda_1c, lambda_1s of the last call [-], shaft axes
        self.inflow_1s = 0.0
        # outputs of the last call (SI unless noted)
        self.thrust = 0.0
        self.ct = 0.0
        self.inflow = self.lam  # lambda_0 [-], induced inflow ratio
        self.induced_velocity = 0.0
        self.beta_0 = 0.0
        self.beta_1c = 0.0
        self.beta_1s = 0.0
        self.power = 0.0
        self.induced_power = 0.0
        self.profile_power = 0.0
        self.torque = 0.0
        self.advance_ratio = 0.0
        self.vortex_ring = False

    def _hub_wind(self, p: float, q: float, theta_1s: float, theta_1c: float, cx: float,
                  sx: float) -> tuple[float, float, float, float]:
        """The body rates normalised by Omega (p_w, q_w [-]) and the cyclic pitch (theta_1sw, theta_1cw [rad])
        in hub-wind axes: x_w along the in-plane airspeed, whose direction is (cos chi, sin chi) = (cx, sx) in
        shaft axes; psi_w = psi + chi."""
        pb = p / self.omega
        qb = q / self.omega
        pw = pb * cx + qb * sx
        qw = -pb * sx + qb * cx
        t1sw = theta_1c * sx + theta_1s * cx
        t1cw = theta_1c * cx - theta_1s * sx
        return pw, qw, t1sw, t1cw

    def _inflow(self, theta_0: float, t1sw: float, pw: float, mu: float, mu2: float,
                muz: float, height: float) -> tuple[float, float]:
        """The uniform induced inflow ratio lambda_0 [-] and the thrust coefficient C_T [-]: blade-element
        thrust (linear in lambda_0) with Glauert's momentum inflow, warm-started from the last call, reduced in
        ground effect (``height``: the hub's above the ground [m]), and in the vortex-ring state the empirical
        curve blended in.  Keeps lambda_0 as the next warm start and sets :attr:`vortex_ring` and
        :attr:`ground_factor`."""
        ct0 = self._thrust_without_inflow(theta_0, t1sw, pw, mu, mu2, muz)
        kl = 0.5 * self.k_ct
        lam = _glauert(ct0, kl, mu, muz, self.lam, restart=0.05)
        kg = self._ground_factor(lam, mu2, height)
        if kg is None:
            kg = 1.0
        else:
            # the thrust C_T = ct0 - kl k_G lambda with the rotor's own inflow lambda from momentum
            lam = kg * _glauert(ct0, kl * kg, mu, muz, lam, restart=0.05)
        self.ground_factor = kg
        ct = ct0 - kl * lam
        # vortex-ring state: blend in Leishman's empirical axial-descent curve where momentum theory fails.
        # The blend starts at a descent rate of 0.25 v_h and is complete at 0.75 v_h, so hover and its
        # derivatives are pure momentum theory (the empirical curve's slope at V_c = 0 is not).
        self.vortex_ring = False
        if ct > 0.0 and muz > 0.0:
            lam_h = math.sqrt(0.5 * ct)
            if muz > 0.25 * lam_h and muz < 2.0 * lam_h and mu < lam_h:
                lam, ct = _vortex_ring_inflow(ct0, kl, lam, ct, mu, muz)
                self.vortex_ring = True
        self.lam = lam
        return lam, ct

    def _thrust_without_inflow(self, theta_0: float, t1sw: float, pw: float, mu: float, mu2: float, muz: float,
                               lam1s: float = 0.0) -> float:
        """The blade-element thrust coefficient at lambda_0 = 0 [-] (Padfield eq. 3.87 form, hub-wind axes): the
        thrust is linear in the uniform inflow, ``C_T = this - (a_0 s / 4) lambda_0``; ``lam1s`` the lateral
        first-harmonic inflow (a dynamic inflow's; it enters as the roll rate's opposite)."""
        a_part = (theta_0 * (1.0 / 3.0 + 0.5 * mu2) + 0.5 * mu * (t1sw + 0.5 * pw - 0.5 * lam1s)
                  + 0.25 * (1.0 + mu2) * self.twist + 0.5 * muz)
        return self.k_ct * a_part

    def _ground_factor(self, lam: float, mu2: float, height: float) -> float | None:
        """Cheeseman and Bennett's k_G = 1 - (R/4z)^2 lambda^2 / (lambda^2 + mu^2) [-] for the rotor's own inflow
        ``lam`` (out of ground effect) with the hub ``height`` [m] above the ground (held at ``ground_min`` or
        more); None where the ground effect is off or negligible (z above 250 R)."""
        if not self.ground_effect:
            return None
        z = height if height > self.ground_min else self.ground_min
        g = self.R / (4.0 * z)
        g = g * g
        if g > self.ground_negligible:
            l2 = lam * lam + 1e-12
            return 1.0 - g * l2 / (l2 + mu2)
        return None

    def _skew_gradient(self, lam: float, mu: float, muz: float) -> float:
        """The quasi-steady first-harmonic inflow lambda_1cw [-] of the skewed wake, hub-wind axes:
        ``k_x lambda_0 tan(chi/2)`` (Glauert/Coleman), chi the wake skew angle from the disc normal (Padfield
        2007, sec. 3.2.1); more downwash at the rear of the disc."""
        chi = math.atan2(mu, abs(lam - muz))
        return self.kx * lam * math.tan(0.5 * chi)

    def _flap_forcing(self, theta_0: float, t1sw: float, t1cw: float, pw: float, qw: float, lam: float, mu: float,
                      mu2: float, muz: float, lam1c: float, lam1s: float) -> tuple[float, float, float, float, float]:
        """The flap equation's harmonic balance in hub-wind axes (see the module docstring): coning beta_0 [rad]
        (quasi-steady) and, for the first harmonics, the cos and sin rows' right-hand sides r1, r2 and their
        aerodynamic cross-coupling c12, c21: ``s_beta b_1cw + c12 b_1sw = r1``, ``c21 b_1cw + s_beta b_1sw = r2``
        (each row in units of gamma/8), with the first-harmonic inflow ``lam1c``, ``lam1s`` (hub-wind axes;
        U_P = ... - r (lambda_1c cos psi_w + lambda_1s sin psi_w))."""
        tw = self.twist
        lam_up = muz - lam  # U_P constant part (upflow positive)
        g8 = self.gamma / 8.0
        beta0 = g8 / self.lb2 * (4.0 / 3.0 * lam_up + 2.0 / 3.0 * mu * pw + 4.0 / 3.0 * mu * t1sw
                                  + theta_0 * (1.0 + mu2) + tw * (2.0 / 3.0 * mu2 + 0.8) - 2.0 / 3.0 * mu * lam1s)
        g16 = 16.0 / self.gamma
        r1 = qw - lam1c + t1cw * (1.0 + 0.5 * mu2) + g16 * pw - 4.0 / 3.0 * mu * beta0
        r2 = (2.0 * lam_up * mu + 8.0 / 3.0 * mu * theta_0 + 2.0 * mu * tw + pw
              + t1sw * (1.0 + 1.5 * mu2) - g16 * qw) - lam1s
        mu2f = mu2 if mu2 < 1.0 else 1.0  # the first-harmonic flap solution is not valid beyond mu ~ 1
        return beta0, r1, r2, 1.0 + 0.5 * mu2f, 0.5 * mu2f - 1.0

    def _flapping(self, theta_0: float, t1sw: float, t1cw: float, pw: float, qw: float, lam: float, mu: float,
                  mu2: float, muz: float, cx: float, sx: float, lam1c: float,
                  lam1s: float) -> tuple[float, float, float, float, float]:
        """Quasi-steady flapping [rad]: coning beta_0 and the disc tilts beta_1c, beta_1s in shaft axes (each
        held within the flap stops, 0.35 rad), solving :meth:`_flap_forcing`'s balance.  Also returns the
        aerodynamic flap moment's first harmonics (cos psi_w, sin psi_w) per blade, in units of
        I_beta Omega^2 gamma / 8: the balance's aerodynamic part, without the hub spring and the gyroscopic terms
        (Pitt and Peters' loads, see :mod:`~slung_mj.model.aero.rotor_states`)."""
        beta0, r1, r2, c12, c21 = self._flap_forcing(theta_0, t1sw, t1cw, pw, qw, lam, mu, mu2, muz, lam1c, lam1s)
        s_b = self.s_beta
        g16 = 16.0 / self.gamma
        det = s_b * s_b - c12 * c21
        b1cw = (s_b * r1 - c12 * r2) / det
        b1sw = (s_b * r2 - c21 * r1) / det
        # the aerodynamic parts of the cos and sin rows: r less the gyroscopic term, less the flapping's own
        # aerodynamic damping and coupling (= s_beta b1 less the gyroscopic term, in the quasi-steady balance)
        a_c = r1 - g16 * pw - c12 * b1sw
        a_s = r2 + g16 * qw - c21 * b1cw
        # back to shaft axes
        b1c = b1cw * cx + b1sw * sx
        b1s = -b1cw * sx + b1sw * cx
        # the blades reach their flap stops near 0.35 rad: beyond that the quasi-steady solution is meaningless
        b1c = max(-0.35, min(0.35, b1c))
        b1s = max(-0.35, min(0.35, b1s))
        return beta0, b1c, b1s, a_c, a_s

    def _compressibility_power(self, mu: float) -> float:
        """The compressibility share of the profile power [W] at advance ratio ``mu``: Delta C_P interpolated
        linearly on the table's grid (computing the grid points on first use), NaN for a NaN ``mu``."""
        x = min(mu, _MU_MAX) / _MU_STEP
        if x == x:
            i = min(int(x), len(self._dcp) - 2)
            t = x - i
            a, b = self._dcp[i], self._dcp[i + 1]
            return self.power_scale * (a + t * (b - a))
        # a NaN advance ratio (a diverged state): no grid point, a NaN power as every other output
        return math.nan

    def compute(self, u: float, v: float, w: float, p: float, q: float,
                theta_0: float, theta_1s: float, theta_1c: float, height: float = math.inf):
        """Rotor loads for the hub moving at (u, v, w) [m/s] relative to the air, rates (p, q) [rad/s].

        All inputs are in shaft axes (FRD tilted by the shaft tilt); controls in rad; ``height``: the hub's
        above the ground [m] (ground effect; infinite: none).
        Returns ``(Fx, Fy, Fz, Mx, My, Mz)`` on the airframe at the hub, shaft axes [N, N m].
        """
        m = self.mirror
        v *= m
        p *= m
        tip = self.tip
        mux, muy, muz = u / tip, v / tip, w / tip
        mu2 = mux * mux + muy * muy
        mu = math.sqrt(mu2)
        if mu > 1e-9:
            cx, sx = mux / mu, muy / mu
        else:
            cx, sx = 1.0, 0.0
        pw, qw, t1sw, t1cw = self._hub_wind(p, q, theta_1s, theta_1c, cx, sx)
        if self.n_states:
            lam, ct, beta0, b1c, b1s = self._dynamic(theta_0, t1sw, t1cw, pw, qw, mu, mu2, muz, cx, sx, height)
        else:
            lam, ct = self._inflow(theta_0, t1sw, pw, mu, mu2, muz, height)
            beta0, b1c, b1s, _, _ = self._flapping(theta_0, t1sw, t1cw, pw, qw, lam, mu, mu2, muz, cx, sx,
                                                   self._skew_gradient(lam, mu, muz), 0.0)
        thrust = ct * self.force_scale
        # thrust normal to the tip-path plane
        nx, ny = b1c, -b1s
        inv = 1.0 / math.sqrt(1.0 + nx * nx + ny * ny)
        delta = self.delta0 + self.delta2 * ct * ct
        h = self.force_scale * self.sigma * delta * mu / 4.0
        fx = thrust * nx * inv - h * cx
        fy = thrust * ny * inv - h * sx
        fz = -thrust * inv
        mx = -self.hub_stiffness * b1s
        my = -self.hub_stiffness * b1c
        # power from energy: induced + profile + work rate of the rotor force on the aircraft
        vi = lam * tip
        p_ind = self.kappa * thrust * vi
        # profile power dissipated: torque sigma delta (1 + mu^2)/8 plus the H-force's mu sigma delta mu / 4; the
        # H-force's work is also in F . V (with the opposite sign), so the shaft power is the blade-element
        # profile torque sigma delta (1 + mu^2) / 8 plus the induced power and the thrust's work
        p_pro = self.power_scale * self.sigma * delta * (1.0 + self.k_profile * mu2) / 8.0
        p_mach = 0.0
        if self._dcp is not None:
            p_mach = self._compressibility_power(mu)
            p_pro += p_mach
        self.compressibility_power = p_mach
        power = p_ind + p_pro + fx * u + fy * v + fz * w
        torque = power / self.omega
        # store diagnostics (physical frame)
        self.thrust = thrust
        self.ct = ct
        self.inflow = lam
        self.induced_velocity = vi
        self.beta_0 = beta0
        self.beta_1c = b1c
        self.beta_1s = b1s
        self.power = power
        self.induced_power = p_ind
        self.profile_power = p_pro
        self.torque = torque
        self.advance_ratio = mu
        return fx, m * fy, fz, m * mx, my, m * torque


class TailRotorModel:
    """Tail rotor: blade-element thrust with uniform momentum inflow, quasi-steady coning with pitch-flap
    coupling, and the fin's blockage of its wake.

    Coning (``flap_inertia`` > 0: hinged blades, flap frequency 1/rev) from the same harmonic balance as the
    main rotor's, ``beta_0 = gamma_T/8 [theta (1 + mu^2) + theta_tw (4/5 + 2 mu^2/3) + 4/3 (mu_z - lambda)]``,
    and the delta_3 hinge makes the blade pitch ``theta = theta_0T - tan(delta_3) beta_0``: solved together, the
    thrust stays linear in the inflow, so the momentum iteration is the main rotor's.  The net thrust on the
    airframe is the rotor's times ``fin_blockage`` (Padfield's fin blockage factor).
    Thrust acts along +y body for positive theta_0T.  Inputs are the hub's velocity relative to the air in
    body FRD.
    """

    #: the inflow iteration's first warm start
    INITIAL_INFLOW = 0.02

    def __init__(self, rotor: TailRotor, air_density: float):
        self.p = rotor
        self.rho = air_density
        self.tip = rotor.omega * rotor.radius
        self.omega = rotor.omega
        self.area = math.pi * rotor.radius**2
        self.sigma = rotor.solidity
        self.k_ct = 0.5 * rotor.lift_slope * self.sigma
        self.twist = rotor.twist
        self.kappa = rotor.induced_power_factor
        self.delta0 = rotor.delta0
        self.delta2 = rotor.delta2
        self.torque_sign = rotor.torque_sign
        self.blockage = rotor.fin_blockage
        # g = gamma_T / 8 (0 without coning) and k3 = tan(delta_3)
        self.g = 0.0
        if rotor.flap_inertia > 0.0:
            self.g = air_density * rotor.lift_slope * rotor.chord * rotor.radius**4 / rotor.flap_inertia / 8.0
        self.k3 = math.tan(rotor.delta3)
        self.force_scale = air_density * self.area * self.tip**2
        self.power_scale = self.force_scale * self.tip
        self.lam = self.INITIAL_INFLOW
        self.thrust = 0.0
        self.rotor_thrust = 0.0
        self.ct = 0.0
        self.inflow = 0.0
        self.beta_0 = 0.0
        self.power = 0.0
        self.torque = 0.0

    def compute(self, u: float, v: float, w: float, theta_0t: float):
        """Return ``(thrust_y, torque_y)`` [N, N m] for the hub moving at (u, v, w) [m/s, FRD] relative to the air."""
        tip = self.tip
        mu2 = (u * u + w * w) / (tip * tip)
        mu = math.sqrt(mu2)
        muz = -v / tip  # motion along the thrust axis is "climb" for this rotor
        k = self.k_ct
        tw = self.twist
        a1 = 1.0 / 3.0 + 0.5 * mu2
        # effective pitch theta_e = (theta_0T - k3 g (tw c_tw + 4/3 mu_z) + k3 g 4/3 lambda) / D
        kg = self.k3 * self.g
        d = 1.0 + kg * (1.0 + mu2)
        th_c = (theta_0t - kg * (tw * (0.8 + 2.0 / 3.0 * mu2) + 4.0 / 3.0 * muz)) / d
        th_l = kg * 4.0 / 3.0 / d
        ct0 = k * (th_c * a1 + 0.25 * (1.0 + mu2) * tw + 0.5 * muz)
        kl = k * (0.5 - th_l * a1)
        lam = _glauert(ct0, kl, mu, muz, self.lam, restart=0.02)
        self.lam = lam
        ct = ct0 - kl * lam
        theta_e = th_c + th_l * lam
        self.beta_0 = self.g * (theta_e * (1.0 + mu2) + tw * (0.8 + 2.0 / 3.0 * mu2) + 4.0 / 3.0 * (muz - lam))
        thrust = ct * self.force_scale
        delta = self.delta0 + self.delta2 * ct * ct
        p_ind = self.kappa * abs(thrust * lam * tip)
        p_pro = self.power_scale * self.sigma * delta * (1.0 + mu2) / 8.0
        power = p_ind + p_pro + thrust * v
        self.rotor_thrust = thrust
        self.thrust = thrust * self.blockage
        self.ct = ct
        self.inflow = lam
        self.power = power
        self.torque = power / self.omega
        return self.thrust, self.torque_sign * self.torque
