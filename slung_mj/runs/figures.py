"""Figures a scenario writes beside its logs.  matplotlib is imported inside the functions only."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..units import KNOT


def _load_euler(quat: np.ndarray) -> np.ndarray:
    """Euler 3-2-1 (phi, theta, psi) [rad] of the load from MuJoCo world quaternions (w, x, y, z), (n, 4)."""
    from .. import frames

    out = []
    for q in np.asarray(quat).reshape(-1, 4):
        if not np.all(np.isfinite(q)):
            out.append((np.nan, np.nan, np.nan))
            continue
        out.append(frames.dcm_to_euler(frames.mj_quat_to_dcm(q)))
    return np.array(out)


def hook_loads(arrays: dict, title: str, path: Path) -> Path:
    """The quantities of Heli-Dyn+ Figs. 8, 10 and 12 (Gursoy, Tarimci and Yavrucuk, "Helicopter slung load
    simulations using Heli-Dyn+"): the hook's reaction force and moment on the helicopter (body FRD, about
    the CG), the load's attitude, the cable angles, the helicopter's attitude and airspeed; one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = arrays["t"]
    fig, ax = plt.subplots(3, 2, figsize=(12, 10), sharex=True)
    for k, lab in zip(("hook_fx", "hook_fy", "hook_fz"), ("X", "Y", "Z"), strict=True):
        ax[0, 0].plot(t, arrays[k], label=f"{lab} force")
    ax[0, 0].set_ylabel("hook reaction force, body FRD [N]")
    for k, lab in zip(("hook_mx", "hook_my", "hook_mz"), ("L", "M", "N"), strict=True):
        ax[0, 1].plot(t, arrays[k], label=f"{lab} moment")
    ax[0, 1].set_ylabel("its moment about the CG [N m]")
    eul = np.degrees(_load_euler(arrays["load_quat"]))
    for i, lab in enumerate(("roll", "pitch", "yaw")):
        ax[1, 0].plot(t, eul[:, i], label=f"load {lab}")
    ax[1, 0].plot(t, np.degrees(arrays["psi"]), "k--", lw=0.8, label="helicopter heading")
    ax[1, 0].set_ylabel("load attitude, Euler 3-2-1 [deg]")
    ax[1, 1].plot(t, np.degrees(arrays["cable_angle_long"]), label="theta_C (longitudinal)")
    ax[1, 1].plot(t, np.degrees(arrays["cable_angle_lat"]), label="phi_C (lateral)")
    ax[1, 1].set_ylabel("cable angles, heading frame [deg]")
    ax[2, 0].plot(t, np.degrees(arrays["phi"]), label="roll phi")
    ax[2, 0].plot(t, np.degrees(arrays["theta"]), label="pitch theta")
    ax[2, 0].set_ylabel("helicopter attitude [deg]")
    ax[2, 1].plot(t, arrays["airspeed"] / KNOT, label="airspeed")
    ax[2, 1].set_ylabel("airspeed [kt]")
    for a in ax.flat:
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    for a in ax[-1]:
        a.set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
