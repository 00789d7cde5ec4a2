"""Frequency responses identified from a run's log (``slung-mj identify``), with the linear prediction over them.

A run that flew a frequency sweep (``sweep.axis``) records the pilot's input on the swept axis
(``pilot_<axis>``), the applied controls and the responses.  :func:`identify_run` identifies the response of
each output to the pilot's input (the augmented aircraft's, ADS-33's) or to the applied control (``applied``),
and, with ``linear``, the prediction of the full linear model under the run's own controller
(:mod:`slung_mj.analysis.closed_loop`) at the same frequencies.  :func:`bode` draws them with the coherence.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..analysis.closed_loop import BODE_PAIRS, OUTPUTS, bare_responses, sampled_loop
from ..analysis.frequency import DEFAULT_OUTPUTS, FrequencyResponse, identify
from ..config import CONTROL_NAMES, ConfigError, from_dict, override
from ..io.record import load_npz
from .scenario import Start, available
from .start import start

if TYPE_CHECKING:
    from collections.abc import Sequence

__all__ = ["identify_run", "bode", "bare_bode"]


def _run_files(run: Path) -> tuple[dict, dict]:
    """(arrays, config.json's metadata) of a run folder."""
    run = Path(run)
    npz, meta_file = run / "trajectory.npz", run / "config.json"
    if not npz.is_file() or not meta_file.is_file():
        raise ConfigError(f"{run}: not a run folder with trajectory.npz and config.json (slung-mj run writes "
                          "them; --no-npz runs cannot be identified)")
    arrays, _ = load_npz(npz)
    meta = json.loads(meta_file.read_text())
    if isinstance(meta, dict) and meta.get("helicopters"):
        raise ConfigError(f"{run}: a formation's run ({', '.join(map(str, meta['helicopters']))}); identify reads "
                          "the run of one helicopter (a formation's frequency sweep is not flown yet)")
    return arrays, meta


def identify_run(run: Path, *, axis: str | None = None, outputs: Sequence[str] | None = None,
                 applied: bool = False, linear: bool = False, method: str = "record") -> dict:
    """The identified (and with ``linear`` the predicted) responses of a run.

    Args:
        run: the run folder.
        axis: the input's axis (``theta_0``, ``theta_1s``, ``theta_1c``, ``theta_0t``); None: the run's
            ``sweep.axis``.
        outputs: record columns (:data:`~slung_mj.analysis.closed_loop.OUTPUTS`); None: the axis's attitude and
            rate (:data:`~slung_mj.analysis.frequency.DEFAULT_OUTPUTS`).
        applied: the response to the applied control on the axis instead of the pilot's input.
        method: :func:`~slung_mj.analysis.frequency.identify`'s.
    Returns:
        ``{"axis", "input", "band_hz", "identified": [FrequencyResponse], "predicted": [FrequencyResponse]}``.
    Raises:
        ConfigError: not a run folder, no sweep in it and no ``axis``, an unknown axis or output.
    """
    arrays, meta = _run_files(run)
    cfg = from_dict(meta["config"])
    sweep = cfg.sweep
    axis = axis or (sweep.axis if sweep.axis != "none" else None)
    if axis is None:
        raise ConfigError(f"{run}: the run flew no sweep (sweep.axis = none); give --input AXIS, one of "
                          f"{', '.join(CONTROL_NAMES)}")
    if axis not in CONTROL_NAMES:
        raise ConfigError(f"--input {axis}: allowed {', '.join(CONTROL_NAMES)}")
    outputs = tuple(outputs or DEFAULT_OUTPUTS[axis])
    bad = [o for o in outputs if o not in OUTPUTS or o not in arrays]
    if bad:
        raise ConfigError(f"--output {bad[0]}: allowed {', '.join(OUTPUTS)}")
    column = axis if applied else f"pilot_{axis}"
    band = (sweep.f_min_hz, sweep.f_max_hz)
    t = arrays["t"]
    try:
        found = [identify(t, arrays[column], arrays[o], f_min_hz=band[0], f_max_hz=band[1], input_name=column,
                          output_name=o, method=method) for o in outputs]
    except ValueError as exc:
        raise ConfigError(f"{run}: {exc}") from None
    predicted = []
    if linear:
        predicted = _predicted(meta, cfg, axis, outputs, found[0].omega, applied)
    return {"axis": axis, "input": column, "band_hz": band, "identified": found, "predicted": predicted}


def _predicted(meta: dict, cfg, axis: str, outputs: Sequence[str], omega: np.ndarray,
               applied: bool) -> list[FrequencyResponse]:
    """The sampled-loop prediction at the run's trimmed start (its scenario's start, at the logged altitude)."""
    scenario = available().get(meta.get("scenario", ""))
    if scenario is None:
        raise ConfigError(f"--linear: the run's scenario {meta.get('scenario')!r} is not a built-in one; the "
                          "prediction rebuilds its start")
    scenario = dataclasses.replace(scenario, start=dataclasses.replace(scenario.start, altitude=meta["altitude"])
                                   if isinstance(scenario.start, Start) else scenario.start)
    sim, trim, stab, ref, _, _ = start(scenario, cfg, None)
    try:
        loop = sampled_loop(sim, trim, stab, ref, 1.0 / meta["control_rate"])
    finally:
        sim.close()
    fn = loop.applied_response if applied else loop.pilot_response
    return [fn(axis, o, omega) for o in outputs]


def bode(result: dict, path: Path, title: str) -> Path:
    """Magnitude, phase and coherence of ``result`` (:func:`identify_run`) against frequency, the prediction
    dashed; writes ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_m, ax_p, ax_c) = plt.subplots(3, 1, figsize=(8, 9), sharex=True,
                                           gridspec_kw={"height_ratios": [3, 3, 1.5]})
    for k, fr in enumerate(result["identified"]):
        colour = f"C{k}"
        ax_m.semilogx(fr.omega, fr.magnitude_db, color=colour, label=f"{fr.output} / {fr.input} (identified)")
        ax_p.semilogx(fr.omega, fr.phase_deg, color=colour)
        ax_c.semilogx(fr.omega, fr.coherence, color=colour)
        if result["predicted"]:
            pr = result["predicted"][k]
            ax_m.semilogx(pr.omega, pr.magnitude_db, "--", color=colour, label=f"{pr.output} (linear model)")
            # the prediction's phase on the identified one's branch, point by point (across a notch the two
            # unwrap to branches 360 deg apart)
            shift = 360.0 * np.round((fr.phase_deg - pr.phase_deg) / 360.0)
            ax_p.semilogx(pr.omega, pr.phase_deg + shift, "--", color=colour)
    ax_m.set_ylabel("magnitude [dB]")
    ax_p.set_ylabel("phase [deg]")
    ax_c.set_ylabel("coherence")
    ax_c.set_ylim(0.0, 1.05)
    ax_c.axhline(0.6, color="0.6", lw=0.8, ls=":")
    ax_c.set_xlabel("frequency [rad/s]")
    for a in (ax_m, ax_p, ax_c):
        a.grid(True, which="both", alpha=0.3)
    ax_m.legend(fontsize=8)
    ax_m.set_title(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


#: the frequencies of a linear model's Bode chart [rad/s]
BODE_OMEGA = np.geomspace(0.1, 50.0, 400)


def bare_bode(cfg, flight: dict, out: Path) -> tuple[dict, list[Path]]:
    """The bare airframe's responses (:data:`~slung_mj.analysis.closed_loop.BODE_PAIRS`) of ``cfg`` trimmed in
    ``flight`` (``trim_condition``'s keywords), with its load and, if it has one, without it; writes
    ``bode.json`` and ``bode.png`` into ``out``.  Returns (the JSON's data, the files)."""
    from ..analysis.trim import trim_condition
    from ..files import dumps

    configs = {"with load": cfg} if cfg.load.kind != "none" else {}
    configs["without load"] = override(cfg, ["load.kind=none"]) if cfg.load.kind != "none" else cfg
    curves = {}
    for label, c in configs.items():
        if c.load.kind != "none" and c.sling.kind == "rigid":
            raise ConfigError("--bode: sling.kind = rigid: the responses come from the full linear model, the load "
                              "free, which a rigid rope's limit is too stiff to give; allowed: sling.kind = elastic "
                              "or chain, or load.kind = none")
        sim, tp = trim_condition(c, **flight)
        try:
            curves[label] = bare_responses(sim, tp, BODE_OMEGA)
        finally:
            sim.close()
    data = {"airframe": cfg.airframe.name, "airspeed_m_s": flight.get("airspeed", 0.0),
            "responses": {label: [fr.as_dict() for fr in frs] for label, frs in curves.items()}}
    (out / "bode.json").write_text(dumps(data))
    return data, [out / "bode.json", _bode_grid(curves, out / "bode.png", f"{cfg.airframe.name}, bare airframe, "
                                                                     f"{flight.get('airspeed', 0.0):.3g} m/s")]


def _bode_grid(curves: dict, path: Path, title: str) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(BODE_PAIRS), figsize=(3.2 * len(BODE_PAIRS), 6), sharex=True)
    for (label, frs), style in zip(curves.items(), ("-", "--"), strict=False):
        for k, fr in enumerate(frs):
            axes[0, k].semilogx(fr.omega, fr.magnitude_db, style, color="C0" if style == "-" else "C1", label=label)
            axes[1, k].semilogx(fr.omega, fr.phase_deg, style, color="C0" if style == "-" else "C1")
            axes[0, k].set_title(f"{fr.output} / {fr.input}", fontsize=9)
            axes[1, k].set_xlabel("frequency [rad/s]")
    axes[0, 0].legend(fontsize=8)
    return finish_bode_grid(fig, axes, title, path)


def finish_bode_grid(fig, axes, title: str, path: Path) -> Path:
    """Label, grid, title and write a (2, n) grid of magnitude and phase axes; close the figure."""
    import matplotlib.pyplot as plt

    axes[0, 0].set_ylabel("magnitude [dB]")
    axes[1, 0].set_ylabel("phase [deg]")
    for a in axes.flat:
        a.grid(True, which="both", alpha=0.3)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)
