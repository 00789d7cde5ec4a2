"""Axial ("bounce") and transverse vibration of the sling, after the vibration seed paper.

The seed ("Mathematical modeling and vibrational analysis of helicopter sling-load mechanism",
sec. 4, Table 1, eqs. 1-4) models the load on a steel cable as a single-degree-of-freedom
spring-mass-damper, ``m_eq x'' + c x' + k x = F(t)``, with ``k = EA / L`` and
``m_eq = M + (33/140) m``, and gives four responses: undamped free, damped free, damped under a
harmonic force and damped under a step force.  This package

1. reproduces Table 1 (:func:`table1`);
2. writes the four responses in their textbook forms (:func:`free_response`,
   :func:`harmonic_response`, :func:`step_response`; the seed's printed amplitude and phase
   formulas are checked in :func:`seed_formula_notes`) and compares them with MuJoCo runs of a
   load on the ``elastic`` (massless tendon) and ``chain`` (distributed mass) slings with the hook
   fixed, in the taut regime (a rope cannot push; the seed's x0 = 0.25 m would make it slack);
3. checks the equivalent mass against the continuum fixed-free rod with a tip mass
   (``beta tan beta = m / M``), Rayleigh's ``M + m/3`` and the chain sling as N grows;
4. compares the chain's transverse modes (pendulum and string modes) with the hanging chain with a
   tip mass (Bessel functions), the taut string with a tip mass and an N-link pendulum model;
5. tabulates two sling materials (steel wire rope, HMPE fibre rope), two sizes each;
6. checks the helicopter-heave / load-bounce two-degree-of-freedom system.

:func:`run_study` does all of it and returns a JSON-serialisable dict; with ``out_dir`` it also
writes CSV tables, ``vibration.json`` and PNG plots.

Modules: :mod:`.theory` (the analytic models; no MuJoCo), :mod:`.rigs` (the MuJoCo rigs and the
simulated measurements), :mod:`.study` (:func:`run_study` and its stages, the CSV/JSON output) and
:mod:`.plots` (the figures; matplotlib is imported there only).  Every public name is re-exported
here: ``from slung_mj.studies.vibration import X``.

Conventions: SI units throughout.  ``x`` is the load's displacement DOWNWARD from its static
equilibrium on the sling (extra stretch) [m]; forces on the load are positive downward [N].
MuJoCo's world is z-up, so ``x = z_eq - z`` and a downward force is ``xfrc_applied[..., 2] = -F``.
"""
from __future__ import annotations

from .rigs import (
                   chain_transverse_linearized,
                   chain_transverse_measured,
                   displace_load,
                   fit_damped_oscillation,
                   make_rig,
                   measure_bounce_omega,
                   simulate_case,
                   simulate_load,
                   simulate_two_dof,
)
from .study import run_study
from .theory import (
                   CASES,
                   MATERIALS,
                   SDOF,
                   SEED,
                   SEED_TABLE1_PRINTED,
                   Case,
                   G,
                   SeedParameters,
                   analytic_model,
                   capsule_inertia,
                   case_force,
                   case_response,
                   chain_axial_omega,
                   chain_planar_modes,
                   compound_pendulum_omega,
                   equivalent_mass_continuum,
                   equivalent_mass_rayleigh,
                   free_response,
                   hanging_chain_omega,
                   harmonic_amplitude_phase,
                   harmonic_response,
                   materials_table,
                   rod_tip_mass_omega,
                   rod_tip_mass_roots,
                   seed_cases,
                   seed_formula_notes,
                   seed_step_response,
                   slack_check,
                   step_response,
                   table1,
                   taut_string_omega,
                   two_dof_heave,
)

__all__ = [
    # theory
    "G", "SeedParameters", "SEED", "SEED_TABLE1_PRINTED", "table1", "SDOF", "free_response",
    "harmonic_amplitude_phase", "harmonic_response", "step_response", "seed_step_response", "seed_formula_notes",
    "rod_tip_mass_roots", "rod_tip_mass_omega", "equivalent_mass_continuum", "equivalent_mass_rayleigh",
    "chain_axial_omega", "hanging_chain_omega", "taut_string_omega", "compound_pendulum_omega", "capsule_inertia",
    "chain_planar_modes", "CASES", "Case", "seed_cases", "case_response", "case_force", "slack_check",
    "analytic_model", "MATERIALS", "materials_table", "two_dof_heave",
    # rigs
    "make_rig", "displace_load", "simulate_load", "fit_damped_oscillation", "measure_bounce_omega",
    "simulate_case", "chain_transverse_linearized", "chain_transverse_measured", "simulate_two_dof",
    # study
    "run_study",
]
