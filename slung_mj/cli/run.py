"""run a scenario headless

Run a scenario headless and write a new run folder: trajectory.mcap (Foxglove), trajectory.rrd (Rerun),
trajectory.csv (streamed), trajectory.npz, config.json and summary.json. Values take SI or unit suffixes: kt, ft,
lb, m, kg, deg, s.
"""
from __future__ import annotations

import signal

from ..files import dumps
from .options import (
    add_airframe,
    add_command,
    add_json,
    add_out,
    add_progress,
    add_set,
    add_video,
    assignments,
    duration,
    rate,
)


def register(sub) -> None:
    r = add_command(sub, "run", __doc__, execute)
    r.add_argument("scenario", nargs="?", default="hover", help="scenario name (default: hover); see 'slung-mj list'")
    add_airframe(r, "the scenario's")
    add_out(r, "run")
    r.add_argument("--duration", type=duration, default=None,
                   help="sim time, e.g. 60s or 2min (a bare number is s; default: the scenario's)")
    add_set(r)
    r.add_argument("--log-rate", type=rate, default=50.0, help="record rate, e.g. 50Hz (a bare number is Hz; "
                                                               "default 50)")
    r.add_argument("--control-rate", type=rate, default=100.0, help="controller rate, e.g. 100Hz (a bare number is "
                                                                    "Hz; default 100)")
    add_json(r, "the summary")
    add_progress(r)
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
    add_video(r)


def execute(args) -> int:
    from ..io import writer

    if not args.no_rrd:  # the Rerun sink reads it too, but in the writer process: refuse it before that starts
        from ..env import rrd_flush_timeout

        rrd_flush_timeout()
    # the log writer process starts now, so that its start overlaps the imports below (mujoco, scipy)
    writer.prestart(writer.preload_for(not args.no_mcap, not args.no_rrd, args.spawn, args.connect))
    from ..runs import scenario
    from ..runs.runner import Outputs, run_scenario
    from . import TERMINATING

    sc = scenario.get(args.scenario)
    outputs = Outputs(mcap=not args.no_mcap, mcap_precision=args.mcap_precision, rrd=not args.no_rrd, mp4=args.mp4,
                      mp4_size=args.size, mp4_camera=args.camera, mp4_quality=args.quality,
                      rerun_spawn=args.spawn, rerun_connect=args.connect)
    res = run_scenario(sc, assignments=assignments(args), duration=args.duration, out=args.out,
                       log_rate=args.log_rate, control_rate=args.control_rate, progress=args.progress,
                       outputs=outputs, keep_arrays=False,  # streamed to the files: memory stays flat
                       trim_cache=True)
    s = res.summary
    if args.json:
        print(dumps(s, indent=2))  # the whole summary.json
    else:
        print_summary(sc.name, s)
    if s.get("signal") in {sig.name for sig in TERMINATING}:
        return 128 + signal.Signals[s["signal"]]
    return res.status.exit_code


def print_summary(name: str, s: dict) -> None:
    """The run's summary (summary.json's ``s``) in a few lines."""
    print(f"{name}: {headline(s['status'], s['reason'])}; {s['sim_time']:.1f} s sim in {s['wall_time']:.1f} s wall "
          f"({s['realtime_factor'] or 0.0:.1f}x real time)")
    if "helicopters" in s:  # a formation
        _print_formation(s)
        return
    if s["max_cable_angle_deg"] is not None:
        print(f"  max cable angle {s['max_cable_angle_deg']:.2f} deg, max tension {s['max_tension_N']:.0f} N "
              f"(static {s['static_tension_N']:.0f} N)")
    if s.get("swing_settling_time_s") is not None and s["max_cable_angle_deg"] is not None:
        err = s.get("position_error_m")
        since = s["swing_settling_since"]
        print(f"  swing settled to 1 deg {s['swing_settling_time_s']:.1f} s after {since}"
              + (f"; position error {err:.2f} m" if err is not None else ""))
    if s["mujoco_warnings"]:
        print("  MuJoCo warnings: " + ", ".join(f"{k} x {n}" for k, n in s["mujoco_warnings"].items()))
    print(f"  written: {s.get('folder')}")


def _print_formation(s: dict) -> None:
    """A formation run's lines: the closest approach, each helicopter's line, power and control margin."""
    print(f"  closest approach {s['min_separation_m']:.2f} m (formation {s['formation']}, "
          f"{s['separation_m']:g} m apart)")
    for n in s["helicopters"]:
        peak, margin = s[f"power_{n}_max_kw"], s[f"control_margin_{n}_deg"]
        print(f"  {n}: max tension {s[f'max_tension_{n}_N']:.0f} N; power max {peak:.0f} kW of "
              f"{s[f'power_{n}_installed_kw']:.0f} kW installed (trim {s[f'power_{n}_trim_kw']:.0f} kW); "
              f"least control margin {margin:.2f} deg")
    print(f"  written: {s.get('folder')}")


def headline(status: str, reason: str) -> str:
    """'status (reason)', or the reason alone where it starts with the status word, which it would only repeat
    ('interrupted at t = 3.000 s', not 'interrupted (interrupted at t = 3.000 s)')."""
    if reason == status or reason.startswith((f"{status} ", f"{status}:")):
        return reason
    return f"{status} ({reason})"
