"""Fuselage and empennage aerodynamics (body FRD, SI).

Fuselage: the large-angle coefficient tables that the HEROES toolbox uses for
all three Padfield aircraft ("Padfield's coefficients g(alpha)"), from
shared/reference/airframes.toml [fuselage_large_angle_tables]::

    X = q S_p g_X(alpha) cos(beta),  Z = q S_p g_Z(alpha) cos(beta),  M = q S_p l_f g_m(alpha) cos(beta)
    Y = q S_s C_Y(beta),  N = q S_s l_f C_n(beta),  L = 0,   q = rho V^2 / 2

with alpha = atan2(w, u), beta = asin(v / V) of the airspeed at the
aerodynamic reference point.  No rotor downwash on the fuselage (weak: it
matters for the hover heave damping and the download, see README).

Surfaces (tailplane halves, fin): lift ``q S a (alpha + incidence)``, |C_L|
capped at cl_max, normal to the local airflow in the surface's plane of
symmetry; the local airflow includes the body rates (``V + omega x r``).
"""
from __future__ import annotations

import bisect
import math

from ..config import Airframe

# HEROES generalFus tables (shared/reference/airframes.toml), angles in deg
_CX = ((-180.0, -160.0, -90.0, -30.0, 0.0, 20.0, 90.0, 160.0, 180.0), (0.1, 0.08, 0.0, -0.07, -0.08, -0.07, 0.0, 0.08, 0.1))
_CZ = ((-180.0, -160.0, -120.0, -60.0, -20.0, 0.0, 20.0, 60.0, 120.0, 160.0, 180.0),
       (0.0, 0.15, 1.3, 1.3, 0.15, 0.0, -0.15, -1.3, -1.3, -0.15, 0.0))
_CM = ((-205.0, -160.0, -130.0, -60.0, -25.0, 25.0, 60.0, 130.0, 155.0, 200.0),
       (0.02, -0.03, 0.1, 0.1, -0.04, 0.02, -0.1, -0.1, 0.02, -0.03))
_CY = ((-180.0, -150.0, -20.0, 0.0, 20.0, 150.0, 180.0), (0.0, 0.5235, 0.5235, -0.001213, -0.5235, -0.5235, 0.0))
_CN = ((-180.0, -120.0, -70.0, -25.0, 0.0, 25.0, 70.0, 120.0, 180.0), (0.0, -0.1, -0.1, 0.005, 0.0, -0.005, 0.1, 0.1, 0.0))
_RAD2DEG = 180.0 / math.pi


def interp(table, x: float) -> float:
    """Piecewise-linear lookup in ``(xs, ys)``, clamped at the ends (scalar, no numpy: hot path)."""
    xs, ys = table
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    i = bisect.bisect_right(xs, x)
    x0, x1 = xs[i - 1], xs[i]
    return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - x0) / (x1 - x0)


class AirframeAero:
    """Fuselage + surfaces; :meth:`compute` returns the force and moment about the CG, body FRD."""

    def __init__(self, airframe: Airframe, air_density: float):
        self.rho = air_density
        f = airframe.fuselage
        self.sp, self.ss, self.lf = f.plan_area, f.side_area, f.reference_length
        self.fpos = f.position
        self.surfaces = []
        for s in airframe.surfaces:
            cg, sg = math.cos(s.roll_angle), math.sin(s.roll_angle)
            # surface axes in body FRD: x along body x; "up" (lift) normal n = R_x(roll) (0,0,-1); "down" z_s = -n
            self.surfaces.append((s.position, s.area, s.lift_slope, s.incidence, s.cl_max, (0.0, sg, -cg)))

    def compute(self, u: float, v: float, w: float, p: float, q: float, r: float):
        """Airspeed (u, v, w) of the CG [m/s] and rates (p, q, r) [rad/s], body FRD -> (X, Y, Z, L, M, N) about the CG."""
        rho = self.rho
        X = Y = Z = L = M = N = 0.0
        # fuselage
        x0, y0, z0 = self.fpos
        uf = u + q * z0 - r * y0
        vf = v + r * x0 - p * z0
        wf = w + p * y0 - q * x0
        v2 = uf * uf + vf * vf + wf * wf
        if v2 > 1e-6:
            vt = math.sqrt(v2)
            qd = 0.5 * rho * v2
            alpha = math.atan2(wf, uf) * _RAD2DEG
            beta = math.asin(max(-1.0, min(1.0, vf / vt))) * _RAD2DEG
            cb = math.cos(beta / _RAD2DEG)
            fx = qd * self.sp * interp(_CX, alpha) * cb
            fz = qd * self.sp * interp(_CZ, alpha) * cb
            fm = qd * self.sp * self.lf * interp(_CM, alpha) * cb
            fy = qd * self.ss * interp(_CY, beta)
            fn = qd * self.ss * self.lf * interp(_CN, beta)
            X += fx
            Y += fy
            Z += fz
            # moments about the CG: tabulated moments plus the force offset of the reference point
            L += y0 * fz - z0 * fy
            M += fm + z0 * fx - x0 * fz
            N += fn + x0 * fy - y0 * fx
        # surfaces
        for (sx, sy, sz), area, a, inc, clmax, (nx, ny, nz) in self.surfaces:
            us = u + q * sz - r * sy
            vs = v + r * sx - p * sz
            ws = w + p * sy - q * sx
            # the flow angle in the surface plane: component along "down" of the surface (-n) vs forward
            vn = -(us * 0.0 + vs * ny + ws * nz)  # velocity along -n (the surface's "down")
            v2 = us * us + vn * vn
            if v2 < 1e-6:
                continue
            vp = math.sqrt(v2)
            cl = a * (math.atan2(vn, us) + inc)
            if cl > clmax:
                cl = clmax
            elif cl < -clmax:
                cl = -clmax
            lift = 0.5 * rho * v2 * area * cl
            # lift normal to the local flow in the plane (x, n): direction (vn * x_hat + us * n_hat) / vp
            cx_, cn_ = vn / vp, us / vp
            fx = lift * cx_
            fy = lift * cn_ * ny
            fz = lift * cn_ * nz
            X += fx
            Y += fy
            Z += fz
            L += sy * fz - sz * fy
            M += sz * fx - sx * fz
            N += sx * fy - sy * fx
        return X, Y, Z, L, M, N
