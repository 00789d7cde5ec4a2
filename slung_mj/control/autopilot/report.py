"""The design report of ``slung-mj autopilot design``: per scheduled speed, the closed-loop eigenvalues with
their names, the loop margins and the pendulum's damping ratio (JSON and a table), and two charts:
``gains_vs_speed.png`` and ``closed_loop_eigenvalues.png``.  matplotlib is imported inside the plot
function only."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...units import KNOT
from .design import VARIANTS
from .schedule import Schedule


def report(schedule: Schedule, variant: str) -> dict:
    """``{"variant", "key", "speeds": [{"speed", "eigenvalues", "modes", "min_damping", "pendulum_damping",
    "pendulum_damping_without_alds", "stable", "margins"}]}`` (SI; the closed loop with the load); with a dynamic
    inflow also ``margins_quasi_steady``, each loop's margins with its states eliminated (the difference is what
    its lag costs)."""
    out = []
    noalds = variant if variant.endswith("-noalds") or variant == "load" else f"{variant}-noalds"
    for k, speed in enumerate(schedule.speeds):
        a = schedule.analysis[k][variant]
        entry = {"speed": float(speed), "eigenvalues": a["eigenvalues"], "modes": a["names"],
                 "damping": a["damping"], "min_damping": a["min_damping"], "pendulum_damping": a["pendulum_damping"],
                 "stable": a["stable"], "margins": a["margins"]}
        if "margins_quasi_steady" in a:
            entry["margins_quasi_steady"] = a["margins_quasi_steady"]
        if noalds in schedule.analysis[k] and noalds != variant:
            entry["pendulum_damping_without_alds"] = schedule.analysis[k][noalds]["pendulum_damping"]
        out.append(entry)
    return {"variant": variant, "key": schedule.key, "speeds": out}


def table(rep: dict) -> str:
    """The report as text."""
    lines = [f"autopilot design, variant {rep['variant']} (schedule {rep['key']}): closed loop with the load"]
    for e in rep["speeds"]:
        kt = e["speed"] / KNOT
        pend = e["pendulum_damping"]
        lines.append(f"  {kt:5.0f} kt: {'stable' if e['stable'] else 'UNSTABLE'}, min damping {e['min_damping']:.2f}, "
                     f"pendulum damping {pend if pend is None else f'{pend:.2f}'}"
                     + (f" ({e['pendulum_damping_without_alds']:.2f} without ALDS)"
                        if e.get("pendulum_damping_without_alds") is not None else ""))
        quasi = {m["loop"]: m for m in e.get("margins_quasi_steady", [])}
        for m in e["margins"]:
            gm = m["gain_margin_db"]
            pm = m["phase_margin_deg"]
            cost = ""
            if m["loop"] in quasi:  # what the dynamic inflow's lag costs this loop
                pq = quasi[m["loop"]]["phase_margin_deg"]
                cost = f" ({pq - pm:+.1f} deg to the inflow's lag)" if math.isfinite(pq) and math.isfinite(pm) \
                    else ""
            lines.append(f"      loop {m['loop']:9s} gain margin {'inf' if gm is None else f'{gm:5.1f}'} dB, "
                         f"phase margin {'inf' if pm is None else f'{pm:5.1f}'} deg{cost}")
        modes = ", ".join(f"{n} {re:+.2f}{im:+.2f}j" for (re, im), n in zip(e["eigenvalues"], e["modes"], strict=True)
                          if re > -3.0)
        lines.append(f"      slow modes: {modes}")
    return "\n".join(lines)


def plot(schedule: Schedule, out: Path, variant: str) -> list[Path]:
    """``gains_vs_speed.png`` (the gains of the main loops against airspeed) and ``closed_loop_eigenvalues.png``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    kt = schedule.speeds / KNOT
    k = schedule.gains[variant]
    st = schedule.states
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    picks = {"collective theta_0": (0, ("w", "z", "int_z")),
             "longitudinal cyclic theta_1s": (1, ("u", "q", "theta", "x", "theta_c")),
             "lateral cyclic theta_1c": (2, ("v", "p", "phi", "y", "phi_c")),
             "tail rotor theta_0T": (3, ("r", "psi", "v"))}
    for ax, (title, (row, names)) in zip(axes.flat, picks.items(), strict=True):
        for n in names:
            if n in st:
                ax.plot(kt, k[:, row, st.index(n)], marker="o", label=f"d delta / d {n}")
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("airspeed [kt]")
    fig.suptitle(f"Autopilot gains K against airspeed (LQR on the linear model with the load; variant {variant})\n"
                 "units: rad of blade pitch per SI unit of the state")
    fig.tight_layout()
    p1 = out / "gains_vs_speed.png"
    fig.savefig(p1, dpi=100)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(9, 6))
    cmap = plt.get_cmap("viridis")
    for i, s in enumerate(schedule.speeds):
        ev = np.array(schedule.analysis[i][variant]["eigenvalues"])
        ax.plot(ev[:, 0], ev[:, 1], "x", color=cmap(i / max(1, len(schedule.speeds) - 1)),
                label=f"{s / KNOT:.0f} kt")
    for z in (0.15, 0.3, 0.5):
        r = np.linspace(0, 6, 10)
        ax.plot(-r * z, r * math.sqrt(1 - z * z), ":", color="grey", lw=0.8)
        ax.text(-5.5 * z, 5.5 * math.sqrt(1 - z * z), f"zeta {z}", fontsize=7, color="grey")
    ax.set_xlim(-6, 0.2)
    ax.set_ylim(-0.1, 6)
    ax.axvline(0, color="grey", lw=0.8)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.set_title(f"Closed-loop eigenvalues with the load, by airspeed (variant {variant}); faster roots off the chart")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    p2 = out / "closed_loop_eigenvalues.png"
    fig.savefig(p2, dpi=100)
    plt.close(fig)
    return [p1, p2]


__all__ = ["report", "table", "plot", "VARIANTS"]
