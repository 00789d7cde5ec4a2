"""trim steady flight and print the controls and attitude

Trim steady straight or turning flight. JSON keys: theta_0, theta_1s, theta_1c, theta_0t, phi, theta [rad],
power [W], airspeed [m/s], and more.
"""
from __future__ import annotations

import math

from ..files import dumps
from .options import add_command, add_flight, assignments, condition


def register(sub) -> None:
    add_flight(add_command(sub, "trim", __doc__, execute))


def execute(args) -> int:
    from ..analysis.trim import flight_config, trim_condition
    from ..units import kt

    cfg = flight_config(assignments(args))
    sim, tp = trim_condition(cfg, **condition(args))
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
