"""The rotors' inflow: Glauert's momentum inflow solved by Newton iteration, Leishman's vortex-ring blend, and
Pitt and Peters' constants (the dynamic inflow itself is in :mod:`slung_mj.model.aero.rotor_states`).

Compiled twin: ``slung_mj/model/_hotpath.c`` repeats _newton_inflow, _glauert and _vortex_ring_blend expression
by expression (newton_inflow, glauert, vortex_ring_blend and inflow_qs's vortex-ring loop); see
:mod:`slung_mj.model.aero.rotor`.
"""
from __future__ import annotations

import math

#: Pitt and Peters' static inflow gradient relative to Coleman's tan(chi/2)
PITT_PETERS_KX = 15.0 * math.pi / 32.0
#: Pitt and Peters' apparent-mass matrix: the uniform state's 8/(3 pi) and the first harmonics' 16/(45 pi)
#: (Peters and HaQuang 1988)
PITT_PETERS_M = (8.0 / (3.0 * math.pi), 16.0 / (45.0 * math.pi))

# Leishman (2006), Principles of Helicopter Aerodynamics, 2nd ed., eq. 2.124:
# empirical induced velocity in axial descent, v_i/v_h = k0 + k1 x + ... for -2 <= x = V_c/v_h <= 0
_VRS_K = (1.0, -1.125, -1.372, -1.718, -0.655)


def _glauert(ct_of_lam, k_lam: float, mu: float, mu_z: float, lam0: float, restart: float) -> float:
    """Solve lambda_0 = C_T(lambda_0) / (2 sqrt(mu^2 + (lambda_0 - mu_z)^2)) by Newton iteration.

    ``ct_of_lam`` is C_T at lambda_0 = 0 and ``k_lam`` = -dC_T/dlambda_0, so
    ``C_T = ct_of_lam - k_lam lambda_0`` (C_T is linear in lambda_0).  Starts from the warm start
    ``lam0``; an answer outside (-1, 1), which no physical inflow ratio reaches, is solved again from
    ``restart`` and clamped to [-1, 1].
    """
    lam = _newton_inflow(ct_of_lam, k_lam, mu, mu_z, lam0)
    if not (-1.0 < lam < 1.0):
        lam = max(-1.0, min(1.0, _newton_inflow(ct_of_lam, k_lam, mu, mu_z, restart)))
    return lam


def _newton_inflow(ct_of_lam, k_lam: float, mu: float, mu_z: float, lam0: float) -> float:
    lam = lam0
    for _ in range(30):
        d = lam - mu_z
        root = math.sqrt(mu * mu + d * d) + 1e-12
        ct = ct_of_lam - k_lam * lam
        g = 2.0 * lam * root - ct
        dg = 2.0 * root + 2.0 * lam * d / root + k_lam
        if dg <= 1e-9:  # Newton would step the wrong way: fall back to the hover-like start
            dg = 2.0 * root + k_lam
        step = g / dg
        # limit the step so the iteration cannot jump between momentum branches
        if step > 0.05:
            step = 0.05
        elif step < -0.05:
            step = -0.05
        lam -= step
        if abs(step) < 1e-11:
            break
    return lam


def _vortex_ring_blend(ct: float, mu: float, muz: float) -> tuple[float, float, float]:
    """The vortex-ring state's blend: (the empirical curve's weight, its v_i / v_h, lambda_h) for C_T ``ct`` at
    advance ratio ``mu`` and descent ``muz``: the weight rises smoothly from 0 at a descent rate of 0.25 v_h to 1
    at 0.75 v_h and falls with mu / lambda_h (it is an axial-flow curve)."""
    lam_h = math.sqrt(max(0.5 * ct, 1e-10))
    x = max(-2.0, min(0.0, -muz / lam_h))
    ramp = min(1.0, max(0.0, (-x - 0.25) / 0.5))
    wgt = ramp * ramp * (3.0 - 2.0 * ramp) * max(0.0, 1.0 - (mu / lam_h) ** 2)
    ratio = _VRS_K[0] + x * (_VRS_K[1] + x * (_VRS_K[2] + x * (_VRS_K[3] + x * _VRS_K[4])))
    return wgt, ratio, lam_h


def _vortex_ring_inflow(ct0: float, kl: float, lam: float, ct: float, mu: float, muz: float) -> tuple[float, float]:
    """Induced inflow ratio lambda_0 [-] and C_T [-] in the vortex-ring state, blending Leishman's empirical
    axial-descent curve (``_VRS_K``) into the momentum solution ``lam`` (with its ``ct``).

    A relaxed fixed point on (lambda_0, C_T = ct0 - kl lambda_0), 12 steps, kept inside [0, 3 lambda_h]
    (lambda_h the hover inflow of the current C_T) so that it cannot run away; the blend of
    :func:`_vortex_ring_blend`."""
    lam_b = lam
    for _ in range(12):
        wgt, ratio, lam_h = _vortex_ring_blend(ct, mu, muz)
        target = wgt * ratio * lam_h + (1.0 - wgt) * lam
        lam_b = min(3.0 * lam_h, max(0.0, 0.5 * (lam_b + target)))
        ct = ct0 - kl * lam_b
    return lam_b, ct
