"""Fuselage and empennage aerodynamics (body FRD, SI).

Compiled twin: ``slung_mj/model/_hotpath.c`` repeats AirframeAero.compute, fuselage_coefficients and interp
expression by expression, in Python's order of evaluation (its airframe, blend_weight and interp). A change
here is made there too, in the same order, or ``tests/model/test_hotpath.py`` fails; a parameter it reads is a field
of ``_hotpath_fields.h``. A change that moves the numbers on purpose: re-record the golden runs with
``python tests/golden/golden.py --write`` and say so in the commit.

Fuselage, two forms (``Fuselage.model``):

* ``tables``: the large-angle coefficient tables that the HEROES toolbox uses for all three Padfield
  aircraft ("Padfield's coefficients g(alpha)"), from shared/reference/airframes.toml
  [fuselage_large_angle_tables]::

      X = q S_p g_X(alpha) cos(beta),  Z = q S_p g_Z(alpha) cos(beta),  M = q S_p l_f g_m(alpha) cos(beta)
      Y = q S_s C_Y(beta),  N = q S_s l_f C_n(beta),  L = 0,   q = rho V^2 / 2

* ``polynomial``: Padfield's Helisim fuselage (Padfield 2007, ch. 3.2.3 and the configuration data),
  loads given as cubics in alpha_f or beta_f at the reference dynamic pressure q_ref and scaled by
  ``q / q_ref``; valid at small angles, so beyond ``polynomial_limit`` they are blended (smoothstep over
  ``blend_width``) into the tables above, which then hold at all larger angles.

with alpha = atan2(w, u), beta = asin(v / V) of the airspeed at the aerodynamic reference point, and
moments about the CG (the tabulated moment plus the moment of the force at the reference point).
``drag_area`` adds a drag ``q f`` along the local airflow for the parts the fuselage data leave out (hub,
mast, skids).  No rotor downwash on the fuselage (weak: it matters for the hover heave damping and the
download: see the Validation page of the documentation).

Surfaces (tailplane halves, fin): lift ``q S a (alpha + incidence)``, |C_L|
capped at cl_max, normal to the local airflow in the surface's plane of
symmetry; the local airflow includes the body rates (``V + omega x r``).
"""
from __future__ import annotations

import bisect
import math

from ...config import Airframe

# HEROES generalFus tables (shared/reference/airframes.toml), angles in deg
_CX = ((-180.0, -160.0, -90.0, -30.0, 0.0, 20.0, 90.0, 160.0, 180.0),
       (0.1, 0.08, 0.0, -0.07, -0.08, -0.07, 0.0, 0.08, 0.1))
_CZ = ((-180.0, -160.0, -120.0, -60.0, -20.0, 0.0, 20.0, 60.0, 120.0, 160.0, 180.0),
       (0.0, 0.15, 1.3, 1.3, 0.15, 0.0, -0.15, -1.3, -1.3, -0.15, 0.0))
_CM = ((-205.0, -160.0, -130.0, -60.0, -25.0, 25.0, 60.0, 130.0, 155.0, 200.0),
       (0.02, -0.03, 0.1, 0.1, -0.04, 0.02, -0.1, -0.1, 0.02, -0.03))
_CY = ((-180.0, -150.0, -20.0, 0.0, 20.0, 150.0, 180.0), (0.0, 0.5235, 0.5235, -0.001213, -0.5235, -0.5235, 0.0))
_CN = ((-180.0, -120.0, -70.0, -25.0, 0.0, 25.0, 70.0, 120.0, 180.0),
       (0.0, -0.1, -0.1, 0.005, 0.0, -0.005, 0.1, 0.1, 0.0))
_RAD2DEG = 180.0 / math.pi


def interp(table, x: float) -> float:
    """Piecewise-linear lookup in ``(xs, ys)``, clamped at the ends (scalar, no numpy: hot path)."""
    xs, ys = table
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    if x != x:  # NaN (a sideslip from an infinite airspeed): bisect_right would give len(xs), past the table
        return x
    i = bisect.bisect_right(xs, x)
    x0, x1 = xs[i - 1], xs[i]
    return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - x0) / (x1 - x0)


def _radians(table):
    xs, ys = table
    return tuple(x / _RAD2DEG for x in xs), ys


# the same tables against angles in radians, for the hot path
_CX_R, _CZ_R, _CM_R, _CY_R, _CN_R = (_radians(t) for t in (_CX, _CZ, _CM, _CY, _CN))


class AirframeAero:
    """Fuselage + surfaces; :meth:`compute` returns the force and moment about the CG, body FRD."""

    def __init__(self, airframe: Airframe, air_density: float):
        self.rho = air_density
        f = airframe.fuselage
        self.sp, self.ss, self.lf = f.plan_area, f.side_area, f.reference_length
        self.fpos = f.position
        # force (moment) per unit dynamic pressure [m^2] ([m^3]): the tables' reference areas, and the
        # polynomials divided by their reference dynamic pressure
        self._table_scale = (self.sp, self.sp, self.sp * self.lf, self.ss, self.ss * self.lf)
        self.polynomial = f.model == "polynomial"
        q_ref = 0.5 * f.reference_density * f.reference_speed**2
        self._poly = tuple(tuple(c / q_ref for c in cs) for cs in (f.X_alpha, f.Z_alpha, f.M_alpha, f.Y_beta, f.N_beta))
        self._blend = (f.polynomial_limit, f.polynomial_limit + f.blend_width)
        self._half_rho = 0.5 * air_density
        self._drag_area = f.drag_area
        # per surface: position, 1/2 rho S, lift slope, incidence, cl_max, lift normal (0, ny, nz)
        self.surfaces = []
        for s in airframe.surfaces:
            cg, sg = math.cos(s.roll_angle), math.sin(s.roll_angle)
            sy = 0.0 if airframe.centreline_tailplane and abs(s.roll_angle) <= 0.7 else s.position[1]
            self.surfaces.append((s.position[0], sy, s.position[2], 0.5 * air_density * s.area,
                                  s.lift_slope, s.incidence, s.cl_max, sg, -cg))

    def _weight(self, angle: float) -> float:
        """Share of the large-angle tables at ``angle`` [rad]: 0 inside the polynomials' range, 1 beyond the
        blend, smoothstep between (continuous value and slope)."""
        if not self.polynomial:
            return 1.0
        a = abs(angle)
        lo, hi = self._blend
        if a <= lo:
            return 0.0
        if a >= hi:
            return 1.0
        t = (a - lo) / (hi - lo)
        return t * t * (3.0 - 2.0 * t)

    def fuselage_coefficients(self, alpha: float, beta: float) -> tuple[float, float, float, float, float]:
        """(X, Z, M, Y, N) per unit dynamic pressure [m^2, m^2, m^3, m^2, m^3] at incidence ``alpha`` and
        sideslip ``beta`` [rad], before the cos(beta) factor of the longitudinal loads."""
        sx, sz, sm, sy, sn = self._table_scale
        wa = self._weight(alpha)
        wb = self._weight(beta)
        out = []
        for k, (x, w, scale, table) in enumerate(((alpha, wa, sx, _CX_R), (alpha, wa, sz, _CZ_R),
                                                 (alpha, wa, sm, _CM_R), (beta, wb, sy, _CY_R),
                                                 (beta, wb, sn, _CN_R))):
            value = 0.0
            if w > 0.0:
                value = w * scale * interp(table, x)
            if w < 1.0:
                c0, c1, c2, c3 = self._poly[k]
                value += (1.0 - w) * (c0 + x * (c1 + x * (c2 + x * c3)))
            out.append(value)
        return tuple(out)

    def compute(self, u: float, v: float, w: float, p: float, q: float, r: float, local_air=None):
        """Airspeed (u, v, w) of the CG [m/s] and rates (p, q, r) [rad/s], body FRD -> (X, Y, Z, L, M, N)
        about the CG.  ``local_air``: optional air velocity at the fuselage point, then at each surface,
        relative to the air at the CG, body FRD [m/s]."""
        X = Y = Z = L = M = N = 0.0
        # fuselage
        x0, y0, z0 = self.fpos
        uf = u + q * z0 - r * y0
        vf = v + r * x0 - p * z0
        wf = w + p * y0 - q * x0
        if local_air is not None:
            da = local_air[0]
            uf, vf, wf = uf - da[0], vf - da[1], wf - da[2]
        v2 = uf * uf + vf * vf + wf * wf
        if v2 > 1e-6:
            alpha = math.atan2(wf, uf)
            speed = math.sqrt(v2)
            sb = vf / speed
            sb = 1.0 if sb > 1.0 else (-1.0 if sb < -1.0 else sb)
            beta = math.asin(sb)
            cb = math.sqrt(1.0 - sb * sb)
            qd = self._half_rho * v2
            cx, cz, cm, cy, cn = self.fuselage_coefficients(alpha, beta)
            fx = qd * cb * cx
            fz = qd * cb * cz
            fm = qd * cb * cm
            fy = qd * cy
            fn = qd * cn
            if self._drag_area:
                k = -self._half_rho * self._drag_area * speed
                fx += k * uf
                fy += k * vf
                fz += k * wf
            X, Y, Z = fx, fy, fz
            # moments about the CG: tabulated moments plus the force offset of the reference point
            L = y0 * fz - z0 * fy
            M = fm + z0 * fx - x0 * fz
            N = fn + x0 * fy - y0 * fx
        # surfaces
        for k, (sx, sy, sz, half_rho_s, a, inc, clmax, ny, nz) in enumerate(self.surfaces):
            us = u + q * sz - r * sy
            vs = v + r * sx - p * sz
            ws = w + p * sy - q * sx
            if local_air is not None:
                da = local_air[1 + k]
                us, vs, ws = us - da[0], vs - da[1], ws - da[2]
            vn = -(vs * ny + ws * nz)  # velocity along the surface's "down" (-n)
            v2 = us * us + vn * vn
            if v2 < 1e-6:
                continue
            cl = a * (math.atan2(vn, us) + inc)
            if cl > clmax:
                cl = clmax
            elif cl < -clmax:
                cl = -clmax
            # lift normal to the local flow in the plane (x, n): direction (vn x_hat + us n_hat) / |V|
            k = half_rho_s * cl * math.sqrt(v2)
            fx = k * vn
            fn_ = k * us
            fy = fn_ * ny
            fz = fn_ * nz
            X += fx
            Y += fy
            Z += fz
            L += sy * fz - sz * fy
            M += sz * fx - sx * fz
            N += sx * fy - sy * fx
        return X, Y, Z, L, M, N
