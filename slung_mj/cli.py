"""Command line: ``slung-mj list | run`` (thin: parses, calls the API, prints).

Exit status: 0 ok; 1 the run ended abnormally (diverged, crashed, upset) or an
unexpected error; 2 bad input (the message names the field); 130 interrupted.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from .config import ConfigError
from .units import UnitError, parse_quantity


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # exit 2 with a one-line message, like every other bad input
        self.print_usage(sys.stderr)
        print(f"slung-mj: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def _duration(text: str) -> float:
    try:
        value = parse_quantity(text, "time")
    except UnitError as exc:
        raise argparse.ArgumentTypeError(f"--duration: {exc}") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"--duration {text!r}: must be a positive time (e.g. 60, 60s, 2min)")
    return value


def _rate(text: str) -> float:
    try:
        value = float(text.removesuffix("Hz"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a rate in Hz") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a positive rate in Hz")
    return value


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="slung-mj", description="Helicopter with an external slung load in MuJoCo.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub.add_parser("list", help="list the scenarios, one line each", description="List the scenarios, one line each.")
    r = sub.add_parser("run", help="run a scenario headless", description=(
        "Run a scenario headless and write a new run folder with the trajectory (CSV, NPZ) and summary.json. "
        "Values take SI or unit suffixes: kt, ft, lb, m, kg, deg, s."))
    r.add_argument("scenario", nargs="?", default="hover", help="scenario name (default: hover); see 'slung-mj list'")
    r.add_argument("--airframe", default=None, metavar="NAME_OR_TOML",
                   help="bo105, lynx, puma, or the path of an airframe .toml file with the same schema")
    r.add_argument("--out", type=Path, default=Path("runs"), help="parent folder for the run folder (default: runs)")
    r.add_argument("--duration", type=_duration, default=None, help="sim time, e.g. 60 or 2min (default: the scenario's)")
    r.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                   help="override a configuration field by dotted name, e.g. --set load.mass=900kg "
                        "--set sling.kind=chain --set airframe=lynx (repeatable)")
    r.add_argument("--log-rate", type=_rate, default=50.0, help="record rate in Hz (default 50)")
    r.add_argument("--control-rate", type=_rate, default=100.0, help="controller rate in Hz (default 100)")
    r.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    r.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar (default: when stderr is a terminal)")
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return _dispatch(args)
    except (ConfigError, UnitError) as exc:
        print(f"slung-mj: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("slung-mj: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # a readable reason, not a traceback; --debug-style detail via SLUNG_MJ_DEBUG
        import os

        if os.environ.get("SLUNG_MJ_DEBUG"):
            raise
        print(f"slung-mj: failed: {type(exc).__name__}: {exc} (set SLUNG_MJ_DEBUG=1 for the traceback)",
              file=sys.stderr)
        return 1


def _dispatch(args) -> int:
    from . import scenario as scn

    if args.command == "list":
        for name, sc in scn.available().items():
            print(f"{name:12s} {sc.description}")
        return 0
    if args.command == "run":
        from .runner import run_scenario

        sc = scn.get(args.scenario)
        assignments = ([f"airframe={args.airframe}"] if args.airframe else []) + args.assignments
        res = run_scenario(sc, assignments=assignments, duration=args.duration, out=args.out,
                           log_rate=args.log_rate, control_rate=args.control_rate, progress=args.progress)
        s = res.summary
        if args.json:
            keys = ("scenario", "status", "reason", "sim_time", "wall_time", "realtime_factor", "max_cable_angle_deg",
                    "max_tension_N", "static_tension_N", "airframe", "sling", "load", "folder", "files", "trim")
            print(json.dumps({k: s.get(k) for k in keys}, indent=2))
        else:
            print(f"{sc.name}: {s['status']} ({s['reason']}); {s['sim_time']:.1f} s sim in {s['wall_time']:.1f} s wall "
                  f"({s['realtime_factor']:.1f}x real time)")
            print(f"  max cable angle {s['max_cable_angle_deg']:.2f} deg, max tension {s['max_tension_N']:.0f} N "
                  f"(static {s['static_tension_N']:.0f} N)")
            print(f"  written: {s.get('folder')}")
        return {"ok": 0, "interrupted": 130}.get(res.status, 1)
    raise AssertionError(args.command)


if __name__ == "__main__":
    sys.exit(main())
