"""The sling vibration study's driver: :func:`run_study` runs every stage and writes the tables and plots.

Stages (``_study_*``): the slack check and the four responses on both slings, the equivalent mass and
the chain's axial convergence, the chain's transverse modes, the materials, the two-DOF heave-bounce.
Output: a JSON-serialisable dict (SI) and, with ``out_dir``, ``*.csv``, ``vibration.json`` and ``*.png``.
"""
from __future__ import annotations

import csv
import math
import multiprocessing
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from ...files import dumps, write_atomic
from ...model.sling import SLING_KINDS
from .plots import _plots
from .rigs import (
    chain_transverse_linearized,
    chain_transverse_measured,
    fit_damped_oscillation,
    measure_bounce_omega,
    simulate_case,
    simulate_two_dof,
)
from .theory import (
    SDOF,
    SEED,
    Case,
    G,
    SeedParameters,
    analytic_model,
    case_response,
    chain_axial_omega,
    chain_planar_modes,
    compound_pendulum_omega,
    equivalent_mass_rayleigh,
    free_response,
    hanging_chain_omega,
    harmonic_amplitude_phase,
    materials_table,
    rod_tip_mass_omega,
    rod_tip_mass_roots,
    seed_cases,
    seed_formula_notes,
    slack_check,
    table1,
    taut_string_omega,
)


def _summary(out: dict, n: int) -> str:
    """One line for a terminal."""
    wn, me, eqm = out["omega_n"], out["max_errors"], out["equivalent_mass"]["rows"][0]
    return (f"omega_n: Table 1 {wn['table1_seed_m_eq']:.2f} rad/s; tendon {wn['elastic_analytic_sqrt_k_over_M']:.2f} "
            f"(sim {wn['elastic_sim']:.2f}); chain rod {wn['chain_analytic_continuum']:.2f} "
            f"(sim N={n} {wn[f'chain_sim_N{n}']:.2f}). max error tendon {100 * max(me['elastic'].values()):.2f} %, "
            f"chain {100 * max(me['chain'].values()):.2f} %. m_eq: rod {eqm['m_eq_continuum']:.1f} kg, "
            f"Rayleigh {eqm['m_eq_rayleigh']:.1f}, seed {eqm['m_eq_seed_33_140']:.1f}. Seed x0 = "
            f"{out['slack']['seed_x0']} m is {out['slack']['seed_x0_over_static_stretch']:.0f}x the static stretch: "
            "the rope goes slack (simulated in the taut regime).")


def _jsonable(obj):
    if isinstance(obj, dict):
        return {str(k): _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    return obj


def _write_csv(path: Path, rows: list[dict]) -> None:
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in keys})


class _Done:
    """A run done here when its result is asked for (``workers = 1``): the order of a plain loop."""

    def __init__(self, fn, args, kwargs):
        self._call = (fn, args, kwargs)

    def result(self):
        fn, args, kwargs = self._call
        return fn(*args, **kwargs)


class _Jobs:
    """The study's simulated measurements, each independent of the others (its own rig, no shared state):
    every stage submits its runs first and reads them afterwards, so that with ``workers > 1`` the runs of
    all the stages share a process pool.  The results do not depend on the number of workers."""

    def __init__(self, workers: int):
        self._pool = None
        if workers > 1:
            # fork (where there is one) starts a worker in milliseconds with the modules already imported
            method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
            self._pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context(method))

    @property
    def parallel(self) -> bool:
        """The jobs run in worker processes."""
        return self._pool is not None

    def submit(self, fn, *args, **kwargs):
        """A future of ``fn(*args, **kwargs)`` (its ``result()`` gives the value)."""
        if self._pool is None:
            return _Done(fn, args, kwargs)
        return self._pool.submit(fn, *args, **kwargs)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)


def _study_responses(p: SeedParameters, n: int, log, jobs: _Jobs):
    """Stage 2: the slack check and the four responses on both slings.  Submits the runs and returns the
    function that reads them and gives (sections, plot data)."""
    k, M = p.stiffness, p.load_mass
    seed_model = SDOF(p.equivalent_mass_seed, k, p.damping_ratio)
    cases = seed_cases(p)
    refs = {kind: {c.name: analytic_model(SLING_KINDS[kind].distributed_mass, c.zeta, p) for c in cases}
            for kind in ("elastic", "chain")}
    slack = {c.name: slack_check(p, c, refs["elastic"][c.name], M) for c in cases}
    # the harmonic case with the seed's E1 initial displacement as well (eq. 3 with x0 = 0.25 m)
    harm_e1 = Case("damped_harmonic_x0", p.damping_ratio, p.x0, p.xdot0, "harmonic", p.force, p.excitation, 0.45)
    slack["damped_harmonic_with_seed_x0"] = slack_check(p, harm_e1, refs["elastic"]["damped_harmonic"], M)
    futures = {(kind, c.name): jobs.submit(simulate_case, kind, c, slack[c.name]["scale"], p, segments=n)
               for kind in ("chain", "elastic") for c in cases}
    seed_future = jobs.submit(simulate_case, "elastic", Case("seed_x0", 0.0, p.x0, 0.0, "none", 0.0, 0.0, 0.1),
                              1.0, p)
    return lambda: _responses(p, n, log, cases, refs, slack, seed_model, futures, seed_future)


def _responses(p, n, log, cases, refs, slack, seed_model, futures, seed_future) -> tuple[dict, dict]:
    k, M = p.stiffness, p.load_mass
    responses: dict = {"elastic": {}, "chain": {}}
    runs: dict = {"elastic": {}, "chain": {}}
    for kind in ("elastic", "chain"):
        massive = SLING_KINDS[kind].distributed_mass
        for c in cases:
            log(f"response {kind} {c.name}")
            ref, sc = refs[kind][c.name], slack[c.name]["scale"]
            run = futures[kind, c.name].result()
            xa, _ = case_response(run["t"], ref, c, sc)
            xs, _ = case_response(run["t"], seed_model if c.zeta else SDOF(p.equivalent_mass_seed, k, 0.0), c, sc)
            xn = case_response(run["t"], analytic_model(True, c.zeta, p, n), c, sc)[0] if massive else xa
            amp = float(np.max(np.abs(xa)))
            err = float(np.max(np.abs(run["x"] - xa)))
            entry = {"scale": sc, "x0_sim": sc * c.x0, "F0_sim": sc * c.f0, "duration": c.duration,
                     "timestep": run["timestep"], "segments": n if massive else None,
                     "analytic_m_eq": ref.mass, "analytic_zeta": ref.zeta, "analytic_omega_n": ref.omega_n,
                     "amplitude_analytic": amp, "max_error_m": err, "max_error": err / amp,
                     "max_error_vs_seed_model": float(np.max(np.abs(run["x"] - xs))) / amp,
                     "max_error_vs_n_link_model": float(np.max(np.abs(run["x"] - xn))) / amp,
                     "min_tension_sim": float(run["tension"].min()), "wall_s": run["wall_s"]}
            if c.force == "none":
                fit = fit_damped_oscillation(run["t"], run["x"], with_offset=False)
                entry.update({"omega_n_sim": fit["omega_n"], "omega_d_sim": fit["omega_d"], "zeta_sim": fit["zeta"]})
            elif c.force == "harmonic":
                amp_ss, phi = harmonic_amplitude_phase(ref, sc * c.f0, c.omega)
                tail = run["t"] > c.duration - 2 * 2 * math.pi / c.omega  # the last two forcing periods
                entry.update({"steady_amplitude_analytic": amp_ss, "steady_phase_analytic": phi,
                              "steady_amplitude_sim": 0.5 * float(np.ptp(run["x"][tail]))})
            else:
                dst = sc * c.f0 / k
                entry.update({"static_deflection_analytic": dst, "final_sim": float(run["x"][-1]),
                              "overshoot_analytic": float(xa.max()) / dst - 1,
                              "overshoot_sim": float(run["x"].max()) / dst - 1})
            responses[kind][c.name] = entry
            runs[kind][c.name] = (run, xa, xs, sc)
    # the seed's own x0 = 0.25 m on the tendon: the linear solution against the tension-only rope
    log("seed x0 on the tendon (slack)")
    seed_run = seed_future.result()
    seed_lin, _ = free_response(seed_run["t"], refs["elastic"]["undamped_free"], p.x0)
    slack_idx = np.where(seed_run["tension"] <= 0.0)[0]
    weight_stretch = M * G / k
    sections = {
        "slack": {"static_stretch_weight": weight_stretch, "seed_x0": p.x0,
                  "seed_x0_over_static_stretch": p.x0 / weight_stretch,
                  "stress_at_seed_x0": k * p.x0 / p.area, "strain_at_seed_x0": p.x0 / p.length, "cases": slack,
                  "seed_x0_simulation": {
                      "duration": 0.1,
                      "first_slack_time": float(seed_run["t"][slack_idx[0]]) if len(slack_idx) else None,
                      "slack_fraction": float(len(slack_idx) / len(seed_run["t"])),
                      "max_tension": float(seed_run["tension"].max()),
                      "highest_rise_above_equilibrium": float(-seed_run["x"].min()),
                      "max_deviation_from_linear": float(np.max(np.abs(seed_run["x"] - seed_lin)))}},
        "responses": responses,
        "max_errors": {kind: {name: e["max_error"] for name, e in responses[kind].items()} for kind in responses},
    }
    wn_n = float(chain_axial_omega(p.axial_stiffness, p.length, p.cable_mass, M, n)[0])
    sections["omega_n"] = {
        "table1_seed_m_eq": seed_model.omega_n, "elastic_analytic_sqrt_k_over_M": math.sqrt(k / M),
        "elastic_sim": responses["elastic"]["undamped_free"]["omega_n_sim"],
        "chain_analytic_continuum": refs["chain"]["undamped_free"].omega_n,
        "chain_analytic_rayleigh": math.sqrt(k / equivalent_mass_rayleigh(p.cable_mass, M)),
        f"chain_analytic_N{n}": wn_n, f"chain_sim_N{n}": responses["chain"]["undamped_free"]["omega_n_sim"]}
    sections["omega_d"] = {
        "table1_seed_m_eq": seed_model.omega_d, "elastic_analytic": refs["elastic"]["damped_free"].omega_d,
        "elastic_sim": responses["elastic"]["damped_free"]["omega_d_sim"],
        "chain_analytic_continuum": refs["chain"]["damped_free"].omega_d,
        "chain_zeta_1": refs["chain"]["damped_free"].zeta,
        f"chain_sim_N{n}": responses["chain"]["damped_free"]["omega_d_sim"]}
    sections["static_deflection"] = {
        "F0_over_k": p.force / k, "weight_over_k": weight_stretch,
        "elastic_sim_step_final": responses["elastic"]["damped_step"]["final_sim"],
        f"chain_sim_N{n}_step_final": responses["chain"]["damped_step"]["final_sim"]}
    return sections, {"runs": runs, "seed_run": seed_run, "seed_lin": seed_lin}


def _study_equivalent_mass(p: SeedParameters, log, jobs: _Jobs):
    """Stage 3: m_eq from the rod, Rayleigh, the seed and the chain as N grows, for m/M = 0.04, 0.25, 1.
    Submits the runs and returns the function that gives (section, convergence rows)."""
    loads = (p.load_mass, 4 * p.cable_mass, p.cable_mass)  # m/M = 0.04 (the seed), 0.25, 1
    futures = {(load, n): jobs.submit(measure_bounce_omega, "chain", EA=p.axial_stiffness, length=p.length,
                                      mu=p.mass_per_length, load_mass=load, segments=n)
               for n in (32, 16, 8, 4, 2) for load in loads}
    return lambda: _equivalent_mass(p, log, loads, futures)


def _equivalent_mass(p, log, loads, futures) -> tuple[dict, list[dict]]:
    log("equivalent mass and axial convergence")
    k, m = p.stiffness, p.cable_mass
    eq_rows, conv_rows = [], []
    for load in loads:
        ratio = m / load
        wc = rod_tip_mass_omega(p.axial_stiffness, p.length, m, load)[0]
        row = {"load_mass": load, "cable_mass": m, "mass_ratio": ratio, "beta_1": rod_tip_mass_roots(ratio)[0],
               "m_eq_continuum": k / wc**2, "m_eq_rayleigh": equivalent_mass_rayleigh(m, load),
               "m_eq_seed_33_140": load + 33 / 140 * m, "omega_continuum": wc,
               "omega_rayleigh": math.sqrt(k / equivalent_mass_rayleigh(m, load)),
               "omega_seed_33_140": math.sqrt(k / (load + 33 / 140 * m)), "omega_massless": math.sqrt(k / load)}
        sims = {}
        for n in (2, 4, 8, 16, 32):
            res = futures[load, n].result()
            w_disc = float(chain_axial_omega(p.axial_stiffness, p.length, m, load, n)[0])
            sims[n] = res["omega"]
            conv_rows.append({"mass_ratio": ratio, "N": n, "omega_sim": res["omega"], "omega_n_link_analytic": w_disc,
                              "omega_continuum": wc, "sim_vs_n_link": res["omega"] / w_disc - 1,
                              "sim_vs_continuum": res["omega"] / wc - 1, "n_link_vs_continuum": w_disc / wc - 1,
                              "N_times_error": n * (res["omega"] / wc - 1), "timestep": res["timestep"],
                              "min_tension": res["min_tension"], "wall_s": res["wall_s"]})
        w_rich = 2 * sims[32] - sims[16]  # Richardson: the chain's error is first order in 1/N
        row.update({"omega_chain_sim_N32": sims[32], "omega_chain_richardson": w_rich,
                    "m_eq_chain_richardson": k / w_rich**2})
        for key in ("continuum", "rayleigh", "seed_33_140", "massless"):
            row[f"err_{key}_vs_chain_richardson"] = row[f"omega_{key}"] / w_rich - 1
        eq_rows.append(row)
    pct = lambda key: ", ".join(f"{100 * r[key]:+.2f} % at m/M = {r['mass_ratio']:.2f}" for r in eq_rows)  # noqa: E731
    verdict = ("The continuum rod with a tip mass (beta tan(beta) = m/M, m_eq = m / beta^2) is right: the chain "
               "sling converges to it at first order in 1/N, and its Richardson extrapolation (N = 16, 32) agrees "
               f"with it to {max(abs(r['err_continuum_vs_chain_richardson']) for r in eq_rows):.1e}. Rayleigh's "
               f"M + m/3 is the light-cable limit (omega {pct('err_rayleigh_vs_chain_richardson')}). The paper's "
               "M + (33/140) m is the coefficient of a cantilever beam in bending, not of a cable in tension "
               f"(omega {pct('err_seed_33_140_vs_chain_richardson')}).")
    return {"rows": eq_rows, "verdict": verdict}, conv_rows


def _study_transverse(p: SeedParameters, log, jobs: _Jobs):
    """Stage 4: the chain's pendulum and string modes against the analytic ones as N grows.  Submits the
    runs and returns the function that gives the section."""
    M, mu, L = p.load_mass, p.mass_per_length, p.length
    periods = {0: 1.5, 1: 5.0}
    measured = {j: jobs.submit(chain_transverse_measured, 8, j, EA=p.axial_stiffness, length=L, mu=mu, load_mass=M,
                               diameter=p.diameter, periods=periods[j]) for j in periods}
    linear = {n: jobs.submit(chain_transverse_linearized, n, EA=p.axial_stiffness, length=L, mu=mu, load_mass=M,
                             diameter=p.diameter) for n in (4, 8, 16, 32)}
    return lambda: _transverse(p, log, measured, linear)


def _transverse(p, log, measured_futures, linear) -> dict:
    log("chain transverse modes")
    k, M, m, mu, L = p.stiffness, p.load_mass, p.cable_mass, p.mass_per_length, p.length
    L_s = L + G * (M + m / 2) / k  # the static stretch lengthens the swing (by 4e-5 here)
    bessel = hanging_chain_omega(L_s, mu * L / L_s, M, G, n=3)
    string = taut_string_omega(L_s, mu * L / L_s, M, G, n=3)
    modes = ("pendulum", "string_1", "string_2")
    rows = []
    for n in (4, 8, 16, 32):
        lin = linear[n].result()
        w_nl = chain_planar_modes(L, mu, M, n, radius=p.diameter / 2, EA=p.axial_stiffness)[0]
        for j, mode in enumerate(modes):
            rows.append({"N": n, "mode": mode, "omega_mujoco_linearized": lin["omega"][j],
                         "omega_n_link_analytic": float(w_nl[j]), "omega_hanging_chain_bessel": float(bessel[j]),
                         "omega_taut_string": float(string[j]), "mujoco_vs_n_link": lin["omega"][j] / w_nl[j] - 1,
                         "mujoco_vs_bessel": lin["omega"][j] / bessel[j] - 1, "max_coupling": lin["max_coupling"]})
    log("chain transverse modes, time domain (N = 8)")
    measured = {}
    for j, future in measured_futures.items():
        res = future.result()
        measured[modes[j]] = {**res, "omega_bessel": float(bessel[j]),
                              "vs_n_link": res["omega"] / res["analytic_n_link"] - 1,
                              "vs_bessel": res["omega"] / bessel[j] - 1}
    return {
        "rows": rows, "time_domain_N8": measured,
        "simple_pendulum_sqrt_g_over_L": math.sqrt(G / L_s),
        "compound_pendulum_rigid_rod": compound_pendulum_omega(L_s, m, M),
        "what_is_compared": ("MuJoCo: eigenvalues of mjd_transitionFD of the undamped chain rig (x-z swing block) "
                             "and, for N = 8, frequencies fitted to a free swing started in the N-link mode shape. "
                             "Analytic: the N-link pendulum (chain_planar_modes), the inextensible hanging chain "
                             "with a tip mass (Bessel J0/Y0, exact continuum), the taut string with a tip mass "
                             "under the mean tension (beta tan beta = m/M), and the rigid compound pendulum.")}


def _study_materials(log, jobs: _Jobs):
    """Stage 5: the materials table, with the tendon bounce simulated for each rope.  Submits the runs and
    returns the function that gives the rows."""
    rows = materials_table()
    futures = {i: jobs.submit(measure_bounce_omega, "elastic", EA=row["EA"], length=row["length"], mu=0.0,
                              load_mass=row["load_mass"])
               for i, row in enumerate(rows) if not row["material"].startswith("seed")}
    return lambda: _materials(log, rows, futures)


def _materials(log, rows, futures) -> list[dict]:
    log("materials")
    for i, row in enumerate(rows):
        if i not in futures:
            continue
        res = futures[i].result()
        row["omega_n_sim_tendon"] = res["omega"]
        row["sim_vs_massless"] = res["omega"] / row["omega_n_massless"] - 1
        row["seed_x0_goes_slack"] = SEED.x0 > row["static_stretch"]
    return rows


def _study_two_dof(p: SeedParameters, log, jobs: _Jobs):
    """Stage 6: heave-bounce of the three airframes with the seed's cable and load, D = 0 and the seed's zeta.
    Submits the runs and returns the function that gives (rows, runs)."""
    futures = {(af, D): jobs.submit(simulate_two_dof, af, EA=p.axial_stiffness, length=p.length,
                                    load_mass=p.load_mass, damping_ratio=D)
               for af in ("bo105", "lynx", "puma") for D in (0.0, p.damping_ratio)}
    return lambda: _two_dof(log, futures)


def _two_dof(log, futures) -> tuple[list[dict], dict]:
    log("two degrees of freedom")
    rows, runs = [], {}
    for key, future in futures.items():
        r = future.result()
        runs[key] = r
        rows.append({key: v for key, v in r.items() if key not in ("t", "stretch")})
    return rows, runs


def run_study(out_dir: Path | None = None, *, progress: bool = False, workers: int | None = None) -> dict:
    """The whole vibration study (about 17 s of simulation, shared by the worker processes).

    Args:
        out_dir: folder for the tables (``*.csv``, ``vibration.json``) and plots (``*.png``); created if
            needed; nothing is written when None.
        progress: one line per stage on stderr.
        workers: processes for the simulated runs (default: the machine's cores; 1 runs them here, one after
            the other).  The numbers do not depend on it.

    Returns a JSON-serialisable dict (SI).  Top-level keys, in this order: ``summary`` (one line),
    ``omega_n``, ``omega_d`` [rad/s] and ``static_deflection`` [m] (seed Table 1 and each sling model,
    analytic and simulated), ``max_errors`` (per sling model and case: max |x_sim - x_analytic| /
    max |x_analytic| over the run, in the taut regime), then ``table1``, ``seed_formula_notes``,
    ``slack``, ``responses``, ``equivalent_mass``, ``chain_axial_convergence``, ``chain_transverse``,
    ``materials``, ``two_dof``, ``notes``, ``files`` (written, relative to out_dir), ``wall_s``.
    """
    t_all = time.perf_counter()
    p = SEED
    log = (lambda msg: print(f"[vibration] {msg}", file=sys.stderr, flush=True)) if progress else (lambda msg: None)
    n = 32  # chain links for the response comparison
    log("Table 1")
    out: dict = {"table1": table1(p), "seed_formula_notes": seed_formula_notes(p)}
    jobs = _Jobs(max(1, int(workers if workers is not None else (os.cpu_count() or 1))))
    try:
        return _run(p, n, out, out_dir, jobs, log, t_all)
    finally:
        jobs.close()


def _run(p: SeedParameters, n: int, out: dict, out_dir: Path | None, jobs: _Jobs, log, t_all: float) -> dict:
    # every stage's runs are submitted before any is read (the longest first, for the pool's balance)
    finish = (_study_responses(p, n, log, jobs), _study_equivalent_mass(p, log, jobs),
              _study_transverse(p, log, jobs), _study_materials(log, jobs), _study_two_dof(p, log, jobs))
    sections, resp_plot = finish[0]()
    out.update(sections)
    out["equivalent_mass"], conv_rows = finish[1]()
    out["chain_axial_convergence"] = conv_rows
    out["chain_transverse"] = finish[2]()
    out["materials"] = finish[3]()
    out["two_dof"], two_runs = finish[4]()
    k, M = p.stiffness, p.load_mass
    chain_lag = 1 - out["omega_n"][f"chain_analytic_N{n}"] / out["omega_n"]["chain_analytic_continuum"]
    out["notes"] = [
        "x is the load's displacement down from static equilibrium (extra stretch); forces down are positive.",
        f"The paper's x0 = {p.x0} m is {p.x0 / (M * G / k):.0f} times the static stretch M g / k = "
        f"{M * G / k * 1e3:.3f} mm: the linear solution needs a compressive rope force, so a real (tension-only) "
        f"rope goes slack; that x0 would also strain the cable {p.x0 / p.length * 100:.1f} % "
        f"({k * p.x0 / p.area / 1e9:.1f} GPa), far past yield.",
        "Simulated comparisons therefore run in the taut regime: x0, x0' and F0 of each case are scaled by one factor "
        "(responses.*.*.scale) so that the linear load tension M g + k x + c x' stays above M g / 2, and responses are "
        "compared after dividing by that factor (max_errors are relative to the analytic amplitude, so they do not "
        "depend on the scale). The forced cases start at rest at equilibrium and need no scaling.",
        "Harmonic force F0 sin(omega t) (the paper writes F0 cos(omega t)); the step response is the paper's eq. 4 "
        "(zero initial conditions).",
        "elastic sling: compared with m_eq = M (massless tendon), zeta = D. chain sling: compared with the continuum "
        "rod with a tip mass, m_eq = k / omega_1^2, zeta_1 = D sqrt((M + m)/m_eq) (the link dampers are "
        f"stiffness-proportional). The N = {n} chain's own first mode is {100 * chain_lag:.3f} % below the "
        "continuum's (first order in 1/N), which accumulates over the undamped run: "
        "responses.chain.*.max_error_vs_n_link_model separates it.",
        "Material data are typical catalogue values (slung_mj/studies/vibration/theory.py MATERIALS), not one product.",
    ]
    files: list[str] = []
    if out_dir is not None:
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        log(f"writing {out_dir}")
        tables = {
            "table1.csv": out["table1"], "seed_formula_notes.csv": out["seed_formula_notes"],
            "responses.csv": [{"sling": kd, "case": cn, **e} for kd, es in out["responses"].items()
                              for cn, e in es.items()],
            "equivalent_mass.csv": out["equivalent_mass"]["rows"], "chain_axial_convergence.csv": conv_rows,
            "chain_transverse_modes.csv": out["chain_transverse"]["rows"], "materials.csv": out["materials"],
            "two_dof.csv": out["two_dof"]}
        for name, rows in tables.items():
            _write_csv(out_dir / name, rows)
        files += list(tables)
        files += _plots(out_dir, resp_plot["runs"], resp_plot["seed_run"], resp_plot["seed_lin"],
                        out["equivalent_mass"]["rows"], conv_rows, out["chain_transverse"]["rows"], two_runs, p, n,
                        submit=jobs.submit)
        files.append("vibration.json")
    out["files"] = files
    out["wall_s"] = time.perf_counter() - t_all
    out["summary"] = _summary(out, n)
    first = ("summary", "omega_n", "omega_d", "static_deflection", "max_errors")
    out = _jsonable({**{key: out[key] for key in first}, **{key: v for key, v in out.items() if key not in first}})
    if out_dir is not None:
        write_atomic(out_dir / "vibration.json", dumps(out, indent=1).encode())
    return out
