"""Command line: ``slung-mj list | run | replay | render | trim | linearize | stability | validate | vibration |
autopilot design``.

Thin: it parses the arguments, calls the Python API and prints (a table, or JSON with ``--json``).

Exit status: 0 ok; 1 the run ended abnormally (diverged, crashed, upset) or an unexpected error;
2 bad input (the message names the option or field); 130 interrupted (files written so far are closed
properly and kept).

MuJoCo chooses its OpenGL backend when it is first imported, so this module sets ``MUJOCO_GL``
(``osmesa`` unless ``--gl egl`` or the environment says otherwise) before importing anything that
imports mujoco, whenever a command renders; for the others it sets ``disable`` (unless the environment says
otherwise), so that mujoco loads no OpenGL library at all.
"""
from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import signal
import sys
from pathlib import Path

from .config import ConfigError
from .files import dumps
from .runs.status import EXIT_BAD_INPUT, EXIT_FAILED, RunStatus
from .units import UnitError, parse_quantity


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse takes "-2000ft/min" or "-5deg" for an option, since only plain numbers count as negative
        # numbers; no option of ours starts with a digit, so any "-<digit>..." is a value (a descent, a left turn)
        self._negative_number_matcher = re.compile(r"^-\.?\d")

    def error(self, message):  # exit 2 with a one-line message, like every other bad input
        self.print_usage(sys.stderr)
        print(f"slung-mj: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def _folder(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty folder name (give a path, e.g. runs)")
    return Path(text)


def _nonempty(text: str) -> str:
    if not text.strip():
        raise argparse.ArgumentTypeError("empty (give a name: bo105, lynx, puma, or a .toml file)")
    return text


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


def _quantity(dim: str):
    def parse(text: str) -> float:
        try:
            v = parse_quantity(text, dim)
        except UnitError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{text!r}: must be finite")
        return v

    return parse


def _new_file(*suffixes: str):
    """An output path that does not exist yet, in a folder that does, with one of ``suffixes``."""

    def parse(text: str) -> Path:
        path = Path(text)
        if path.suffix not in suffixes:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a {' or '.join(suffixes)} file name")
        if path.exists():
            raise argparse.ArgumentTypeError(f"{text!r} exists: slung-mj never overwrites a file")
        if not path.parent.is_dir():
            raise argparse.ArgumentTypeError(f"{text!r}: the folder {str(path.parent)!r} does not exist")
        return path

    return parse


def _ip_address(text: str) -> str:
    import ipaddress

    try:
        return str(ipaddress.ip_address(text.strip()))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: not an IP address (e.g. 127.0.0.1, or 0.0.0.0 for every "
                                         "interface)") from None


def _size(text: str):
    from .io.video import VideoError, parse_size

    try:
        return parse_size(text)
    except VideoError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _video_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--size", type=_size, default=(1280, 720), metavar="WxH",
                   help="video size, even, up to 1920x1080 (default 1280x720)")
    p.add_argument("--camera", choices=("chase", "side", "ground"), default="chase",
                   help="camera preset (default chase)")
    p.add_argument("--gl", choices=("osmesa", "egl"), default=None,
                   help="offscreen OpenGL backend (default: $MUJOCO_GL, else osmesa)")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="slung-mj", description="Helicopter with an external slung load in MuJoCo.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub.add_parser("list", help="list the scenarios, one line each", description="List the scenarios, one line each.")
    r = sub.add_parser("run", help="run a scenario headless", description=(
        "Run a scenario headless and write a new run folder: trajectory.mcap (Foxglove), trajectory.rrd (Rerun), "
        "trajectory.csv (streamed), trajectory.npz, config.json and summary.json. "
        "Values take SI or unit suffixes: kt, ft, lb, m, kg, deg, s."))
    r.add_argument("scenario", nargs="?", default="hover", help="scenario name (default: hover); see 'slung-mj list'")
    r.add_argument("--airframe", type=_nonempty, default=None, metavar="NAME_OR_TOML",
                   help="bo105, lynx, puma, or the path of an airframe .toml file with the same schema")
    r.add_argument("--out", type=_folder, default=Path("runs"), help="parent folder for the run folder (default: runs)")
    r.add_argument("--duration", type=_duration, default=None,
                   help="sim time, e.g. 60 or 2min (default: the scenario's)")
    r.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                   help="override a configuration field by dotted name, e.g. --set load.mass=900kg "
                        "--set sling.kind=chain --set airframe=lynx (repeatable)")
    r.add_argument("--log-rate", type=_rate, default=50.0, help="record rate in Hz (default 50)")
    r.add_argument("--control-rate", type=_rate, default=100.0, help="controller rate in Hz (default 100)")
    r.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    r.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar (default: when stderr is a terminal)")
    r.add_argument("--no-mcap", action="store_true", help="do not write trajectory.mcap")
    r.add_argument("--no-rrd", action="store_true", help="do not write trajectory.rrd")
    r.add_argument("--mcap-precision", choices=("float32", "float64"), default="float32",
                   help="numbers of the MCAP's record channels: float32 (default; about 7 significant digits, "
                        "half the file) or float64 (exact); the time and /mujoco/qpos are always float64, and "
                        "the CSV and NPZ always exact")
    r.add_argument("--mp4", action="store_true", help="render video.mp4 while running (offscreen)")
    r.add_argument("--spawn", action="store_true", help="stream to a newly started Rerun viewer")
    r.add_argument("--connect", nargs="?", const="rerun+http://127.0.0.1:9876/proxy", default=None, metavar="URL",
                   help="stream to a running Rerun viewer (default URL rerun+http://127.0.0.1:9876/proxy)")
    _video_args(r)
    rp = sub.add_parser("replay", help="open a run's Rerun recording, or convert an MCAP to one", description=(
        "Open a run (folder, .rrd or .mcap written by slung-mj) in the Rerun viewer; an MCAP is converted to a "
        "Rerun recording first. --save writes the recording instead, for headless use."))
    rp.add_argument("source", type=Path, metavar="RUN_OR_FILE")
    rp.add_argument("--save", type=_new_file(".rrd"), default=None, metavar="OUT.rrd",
                    help="write the recording here, no viewer")
    rp.add_argument("--bind", type=_ip_address, default=None, metavar="ADDRESS",
                    help="the IP address the viewer's server listens on (default 127.0.0.1, this machine only; "
                         "0.0.0.0 or :: serves the recording to every network interface)")
    def flight(pp, study=False):
        pp.add_argument("--airframe", type=_nonempty, default=None, metavar="NAME_OR_TOML",
                        help="bo105 (default), lynx, puma or a .toml")
        pp.add_argument("--speed", type=_quantity("speed"), default=0.0, help="airspeed, e.g. 60kt (default 0: hover)")
        if not study:
            pp.add_argument("--climb", type=_quantity("speed"), default=0.0, help="climb rate, e.g. 500ft/min (up +)")
            pp.add_argument("--sideslip", type=_quantity("angle"), default=0.0, help="sideslip, e.g. 5deg")
            pp.add_argument("--turn-rate", type=_quantity("rate"), default=0.0,
                            help="coordinated turn rate, e.g. 3deg/s")
        pp.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                        help="configuration override (repeatable), e.g. --set load.mass=500kg; "
                             "the default configuration has no load (load.kind=none)")
        pp.add_argument("--json", action="store_true", help="print JSON on stdout")

    t = sub.add_parser("trim", help="trim steady flight and print the controls and attitude", description=(
        "Trim steady straight or turning flight. JSON keys: theta_0, theta_1s, theta_1c, theta_0t, phi, theta "
        "[rad], power [W], airspeed [m/s], and more."))
    flight(t)
    lz = sub.add_parser("linearize", help="continuous-time A, B at a trim point, with modes", description=(
        "Linearise the full nonlinear model about a trim point. --model helicopter: 9 states [u w q theta v p phi "
        "r psi]; slung: 13 states with the cable angles and rates (rigid sling, point load); full: the MuJoCo "
        "state (elastic or chain slings)."))
    flight(lz)
    lz.add_argument("--model", choices=("helicopter", "slung", "full"), default=None,
                    help="state set (default: helicopter without a load, slung for a rigid point load, else full)")
    lz.add_argument("--freeze-rotor", action="store_true", help="hold the rotor and airframe loads at trim")
    lz.add_argument("--freeze-load", action="store_true", help="carry the load rigidly (model helicopter)")
    lz.add_argument("--derivatives", action="store_true", help="print the Padfield-style derivative table")
    lz.add_argument("--save", type=_new_file(".npz", ".json"), default=None, metavar="FILE.npz|FILE.json",
                    help="export the model")
    st = sub.add_parser("stability", help="root loci of a named study or an ad-hoc sweep", description=(
        "Trim and linearise a series of configurations and write root loci (PNG), pole tables (CSV, JSON) and "
        "the trend of the least-stable mode. Studies: thanapalan-mass, thanapalan-length, halas-hook, "
        "halas-length; or --sweep key=start:stop:count."))
    st.add_argument("study", nargs="?", default=None, help="named study")
    st.add_argument("--sweep", default=None, metavar="KEY=START:STOP:COUNT",
                    help="ad-hoc sweep, e.g. load.mass=200:1000:9")
    st.add_argument("--model", choices=("slung", "full"), default="slung", help="state set (default slung)")
    st.add_argument("--decoupled", action="store_true",
                    help="the modes of the longitudinal and lateral sub-models separately, as Thanapalan and "
                         "Zhang linearise them (named studies, 13-state model)")
    st.add_argument("--out", type=_folder, default=Path("runs"), help="parent folder of the study folder")
    st.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None)
    flight(st, study=True)
    va = sub.add_parser("validate", help="derivatives, trim and modes against Padfield's Bo105, Lynx, Puma",
                        description="Compare the linearisation with Padfield's Helisim models in hover and at 20, "
                                    "60 and 120 kt (Padfield, Helicopter Flight Dynamics, 2nd ed., 2007): every "
                                    "large A and B element (Bo105 within 10 %, Lynx and Puma 20 %), the modes "
                                    "(period or time constant 10 % and damping ratio 0.02 for the Bo105; 20 % "
                                    "and 0.05 for the others), the trim attitudes.  The model is set up as "
                                    "Helisim is (induced-power factor 1, no compressibility, blade-element "
                                    "profile power, no hub drag).")
    va.add_argument("--json", action="store_true", help="print JSON on stdout")
    va.add_argument("--airframe", choices=("bo105", "lynx", "puma"), action="append", default=None,
                    help="check only this aircraft (repeatable; default all three)")
    va.add_argument("--speed", type=int, choices=(0, 20, 60, 120), action="append", default=None, metavar="KT",
                    help="check only this tabulated speed in knots: 0, 20, 60 or 120 (repeatable; default all)")
    va.add_argument("--plots", type=_folder, default=None, metavar="DIR",
                    help="also write the charts trim_vs_airspeed.png and eigenvalues_vs_padfield.png into DIR "
                         "(the README's come from --plots docs)")
    va.add_argument("--strict", action="store_true", help="exit 1 if any check misses its tolerance")
    vb = sub.add_parser("vibration", help="the sling vibration study (axial vibration of the sling)", description=(
        "Reproduce Table 1 and the four responses of 'Mathematical modeling and vibrational analysis of "
        "helicopter sling-load mechanism' analytically and in MuJoCo (tendon and chain slings), with the "
        "equivalent-mass, chain-mode, material and two-DOF extensions."))
    vb.add_argument("--out", type=_folder, default=Path("runs"), help="parent folder of the study folder")
    vb.add_argument("--json", action="store_true", help="print the results as JSON")
    vb.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None)
    vb.add_argument("--workers", type=int, default=None,
                    help="processes for the simulated runs (default: the machine's cores; 1: one after the other "
                         "in this process); the numbers do not depend on it")
    apd = sub.add_parser("autopilot", help="the autopilot: design its gain schedule and report it",
                         description="autopilot design: trim and linearise the helicopter with its load at each "
                                     "speed of autopilot.schedule_speeds, design the LQR gains, and print the "
                                     "closed-loop eigenvalues with their names, each loop's gain and phase margins "
                                     "(broken at the actuator) and the pendulum's damping ratio; writes the "
                                     "schedule (also cached for runs) and its plots.")
    apd_sub = apd.add_subparsers(dest="autopilot_command", required=True, metavar="design")
    ad = apd_sub.add_parser("design", help="design the gain schedule and print the design report")
    ad.add_argument("--airframe", type=_nonempty, default=None, metavar="NAME_OR_TOML",
                    help="bo105 (default), lynx, puma or a .toml")
    ad.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                    help="configuration override (repeatable); the default configuration carries the default "
                         "load (500 kg point on a 15 m elastic sling)")
    ad.add_argument("--out", type=_folder, default=Path("runs"), help="parent folder of the design folder")
    ad.add_argument("--json", action="store_true", help="print the report as JSON on stdout")
    sw = sub.add_parser("sweep", help="run a scenario over a grid, Latin-hypercube samples or seeds",
                        description="Run SCENARIO once per case (grid points crossed with samples), serially, on "
                                    "a local process pool (--workers) or a Dask cluster (--scheduler); each case "
                                    "writes OUT/case-NNNN/, and OUT/sweep.csv and OUT/sweep.parquet collect every "
                                    "case in input order with its status, reason and metrics, and OUT/sweep.json "
                                    "and OUT/case-NNNN/case.json record the sweep and each case (the SHA-256 of its "
                                    "resolved configuration). The cases are counted, and each grid value checked "
                                    "against its field's range, before anything runs. An --out that is not empty "
                                    "needs --resume or --extend.")
    sw.add_argument("scenario", help="a scenario name (slung-mj list)")
    sw.add_argument("--grid", action="append", default=[], metavar="KEY=START:STOP:COUNT",
                    help="a grid axis (repeatable; all combinations), e.g. load.mass=200kg:800kg:4, seed=0:9")
    sw.add_argument("--sample", action="append", default=[], metavar="KEY=LOW:HIGH",
                    help="a range for Latin-hypercube sampling (repeatable)")
    sw.add_argument("--samples", type=int, default=0, help="number of Latin-hypercube samples")
    sw.add_argument("--seed", type=int, default=0, help="seed of the Latin hypercube")
    sw.add_argument("--duration", type=_quantity("time"), default=None, help="sim time per case (default the "
                                                                             "scenario's)")
    sw.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                    help="configuration override for every case (repeatable)")
    par = sw.add_mutually_exclusive_group()
    par.add_argument("--workers", type=int, default=None, help="local worker processes")
    par.add_argument("--scheduler", default=None, metavar="ADDRESS",
                     help="a Dask scheduler, e.g. tcp://host:8786 (connected to before anything is written; exit 2 "
                          "if none answers within 8 s)")
    sw.add_argument("--out", type=_folder, default=None, help="the sweep folder (default runs/sweep-SCENARIO-TIME)")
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
    sw.add_argument("--json", action="store_true", help="print the table as JSON")
    sw.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None)
    bn = sub.add_parser("bench", help="the benchmark suite: speed ratios measured in one process",
                        description="Step cost against a bare mj_step, the default run with and without logs, the "
                                    "chain sling against N, start-up, trim and linearisation (medians and ratios, "
                                    "with the machine).")
    bn.add_argument("--quick", action="store_true", help="fewer steps and repeats, no vibration study (CI)")
    bn.add_argument("--json", action="store_true", help="print JSON on stdout")
    bn.add_argument("--plots", type=_folder, default=None, metavar="DIR", help="write chain_scaling.png here")
    rd = sub.add_parser("render", help="render a run's log to MP4 without re-simulating", description=(
        "Render the recorded states of a run (folder or .mcap) to an MP4 (H.264, yuv420p, 30 fps)."))
    rd.add_argument("source", type=Path, metavar="RUN_OR_MCAP")
    rd.add_argument("-o", "--output", type=_new_file(".mp4"), required=True, metavar="OUT.mp4")
    rd.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None)
    _video_args(rd)
    return p


def _set_gl(args, render: bool) -> None:
    """MUJOCO_GL for mujoco's first import: --gl, else the environment's (checked: mujoco refuses an unknown
    backend only when first imported, with a traceback), else osmesa to render and disable otherwise; written
    back normalised, as mujoco reads it."""
    from .env import mujoco_gl

    if render and getattr(args, "gl", None):
        os.environ["MUJOCO_GL"] = args.gl
    os.environ["MUJOCO_GL"] = mujoco_gl(render) or ("osmesa" if render else "disable")
    if os.environ["MUJOCO_GL"] == "osmesa":
        os.environ.setdefault("PYOPENGL_PLATFORM", "osmesa")


#: the signal (SIGTERM or SIGHUP) that ended the command, if one did
_TERMINATED: int | None = None
#: the signals that end a command as Ctrl-C does, with exit status 128 + the signal's number (a closed terminal
#: sends SIGHUP)
TERMINATING = (signal.SIGTERM, signal.SIGHUP)


def _sigterm(signum, frame):  # a terminated run closes its logs like an interrupted one, then exits 128 + signum
    global _TERMINATED
    _TERMINATED = signum
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (SIGTERM: 143, as 128 + 15, its files closed)."""
    code = _main(argv)
    return 128 + _TERMINATED if _TERMINATED else code


def _main(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    with contextlib.suppress(ValueError):  # not the main thread: no signal handler
        for sig in TERMINATING:
            signal.signal(sig, _sigterm)
    try:
        # nothing but render and run --mp4 renders: the others need no OpenGL library loaded (glfw: 40-70 ms
        # of the start-up)
        _set_gl(args, args.command == "render" or (args.command == "run" and args.mp4))
        return _dispatch(args)
    except (ConfigError, UnitError, FileExistsError, FileNotFoundError) as exc:
        print(f"slung-mj: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("slung-mj: interrupted", file=sys.stderr)
        return RunStatus.INTERRUPTED.exit_code
    except BrokenPipeError:  # e.g. piped into head: not an error of ours
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as exc:  # a readable reason, not a traceback
        from .io.errors import ViewerError
        from .io.video import VideoError

        if isinstance(exc, (VideoError, ViewerError)):
            print(f"slung-mj: error: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
        if os.environ.get("SLUNG_MJ_DEBUG"):
            raise
        print(f"slung-mj: failed: {type(exc).__name__}: {exc} (set SLUNG_MJ_DEBUG=1 for the traceback)",
              file=sys.stderr)
        return EXIT_FAILED


def _progress(args) -> bool:
    return sys.stderr.isatty() if args.progress is None else args.progress


def _assignments(args) -> list[str]:
    """--airframe and --set as one list of configuration assignments."""
    return ([f"airframe={args.airframe}"] if args.airframe else []) + args.assignments


def _cmd_list(args) -> int:
    from .runs import scenario

    found = scenario.available()
    width = max(map(len, found), default=0)
    for name, sc in found.items():
        print(f"{name:{width}s}  {sc.description}")
    return 0


def _cmd_run(args) -> int:
    from .io import writer

    if not args.no_rrd:  # the Rerun sink reads it too, but in the writer process: refuse it before that starts
        from .env import rrd_flush_timeout

        rrd_flush_timeout()
    # the log writer process starts now, so that its start overlaps the imports below (mujoco, scipy)
    writer.prestart(writer.preload_for(not args.no_mcap, not args.no_rrd, args.spawn, args.connect))
    from .runs import scenario
    from .runs.runner import Outputs, run_scenario

    sc = scenario.get(args.scenario)
    outputs = Outputs(mcap=not args.no_mcap, mcap_precision=args.mcap_precision, rrd=not args.no_rrd, mp4=args.mp4,
                      mp4_size=args.size, mp4_camera=args.camera, rerun_spawn=args.spawn, rerun_connect=args.connect)
    res = run_scenario(sc, assignments=_assignments(args), duration=args.duration, out=args.out,
                       log_rate=args.log_rate, control_rate=args.control_rate, progress=args.progress,
                       outputs=outputs, keep_arrays=False)  # streamed to the files: memory stays flat
    s = res.summary
    if args.json:
        print(dumps(s, indent=2))  # the whole summary.json
    else:
        print(f"{sc.name}: {s['status']} ({s['reason']}); {s['sim_time']:.1f} s sim in {s['wall_time']:.1f} s wall "
              f"({s['realtime_factor'] or 0.0:.1f}x real time)")
        if s["max_cable_angle_deg"] is not None:
            print(f"  max cable angle {s['max_cable_angle_deg']:.2f} deg, max tension {s['max_tension_N']:.0f} N "
                  f"(static {s['static_tension_N']:.0f} N)")
        if s.get("swing_settling_time_s") is not None and s["max_cable_angle_deg"] is not None:
            err = s.get("position_error_m")
            print(f"  swing settled to 1 deg {s['swing_settling_time_s']:.1f} s after the disturbance"
                  + (f"; position error {err:.2f} m" if err is not None else ""))
        if s["mujoco_warnings"]:
            print("  MuJoCo warnings: " + ", ".join(f"{k} x {n}" for k, n in s["mujoco_warnings"].items()))
        print(f"  written: {s.get('folder')}")
    if s.get("signal") in {sig.name for sig in TERMINATING}:
        return 128 + signal.Signals[s["signal"]]
    return res.status.exit_code


def _cmd_validate(args) -> int:
    from .studies import validation

    airframes = tuple(args.airframe or validation.AIRFRAMES)
    speeds = tuple(args.speed or validation.SPEEDS_KT)
    out = validation.validate(airframes, speeds)
    misses = [c for entry in out for c in entry["checks"] if not c["pass"]]
    if args.json:
        print(dumps(out, indent=1))
    else:
        print(validation.report(out))
        total = sum(len(entry["checks"]) for entry in out)
        print(f"\n{total - len(misses)} of {total} checks pass")
    if args.plots is not None:
        from .studies.validation_plots import write_plots

        for path in write_plots(args.plots, airframes):
            print(f"written: {path}", file=sys.stderr if args.json else sys.stdout)
    return 1 if (args.strict and misses) else 0


def _cmd_vibration(args) -> int:
    from .runs.runner import study_folder
    from .studies.vibration import run_study

    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers = {args.workers}: at least 1")
    with study_folder(args.out, "vibration") as folder:  # no empty folder is left by an interrupted study
        r = run_study(folder, progress=_progress(args), workers=args.workers)
    if args.json:
        keys = ("summary", "omega_n", "omega_d", "static_deflection", "max_errors", "files")
        # "folder" as in run and stability; "out_dir", its first name, kept for scripts that read it
        print(dumps({k: r[k] for k in keys if k in r} | {"folder": str(folder), "out_dir": str(folder)},
                         indent=1, default=float))
    else:
        print(r.get("summary", "vibration study done"))
        print(f"written: {folder}")
    return 0


def _cmd_replay(args) -> int:
    from .runs.replay import rerun_recording

    if args.save is not None and args.bind is not None:
        raise ConfigError("--bind with --save: --save starts no viewer, so nothing listens; give one or the other")
    src = rerun_recording(args.source, args.save)
    if args.save is not None:
        print(f"saved {src}")
        return 0
    from .io import rerun_log

    rerun_log.spawn_viewer(src, bind=args.bind or "127.0.0.1")
    return 0


def _cmd_render(args) -> int:
    from .runs.replay import render_log

    n = render_log(args.source, args.output, size=args.size, camera=args.camera, progress=_progress(args))
    print(f"rendered {n} frames to {args.output}")
    return 0


def _cmd_stability(args) -> int:
    from .analysis.trim import flight_config
    from .runs.runner import study_folder
    from .studies import stability

    if (args.study is None) == (args.sweep is None):
        raise ConfigError("stability: give a study name or --sweep key=start:stop:count (not both); studies: "
                          + ", ".join(stability.STUDIES))
    if args.study is not None:
        study = stability.run_study(args.study, airspeed=args.speed, model=args.model, progress=_progress(args),
                                    decoupled=args.decoupled)
    else:
        study = stability.run_adhoc(flight_config(_assignments(args)), args.sweep, airspeed=args.speed,
                                    model=args.model, progress=_progress(args))
    with study_folder(args.out, study.name) as folder:
        files = stability.write(study, folder)
    if args.json:
        print(dumps(study.to_dict() | {"folder": str(folder), "files": [str(f) for f in files]}, indent=1))
    else:
        print(stability.table(study))
        print(f"written: {folder}")
    return 0


def _condition(args) -> dict:
    return {"airspeed": args.speed, "climb_rate": args.climb, "sideslip": args.sideslip, "turn_rate": args.turn_rate}


def _cmd_trim(args) -> int:
    from .analysis.trim import flight_config, trim_condition
    from .units import kt

    cfg = flight_config(_assignments(args))
    sim, tp = trim_condition(cfg, **_condition(args))
    sim.close()
    d = tp.as_dict()
    if args.json:
        print(dumps(d, indent=1))
        return 0
    print(f"trim: {cfg.airframe.name}, true airspeed {kt(tp.airspeed):.1f} kt, climb {tp.climb_rate:.2f} m/s, "
          f"sideslip {math.degrees(tp.sideslip):.1f} deg, turn {math.degrees(tp.turn_rate):.2f} deg/s, "
          f"load {cfg.load.kind}")
    for k in ("theta_0", "theta_1s", "theta_1c", "theta_0t", "phi", "theta"):
        print(f"  {k:10s} {math.degrees(d[k]):9.3f} deg   ({d[k]:+.5f} rad)")
    print(f"  {'power':10s} {d['power_total'] / 1e3:9.1f} kW engine: main rotor {d['power_main'] / 1e3:.1f} kW, "
          f"tail rotor {d['power_tail'] / 1e3:.1f} kW, transmission efficiency "
          f"{cfg.airframe.transmission_efficiency:.2f}, accessories {d['power_accessory'] / 1e3:.1f} kW")
    print(f"  {'thrust':10s} {d['thrust']:9.0f} N")
    if math.isfinite(tp.tension):
        print(f"  cable angles {math.degrees(tp.cable_angle_long):.2f} / {math.degrees(tp.cable_angle_lat):.2f} deg,"
              f" tension {tp.tension:.0f} N")
    return 0


def _cmd_linearize(args) -> int:
    import numpy as np

    from .analysis.linearize import linearize_condition
    from .analysis.trim import flight_config
    from .units import kt

    cfg = flight_config(_assignments(args))
    lm = linearize_condition(cfg, **_condition(args), model=args.model, freeze_rotor=args.freeze_rotor,
                             freeze_load=args.freeze_load)
    if args.save is not None:
        lm.save(args.save)
    if args.json:
        print(dumps(lm.to_dict()))
        return 0
    np.set_printoptions(precision=4, suppress=True, linewidth=160)
    print(f"linear model '{lm.kind}' ({len(lm.states)} states) at {kt(lm.trim.airspeed):.1f} kt, {cfg.airframe.name}")
    print(f"{'mode':24s} {'eigenvalue [1/s]':>22s} {'damping':>8s} {'omega_n [rad/s]':>15s}  period or time")
    zero = 0
    for m in lm.modes():
        if m.name in ("heading", "position"):
            zero += 1
            continue
        print(_mode_row(m))
    if zero:
        print(f"(and {zero} zero eigenvalues: heading and position, which nothing restores)")
    if args.derivatives and lm.kind == "full":
        print("(--derivatives prints Padfield-style tables for the helicopter and slung models only)")
    if args.derivatives and lm.kind != "full":
        print("\nderivatives (A: rows d/dt of, columns state; B: controls), SI:")
        print("      " + "".join(f"{s:>10s}" for s in lm.states))
        for i, s in enumerate(lm.states):
            print(f"{s:>6s}" + "".join(f"{v:10.4f}" for v in lm.A[i]))
        print("      " + "".join(f"{c:>10s}" for c in lm.controls))
        for i, s in enumerate(lm.states):
            print(f"{s:>6s}" + "".join(f"{v:10.4f}" for v in lm.B[i]))
    if args.save is not None:
        print(f"saved {args.save}")
    return 0


def _mode_row(m) -> str:
    """One mode's line: an oscillation with its damping ratio, natural frequency and period; a real root with
    its time constant (stable) or time to double (unstable), since a damping ratio says nothing of it."""
    ev = m.eigenvalue
    head = f"{m.name:24s} {ev.real:+10.4f} {ev.imag:+10.4f}j"
    if abs(ev.imag) > 1e-9:
        return f"{head} {m.damping:8.3f} {m.frequency:15.4f}  period {2 * math.pi / abs(ev.imag):.3g} s"
    if ev.real < 0:
        return f"{head} {'-':>8s} {'-':>15s}  time constant {-1.0 / ev.real:.3g} s"
    return f"{head} {'-':>8s} {'-':>15s}  time to double {math.log(2.0) / ev.real:.3g} s"


def _cmd_autopilot(args) -> int:
    from .config import make_config, override
    from .control.autopilot import report as rep
    from .control.autopilot.law import variant_for
    from .control.autopilot.schedule import cache_dir, cache_path, design_schedule, save
    from .runs.runner import new_run_folder

    cache_dir()  # a bad SLUNG_MJ_CACHE is refused now, not after the design (minutes) when it is cached
    cfg = override(make_config("bo105"), ["controller=autopilot", *_assignments(args)])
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


def _cmd_sweep(args) -> int:
    from .runs import scenario as scn
    from .runs.runner import new_run_folder, scenario_config
    from .runs.sweep import MAX_CASES, connect_scheduler, execute, make_cases, plan_sweep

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
        bar = None
        if _progress(args):
            with contextlib.suppress(ImportError):
                from tqdm import tqdm

                bar = tqdm(total=len(p.todo), unit="case", desc=sc.name)
        rows = execute(p, workers=args.workers, client=client, progress=bar.update if bar else None)
        if bar:
            bar.close()
    finally:
        if client is not None:
            client.close()
    if args.json:
        print(dumps(rows, indent=1))
    else:
        ok = sum(r["status"] == "ok" for r in rows)
        if args.resume or args.extend:  # say what was kept and what was run
            added = f" ({p.added} added to the {p.held} there)" if p.added and p.held else ""
            done = f"{len(rows)} case{'s' * (len(rows) != 1)}{added}: {len(p.kept)} kept as finished, " \
                   f"{len(p.todo)} run"
        else:
            done = f"{len(rows)} case{'s' * (len(rows) != 1)}"
        print(f"sweep {sc.name}: {done}; {ok} ok; table {p.out / 'sweep.csv'}")
        for r in rows:
            if r["status"] != "ok":
                print(f"  case {r['case']}: {r['status']}: {r['reason']}")
    return 0 if all(r["status"] == "ok" for r in rows) else EXIT_FAILED


def _cmd_bench(args) -> int:
    from . import bench

    res = bench.run(args.quick, args.plots)
    print(dumps(res, indent=1) if args.json else bench.table(res))
    return 0


_COMMANDS = {"list": _cmd_list, "run": _cmd_run, "trim": _cmd_trim, "linearize": _cmd_linearize,
             "stability": _cmd_stability, "validate": _cmd_validate, "vibration": _cmd_vibration,
             "replay": _cmd_replay, "render": _cmd_render, "autopilot": _cmd_autopilot,
             "bench": _cmd_bench, "sweep": _cmd_sweep}


def _dispatch(args) -> int:
    try:
        return _COMMANDS[args.command](args)
    except Exception as exc:
        # a TrimError comes only from the trim module, once loaded: not imported here for the commands that
        # need no trim (and before a run has started its log writer)
        trim = sys.modules.get("slung_mj.analysis.trim")
        if trim is not None and isinstance(exc, trim.TrimError):
            print(f"slung-mj: no trim: {exc}", file=sys.stderr)
            return EXIT_FAILED
        # trim and linearisation refuse a value (a speed, a state set) with a ValueError: bad input
        if isinstance(exc, ValueError) and args.command in ("trim", "linearize") \
                and not isinstance(exc, (ConfigError, UnitError)):
            raise ConfigError(str(exc)) from None
        raise


if __name__ == "__main__":
    sys.exit(main())
