"""run a scenario over a grid, Latin-hypercube samples or seeds

Run SCENARIO once per case (grid points crossed with samples), serially, on a local process pool (--workers) or a
Dask cluster (--scheduler); each case writes OUT/case-NNNN/, and OUT/sweep.csv and OUT/sweep.parquet collect every
case in input order with its status, reason and metrics, and OUT/sweep.json and OUT/case-NNNN/case.json record the
sweep and each case (the SHA-256 of its resolved configuration). The cases are counted, and each grid value checked
against its field's range, before anything runs. An --out that is not empty needs --resume or --extend.
"""
from __future__ import annotations

import contextlib
from pathlib import Path

from ..config import ConfigError
from ..files import dumps
from ..runs.status import EXIT_FAILED
from .options import add_command, add_json, add_out, add_progress, add_set, progress, quantity


def register(sub) -> None:
    sw = add_command(sub, "sweep", __doc__, execute)
    sw.add_argument("scenario", help="a scenario name (slung-mj list)")
    sw.add_argument("--grid", action="append", default=[], metavar="KEY=START:STOP:COUNT",
                    help="a grid axis (repeatable; all combinations), e.g. load.mass=200kg:800kg:4, seed=0:9; "
                         "values in SI or with a unit suffix")
    sw.add_argument("--sample", action="append", default=[], metavar="KEY=LOW:HIGH",
                    help="a range for Latin-hypercube sampling (repeatable), e.g. sling.length=10m:20m; values in "
                         "SI or with a unit suffix")
    sw.add_argument("--samples", type=int, default=0, help="number of Latin-hypercube samples")
    sw.add_argument("--seed", type=int, default=0, help="seed of the Latin hypercube")
    sw.add_argument("--duration", type=quantity("time"), default=None,
                    help="sim time per case, e.g. 60s (a bare number is s; default the scenario's)")
    add_set(sw, "applied to every case")
    par = sw.add_mutually_exclusive_group()
    par.add_argument("--workers", type=int, default=None, help="local worker processes")
    par.add_argument("--scheduler", default=None, metavar="ADDRESS",
                     help="a Dask scheduler, e.g. tcp://host:8786 (connected to before anything is written; exit 2 "
                          "if none answers within 8 s)")
    add_out(sw, "sweep", itself="runs/sweep-SCENARIO-TIME")
    sw.add_argument("--resume", action="store_true",
                    help="finish the sweep in --out: it must be this sweep, case for case (scenario, grid, samples, "
                         "--set, --duration); a case is kept if its case.json and run show it finished ok with the "
                         "same resolved configuration (SHA-256), seed, duration and slung-mj version, and is run "
                         "again otherwise. A folder holding another sweep is refused (exit 2)")
    sw.add_argument("--extend", action="store_true",
                    help="add this sweep's cases to the sweep in --out (same scenario, --set and --duration): the "
                         "cases it lacks are numbered after its own, a case setting the same values as one there "
                         "is that case, and sweep.csv lists them all (a key a case does not set shows its "
                         "configured value); held cases are kept or run again as with --resume. To finish an "
                         "interrupted --extend, run it again with --extend")
    sw.add_argument("--max-cases", type=int, default=None, metavar="N",
                    help="refuse a sweep of more than N cases before building any (default 10000; N at most "
                         "100000)")
    add_json(sw, "the table")
    add_progress(sw)


def execute(args) -> int:
    from ..runs import scenario as scn
    from ..runs.runner import new_run_folder, scenario_config
    from ..runs.sweep import MAX_CASES, connect_scheduler, make_cases, plan_sweep

    # everything is checked (the cases counted and their values, the folder, the scheduler) before any folder
    # is made, so that bad input leaves nothing behind
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers = {args.workers}: at least 1")
    if (args.resume or args.extend) and args.out is None:
        raise ConfigError(f"{'--extend' if args.extend else '--resume'}: name the sweep folder with --out")
    sc = scn.get(args.scenario)
    cfg = scenario_config(sc, args.assignments)
    cases = make_cases(cfg, args.grid, args.sample, args.samples, args.seed,
                       max_cases=MAX_CASES if args.max_cases is None else args.max_cases)

    def plan(out):
        return plan_sweep(sc.name, cases, Path(out), duration=args.duration, sets=args.assignments,
                          resume=args.resume, extend=args.extend)

    p = plan(args.out) if args.out is not None else None
    client = connect_scheduler(args.scheduler) if args.scheduler else None
    try:
        if p is None:
            p = plan(new_run_folder(Path("runs"), f"sweep-{sc.name}"))
        rows = _run_cases(p, sc.name, args, client)
    finally:
        if client is not None:
            client.close()
    if args.json:
        print(dumps(rows, indent=1))
    else:
        _print_table(sc.name, p, rows, args)
    return 0 if all(r["status"] == "ok" for r in rows) else EXIT_FAILED


def _run_cases(p, name: str, args, client) -> list[dict]:
    """Run the plan's cases still to do, with a progress bar if asked for; the rows of every case."""
    from ..runs.sweep import execute as execute_plan

    bar = None
    if progress(args):
        with contextlib.suppress(ImportError):
            from tqdm import tqdm

            bar = tqdm(total=len(p.todo), unit="case", desc=name)
    rows = execute_plan(p, workers=args.workers, client=client, progress=bar.update if bar else None)
    if bar:
        bar.close()
    return rows


def _print_table(name: str, p, rows: list[dict], args) -> None:
    ok = sum(r["status"] == "ok" for r in rows)
    if args.resume or args.extend:  # say what was kept and what was run
        added = f" ({p.added} added to the {p.held} there)" if p.added and p.held else ""
        done = f"{len(rows)} case{'s' * (len(rows) != 1)}{added}: {len(p.kept)} kept as finished, " \
               f"{len(p.todo)} run"
    else:
        done = f"{len(rows)} case{'s' * (len(rows) != 1)}"
    print(f"sweep {name}: {done}; {ok} ok; table {p.out / 'sweep.csv'}")
    for r in rows:
        if r["status"] != "ok":
            print(f"  case {r['case']}: {r['status']}: {r['reason']}")
