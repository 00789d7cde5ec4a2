"""Hover linearisation against Padfield's Helisim models (``shared/reference/padfield_hover.toml``, copied
into ``slung_mj/data/padfield_hover.toml``): derivatives and modes, for the Bo105, Lynx and Puma."""
from __future__ import annotations

import tomllib
from importlib.resources import files
from typing import TYPE_CHECKING

import numpy as np

from ..analysis.linearize import LinearModel, linearize
from ..analysis.trim import FLIGHT_ALTITUDE, trim
from ..config import make_config, override
from ..model.sim import Simulator

if TYPE_CHECKING:
    from collections.abc import Sequence

AIRFRAMES = ("bo105", "lynx", "puma")
ORDER = ("u", "w", "q", "theta", "v", "p", "phi", "r")
DERIVATIVES = {"Xu": ("u", "u"), "Zw": ("w", "w"), "Mq": ("q", "q"), "Lp": ("p", "p"), "Nr": ("r", "r"),
               "Mu": ("q", "u"), "Lv": ("p", "v"), "Lu": ("p", "u"), "Mv": ("q", "v"), "Nv": ("r", "v"),
               "Lr": ("p", "r"), "Np": ("r", "p")}
CONTROL_DERIVATIVES = {"Z_theta0": ("w", 0), "M_theta1s": ("q", 1), "L_theta1c": ("p", 2), "N_theta0T": ("r", 3)}
MODES = ("roll subsidence", "pitch subsidence", "pitch-roll oscillation", "heave", "spiral", "phugoid", "dutch roll")


def reference_data() -> dict:
    """Padfield's hover stability and control matrices (the package's ``data/padfield_hover.toml``)."""
    return tomllib.loads(files("slung_mj.data").joinpath("padfield_hover.toml").read_text())


def reference(airframe: str) -> LinearModel:
    """Padfield's 8-state hover model of ``airframe`` (Helisim; SI, states :data:`ORDER`)."""
    data = reference_data()[airframe]
    return LinearModel(np.array(data["A"]), np.array(data["B"]), ORDER)


def model(airframe: str) -> LinearModel:
    """slung-mj's hover linearisation of ``airframe`` alone, Padfield's 8 states."""
    sim = Simulator(override(make_config(airframe), ["load.kind=none"]), altitude=FLIGHT_ALTITUDE)
    return linearize(sim, trim(sim, position=(0.0, 0.0, -FLIGHT_ALTITUDE))).sub(ORDER)


def compare(airframe: str) -> dict:
    """{'derivatives': [(name, model, padfield, ratio)], 'modes': [(name, model eig, padfield eig)]}."""
    ours, ref = model(airframe), reference(airframe)
    rows = []
    for name, (i, j) in DERIVATIVES.items():
        a, b = ours.A[ORDER.index(i), ORDER.index(j)], ref.A[ORDER.index(i), ORDER.index(j)]
        rows.append((name, float(a), float(b), float(a / b) if b else float("nan")))
    for name, (i, j) in CONTROL_DERIVATIVES.items():
        a, b = ours.B[ORDER.index(i), j], ref.B[ORDER.index(i), j]
        rows.append((name, float(a), float(b), float(a / b) if b else float("nan")))
    def by_name(ms):
        out = {}
        for m in ms:
            out.setdefault(m.name, []).append(m.eigenvalue)
        return out

    mo, mr = by_name(ours.modes()), by_name(ref.modes())
    modes = []
    for n in MODES:
        a, b = mo.get(n, []), mr.get(n, [])
        for k in range(max(len(a), len(b))):
            modes.append((n, a[k] if k < len(a) else None, b[k] if k < len(b) else None))
    return {"airframe": airframe, "derivatives": rows, "modes": modes}


def report(airframes: Sequence[str] = AIRFRAMES) -> str:
    """A printed comparison per airframe: the hover derivatives (model, Padfield, ratio; SI) and the modes'
    eigenvalues [1/s], model against Padfield."""
    out = []
    for af in airframes:
        c = compare(af)
        out.append(f"{af}: hover derivatives, model vs Padfield (Helisim)")
        out.append(f"  {'name':10s} {'model':>10s} {'Padfield':>10s} {'ratio':>7s}")
        for name, a, b, r in c["derivatives"]:
            out.append(f"  {name:10s} {a:10.4f} {b:10.4f} {r:7.2f}")
        out.append("  modes (eigenvalue, 1/s):")
        for name, a, b in c["modes"]:
            fa = f"{a.real:+.3f}{a.imag:+.3f}j" if a is not None else "-"
            fb = f"{b.real:+.3f}{b.imag:+.3f}j" if b is not None else "-"
            out.append(f"  {name:18s} model {fa:>18s}   Padfield {fb:>18s}")
    return "\n".join(out)


def checks(c: dict) -> list[tuple[str, bool, str]]:
    """The stability issue's tolerances on one comparison: (name, passed, detail)."""
    out = []
    d = {n: (a, b) for n, a, b, _ in c["derivatives"]}
    for name in ("Xu", "Zw", "Mq", "Lp", "Nr", "Z_theta0"):
        a, b = d[name]
        out.append((f"{name} within 25 %", abs(a / b - 1) < 0.25, f"{a:.4f} vs {b:.4f}"))
    for name in ("Mu", "Lv"):
        a, b = d[name]
        out.append((f"{name} sign", a * b > 0, f"{a:.4f} vs {b:.4f}"))
    modes = {}
    for n, a, b in c["modes"]:
        modes.setdefault(n, (a, b))
    for name, tol in (("roll subsidence", 0.15), ("pitch subsidence", 0.15), ("heave", 0.20)):
        a, b = modes.get(name, (None, None))
        if a is None or b is None:
            continue
        out.append((f"{name} within {tol * 100:.0f} %", abs(a.real / b.real - 1) < tol,
                    f"{a.real:.4f} vs {b.real:.4f}"))
    for name in ("phugoid", "dutch roll"):
        a, b = modes.get(name, (None, None))
        if a is None or b is None:
            continue
        ok = (a.real > 0) == (b.real > 0) and abs(abs(a) / abs(b) - 1) < 0.25
        out.append((f"{name} stability, frequency 25 %", ok,
                    f"{a.real:+.3f}{a.imag:+.3f}j vs {b.real:+.3f}{b.imag:+.3f}j"))
    return out


def validate(airframes: Sequence[str] = AIRFRAMES) -> list[dict]:
    """Each airframe's derivatives, modes and checks against Padfield, as JSON-ready dicts."""
    out = []
    for af in airframes:
        c = compare(af)
        out.append({"airframe": af,
                    "derivatives": [{"name": n, "model": a, "padfield": b, "ratio": r}
                                    for n, a, b, r in c["derivatives"]],
                    "modes": [{"name": n, "model": None if a is None else [a.real, a.imag],
                               "padfield": None if b is None else [b.real, b.imag]} for n, a, b in c["modes"]],
                    "checks": [{"check": n, "pass": ok, "detail": why} for n, ok, why in checks(c)]})
    return out
