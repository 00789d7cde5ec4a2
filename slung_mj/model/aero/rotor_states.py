"""The main rotor's states, for :class:`~slung_mj.model.aero.rotor.MainRotorModel`: Pitt and Peters' dynamic
inflow (``dynamic_inflow``) and the first-harmonic tip-path-plane dynamics (``flap_dynamics``).

Each is a set of states the model does not solve to equilibrium at every call but takes as given
(:attr:`RotorStates.dynamic_state`, from ``MjData.act``) and returns the rates of
(:attr:`RotorStates.dynamic_rate`, the state actuators' ``ctrl``), so that MuJoCo integrates them with the rest of
the state (``names.rotor_actuators``).  :attr:`RotorStates.hold_steady` solves their equilibrium instead (a trim).

* **Dynamic inflow** (Pitt and Peters, "Theoretical prediction of dynamic-inflow derivatives", Vertica 5, 1981;
  in Peters and HaQuang's form, "Dynamic inflow for practical applications", J. AHS 33(4), 1988), hub-wind axes,
  time in rotor revolutions psi = Omega t::

      M d/dpsi [lambda_0 lambda_1c lambda_1s] + V L^-1 [lambda_0 lambda_1c lambda_1s] = [C_T C_1c C_1s]

  ``M = diag(8/(3 pi), 16/(45 pi), 16/(45 pi))`` (an impermeable disc's apparent mass), ``V = diag(V_T, V_m,
  V_m)`` with ``V_T = sqrt(mu^2 + lambda^2)`` and the mass-flow parameter ``V_m = (mu^2 + lambda (lambda +
  lambda_0)) / V_T`` (lambda = lambda_0 - mu_z the flow through the disc), and, with ``X = tan(chi/2)`` of the
  wake skew chi::

      L = [[1/2, -15 pi X/64, 0], [15 pi X/64, 2 (1 - X^2), 0], [0, 0, 2 (1 + X^2)]]

  (rows lambda_0, lambda_1c, lambda_1s).  C_1c, C_1s are the first harmonics (cos psi_w, sin psi_w) of the rotor's
  aerodynamic hub moment, ``(a_0 s / 16)`` times the normalised aerodynamic flap moments of the flap balance:
  positive where they put lift, and so downwash, at psi_w = 0 and 90 deg.  Steady, L reproduces Glauert's
  lambda_0 = C_T / (2 V_T) and the gradient lambda_1c = (15 pi/32) X lambda_0 with no hub moment.  The states
  are the rotor's own inflow: in ground effect the disc sees k_G lambda_0 (k_G of the state lambda_0); in the
  vortex-ring region of the quasi-steady model the uniform row is blended with ``2 lambda_h (lambda_emp -
  lambda_0)`` towards Leishman's empirical curve (the same weight).
* **Flapping** (first-order tip-path-plane dynamics, as Chen, "A simplified rotor system mathematical model for
  piloted flight dynamics simulation", NASA TM 78575, 1979): the first harmonics of the rigid-blade flap
  equation with their time derivatives kept to first order (the second derivatives, the fast nutation, left
  out).  With the quasi-steady balance ``K b = r`` of the model's harmonic balance (b = (beta_1cw, beta_1sw),
  ``K = [[s_beta, c12], [c21, s_beta]]``), the blade's flap inertia adds ``2 dbeta_1s/dpsi`` to the cos row and
  ``-2 dbeta_1c/dpsi`` to the sin row, and the aerodynamic flap damping ``(gamma/8) dbeta_1/dpsi`` to each::

      [[1, 16/gamma], [-16/gamma, 1]] db/dpsi = r - K b

  (each row in units of gamma/8): at rest it is the quasi-steady solution; in hover the disc's time constant is
  about ``16 / (gamma Omega)``.  Coning stays quasi-steady.  The disc's tilt is the state (held within the flap
  stops for the loads); the aerodynamic hub moment for the inflow includes the flap damping's part.

Compiled twin: ``slung_mj/model/_hotpath.c`` repeats :meth:`RotorStates._dynamic_rates` (its dynamic_rates) and
:meth:`RotorStates._flap_motion` (flap_motion) expression by expression; :meth:`RotorStates._steady_state` stays in
Python (a trim's, handed back by the compiled callback).
"""
from __future__ import annotations

import math

import numpy as np

from .inflow import PITT_PETERS_KX, PITT_PETERS_M, _glauert, _vortex_ring_blend


class RotorStates:
    """The state-carrying parts of the main rotor (a mixin of ``MainRotorModel``, whose attributes it reads).

    Attributes (set by ``MainRotorModel``):
        dynamic_state: the states (see the module docstring): [lambda_0, lambda_1c, lambda_1s] [-] of a dynamic
            inflow, then [beta_1c, beta_1s] [rad] of the flapping, shaft axes of the rotor's own sense.
        dynamic_rate: their time derivatives at the last call [1/s, rad/s].
        hold_steady: solve the states' equilibrium at each call (and keep it) instead of taking them as given.
    """

    def _dynamic(self, theta_0: float, t1sw: float, t1cw: float, pw: float, qw: float, mu: float, mu2: float,
                 muz: float, cx: float, sx: float, height: float) -> tuple[float, float, float, float, float]:
        """(lambda_0 at the disc, C_T, beta_0, beta_1c, beta_1s) from :attr:`dynamic_state` (or from its
        equilibrium, :attr:`hold_steady`, which it then keeps), setting :attr:`dynamic_rate`."""
        args = (theta_0, t1sw, t1cw, pw, qw, mu, mu2, muz, cx, sx, height)
        if self.hold_steady:
            self.dynamic_state = self._steady_state(args)
        x = self.dynamic_state
        out = self._dynamic_rates(x, args)
        self.dynamic_rate = out[0]
        if self.dynamic_inflow:
            self.inflow_1c, self.inflow_1s = x[1], x[2]
        self.lam = out[1]
        return out[1:6]

    def _dynamic_rates(self, x, args: tuple) -> tuple:
        """The states' rates for the states ``x`` and the inputs ``args`` (see :meth:`_dynamic`): ((their time
        derivatives, shaft axes [1/s, rad/s]), lambda_0 at the disc, C_T, beta_0, beta_1c, beta_1s).  Sets the
        vortex-ring flag and k_G."""
        theta_0, t1sw, t1cw, pw, qw, mu, mu2, muz, cx, sx, height = args
        if self.dynamic_inflow:
            l0, l1c, l1s = x[0], x[1], x[2]
            # the harmonics to hub-wind axes (psi_w = psi + chi, as the cyclic in _hub_wind)
            l1cw = l1c * cx - l1s * sx
            l1sw = l1c * sx + l1s * cx
            kg = self._ground_factor(l0, mu2, height)
            if kg is None:
                kg = 1.0
            lam = kg * l0
            ct = self._thrust_without_inflow(theta_0, t1sw, pw, mu, mu2, muz, l1sw) - 0.5 * self.k_ct * lam
        else:
            lam, ct = self._inflow(theta_0, t1sw, pw, mu, mu2, muz, height)
            l1cw, l1sw = self._skew_gradient(lam, mu, muz), 0.0
        if self.flap_dynamics:
            beta0, b1c, b1s, a_c, a_s, rates = self._flap_motion(theta_0, t1sw, t1cw, pw, qw, lam, mu, mu2, muz,
                                                                 cx, sx, l1cw, l1sw, x[-2], x[-1])
        else:
            beta0, b1c, b1s, a_c, a_s = self._flapping(theta_0, t1sw, t1cw, pw, qw, lam, mu, mu2, muz, cx, sx,
                                                       l1cw, l1sw)
            rates = ()
        if self.dynamic_inflow:
            rates = self._inflow_rates(l0, l1cw, l1sw, ct, a_c, a_s, mu, mu2, muz, cx, sx) + rates
            self.ground_factor = kg
        return (rates, lam, ct, beta0, b1c, b1s)

    def _inflow_rates(self, l0: float, l1cw: float, l1sw: float, ct: float, a_c: float, a_s: float, mu: float,
                      mu2: float, muz: float, cx: float, sx: float) -> tuple[float, float, float]:
        """Pitt and Peters' rates of (lambda_0, lambda_1c, lambda_1s) [1/s], shaft axes, for the states (the
        harmonics in hub-wind axes), C_T ``ct`` and the aerodynamic flap moments ``a_c``, ``a_s``; sets the
        vortex-ring flag."""
        lt = l0 - muz
        vt = math.sqrt(mu2 + lt * lt) + 1e-12
        vm = (mu2 + lt * (lt + l0)) / vt
        x = mu / (vt + abs(lt))  # tan(chi/2), chi = atan2(mu, |lambda|)
        a = PITT_PETERS_KX * 0.5 * x  # 15 pi X / 64
        c = 2.0 * (1.0 - x * x)
        det = 0.5 * c + a * a
        km = 0.125 * self.k_ct  # a_0 s / 16
        r0 = ct - vt * (c * l0 + a * l1cw) / det
        rc = km * a_c - vm * (0.5 * l1cw - a * l0) / det
        rs = km * a_s - vm * l1sw / (2.0 * (1.0 + x * x))
        vortex_ring = False
        if ct > 0.0 and muz > 0.0:
            lam_h = math.sqrt(0.5 * ct)
            if muz > 0.25 * lam_h and muz < 2.0 * lam_h and mu < lam_h:
                wgt, ratio, lam_h = _vortex_ring_blend(ct, mu, muz)
                r0 = (1.0 - wgt) * r0 + wgt * 2.0 * lam_h * (ratio * lam_h - l0)
                vortex_ring = True
        w = self.omega
        d0 = w * r0 / PITT_PETERS_M[0]
        dc = w * rc / PITT_PETERS_M[1]
        ds = w * rs / PITT_PETERS_M[1]
        self.vortex_ring = vortex_ring
        return (d0, dc * cx + ds * sx, -dc * sx + ds * cx)

    def _flap_motion(self, theta_0: float, t1sw: float, t1cw: float, pw: float, qw: float, lam: float, mu: float,
                     mu2: float, muz: float, cx: float, sx: float, lam1c: float, lam1s: float, b1c: float,
                     b1s: float) -> tuple:
        """The first-order tip-path-plane dynamics (see the module docstring) at the disc tilt (``b1c``, ``b1s``
        [rad], shaft axes): (beta_0, beta_1c, beta_1s within the flap stops, the aerodynamic flap moments as
        :meth:`_flapping`'s, (dbeta_1c/dt, dbeta_1s/dt) [rad/s] shaft axes)."""
        beta0, r1, r2, c12, c21 = self._flap_forcing(theta_0, t1sw, t1cw, pw, qw, lam, mu, mu2, muz, lam1c, lam1s)
        s_b = self.s_beta
        g16 = 16.0 / self.gamma
        b1cw = b1c * cx - b1s * sx
        b1sw = b1c * sx + b1s * cx
        e1 = r1 - s_b * b1cw - c12 * b1sw
        e2 = r2 - c21 * b1cw - s_b * b1sw
        dd = 1.0 + g16 * g16
        dcw = (e1 - g16 * e2) / dd  # [[1, g16], [-g16, 1]]^-1 (e1, e2), per revolution
        dsw = (g16 * e1 + e2) / dd
        # the aerodynamic parts: as the quasi-steady balance's, with the flap damping of the disc's own motion
        a_c = r1 - g16 * pw - c12 * b1sw - dcw
        a_s = r2 + g16 * qw - c21 * b1cw - dsw
        w = self.omega
        rates = (w * (dcw * cx + dsw * sx), w * (-dcw * sx + dsw * cx))
        return beta0, max(-0.35, min(0.35, b1c)), max(-0.35, min(0.35, b1s)), a_c, a_s, rates

    def _steady_state(self, args: tuple) -> list[float]:
        """The states' equilibrium (:meth:`_dynamic_rates` zero) for the inputs ``args``: Newton's method with a
        forward-difference Jacobian, from the quasi-steady solution (Glauert's lambda_0, Pitt and Peters' static
        gradient without hub moments, the quasi-steady flapping)."""
        theta_0, t1sw, t1cw, pw, qw, mu, mu2, muz, cx, sx, height = args
        start = []
        if self.dynamic_inflow:
            ct0 = self._thrust_without_inflow(theta_0, t1sw, pw, mu, mu2, muz)
            l0 = self.dynamic_state[0]
            lam = _glauert(ct0, 0.5 * self.k_ct, mu, muz, l0 if math.isfinite(l0) else 0.05, restart=0.05)
            l1cw = PITT_PETERS_KX * lam * mu / (math.hypot(mu, lam - muz) + abs(lam - muz) + 1e-12)
            start += [lam, l1cw * cx, -l1cw * sx]
        else:
            lam, _ = self._inflow(theta_0, t1sw, pw, mu, mu2, muz, height)
            l1cw = self._skew_gradient(lam, mu, muz)
        if self.flap_dynamics:
            start += list(self._flapping(theta_0, t1sw, t1cw, pw, qw, lam, mu, mu2, muz, cx, sx, l1cw, 0.0)[1:3])
        x = np.array(start)
        n = len(x)
        for _ in range(30):
            f = np.array(self._dynamic_rates(x, args)[0])
            jac = np.empty((n, n))
            for j in range(n):
                xj = x.copy()
                xj[j] += 1e-7
                jac[:, j] = (np.array(self._dynamic_rates(xj, args)[0]) - f) / 1e-7
            try:
                dx = np.linalg.solve(jac, f)
            except np.linalg.LinAlgError:
                break
            x = x - np.clip(dx, -0.05, 0.05)
            if not np.all(np.isfinite(x)) or float(np.max(np.abs(dx))) < 1e-13:
                break
        return [float(v) for v in x]
