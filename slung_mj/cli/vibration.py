"""the sling vibration study (axial vibration of the sling)

Reproduce Table 1 and the four responses of 'Mathematical modeling and vibrational analysis of helicopter
sling-load mechanism' analytically and in MuJoCo (tendon and chain slings), with the equivalent-mass, chain-mode,
material and two-DOF extensions.
"""
from __future__ import annotations

from ..config import ConfigError
from ..files import dumps
from .options import add_command, add_json, add_out, add_progress, progress


def register(sub) -> None:
    vb = add_command(sub, "vibration", __doc__, execute)
    add_out(vb, "study")
    add_json(vb, "the results")
    add_progress(vb)
    vb.add_argument("--workers", type=int, default=None,
                    help="processes for the simulated runs (default: the machine's cores; 1: one after the other "
                         "in this process); the numbers do not depend on it")


def execute(args) -> int:
    from ..runs.runner import study_folder
    from ..studies.vibration import run_study

    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers = {args.workers}: at least 1")
    with study_folder(args.out, "vibration") as folder:  # no empty folder is left by an interrupted study
        r = run_study(folder, progress=progress(args), workers=args.workers)
    if args.json:
        keys = ("summary", "omega_n", "omega_d", "static_deflection", "max_errors", "files")
        # "folder" as in run and stability; "out_dir", its first name, kept for scripts that read it
        print(dumps({k: r[k] for k in keys if k in r} | {"folder": str(folder), "out_dir": str(folder)},
                    indent=1, default=float))
    else:
        print(r.get("summary", "vibration study done"))
        print(f"written: {folder}")
    return 0
