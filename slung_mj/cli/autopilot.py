"""the autopilot: design its gain schedule and report it

autopilot design: trim and linearise the helicopter with its load at each speed of autopilot.schedule_speeds,
design the LQR gains, and print the closed-loop eigenvalues with their names, each loop's gain and phase margins
(broken at the actuator) and the pendulum's damping ratio; writes the schedule (also cached for runs) and its
plots.
"""
from __future__ import annotations

import sys

from ..files import dumps
from .options import add_airframe, add_command, add_json, add_out, add_set, assignments


def register(sub) -> None:
    apd = add_command(sub, "autopilot", __doc__, execute)
    apd_sub = apd.add_subparsers(dest="autopilot_command", required=True, metavar="design")
    ad = apd_sub.add_parser("design", help="design the gain schedule and print the design report")
    add_airframe(ad)
    add_set(ad, "the default configuration carries the default load (500 kg point on a 15 m elastic sling)")
    add_out(ad, "design")
    add_json(ad, "the report")


def execute(args) -> int:
    from ..config import make_config, override
    from ..control.autopilot import report as rep
    from ..control.autopilot.law import variant_for
    from ..control.autopilot.schedule import cache_dir, cache_path, design_schedule, save
    from ..runs.runner import new_run_folder

    cache_dir()  # a bad SLUNG_MJ_CACHE is refused now, not after the design (minutes) when it is cached
    cfg = override(make_config("bo105"), ["controller=autopilot", *assignments(args)])
    sched = design_schedule(cfg)
    cached = None
    try:
        cached = save(sched, cache_path(cfg))
    except OSError as exc:
        print(f"slung-mj: note: schedule not cached ({exc})", file=sys.stderr)
    folder = new_run_folder(args.out, f"autopilot-{cfg.airframe.name}")
    save(sched, folder / "schedule.json")
    variant = variant_for(cfg)
    plots = rep.plot(sched, folder, variant)
    out = rep.report(sched, variant)
    out["folder"] = str(folder)
    out["files"] = [str(folder / "schedule.json"), *map(str, plots)]
    out["cache"] = str(cached) if cached else None
    if args.json:
        print(dumps(out, indent=1))
    else:
        print(rep.table(out))
        print(f"  written: {folder}" + (f"; cached as {cached}" if cached else ""))
    return 0
