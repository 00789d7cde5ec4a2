"""derivatives, trim and modes against Padfield's Bo105, Lynx, Puma

Compare the linearisation with Padfield's Helisim models in hover and at 20, 60 and 120 kt (Padfield, Helicopter
Flight Dynamics, 2nd ed., 2007): every large A and B element (Bo105 within 10 %, Lynx and Puma 20 %), the modes
(period or time constant 10 % and damping ratio 0.02 for the Bo105; 20 % and 0.05 for the others), the trim
attitudes.  The model is set up as Helisim is (induced-power factor 1, no compressibility, blade-element profile
power, no hub drag).
"""
from __future__ import annotations

import argparse
import math
import sys

from ..files import dumps
from ..units import KNOT, UnitError, kt, parse_quantity
from .options import add_airframe, add_command, add_json, folder

#: the speeds Padfield tabulates [kt]: studies.validation.SPEEDS_KT, not imported here since that module loads
#: numpy and scipy, and every command builds this parser
TABULATED_KT = (0, 20, 60, 120)
#: a speed within this of a tabulated one [kt] is that one (they are 20 kt or more apart): 30.87m/s is 60 kt
MATCH_KT = 0.05


def tabulated_speed(text: str) -> int:
    """One of the tabulated speeds [kt], given as any speed: with a unit suffix (``60kt``, ``30.87m/s``) or a bare
    number in m/s, as on every option.  A bare number that is no tabulated speed in m/s is refused with both of
    its readings, m/s and knots (this option read bare knots before)."""
    try:
        value = parse_quantity(text, "speed")
    except UnitError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: must be finite")
    for speed in TABULATED_KT:
        if abs(kt(value) - speed) <= MATCH_KT:
            return speed
    listed = ", ".join(f"{s}kt" for s in TABULATED_KT)
    try:
        bare = float(text)
    except ValueError:  # it has a unit: one reading only
        raise argparse.ArgumentTypeError(f"{text!r} ({kt(value):.1f} kt) is not a tabulated speed: {listed}") from None
    as_knots = (f"for {bare:g} knots ({bare * KNOT:.2f} m/s), a tabulated speed, write {bare:g}kt"
                if bare in TABULATED_KT else f"read as knots, {bare:g} kt is not a tabulated speed either")
    raise argparse.ArgumentTypeError(f"{text!r} is {bare:g} m/s ({kt(value):.1f} kt), not a tabulated speed: a bare "
                                     f"number is m/s, as on every option; {as_knots} (tabulated: {listed})")


tabulated_speed.dimension = "speed"


def register(sub) -> None:
    va = add_command(sub, "validate", __doc__, execute)
    add_json(va)
    add_airframe(va, only_named=True)
    va.add_argument("--speed", type=tabulated_speed, action="append", default=None, metavar="SPEED",
                    help="check only this tabulated speed: 0, 20kt, 60kt or 120kt, with its unit (a bare number "
                         "is m/s, as on every option, so a bare 60 is refused; repeatable; default all)")
    va.add_argument("--plots", type=folder, default=None, metavar="DIR",
                    help="also write the charts trim_vs_airspeed.png and eigenvalues_vs_padfield.png into DIR "
                         "(the documentation's come from --plots docs)")
    va.add_argument("--strict", action="store_true", help="exit 1 if any check misses its tolerance")


def execute(args) -> int:
    from ..studies import validation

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
        from ..studies.validation_plots import write_plots

        for path in write_plots(args.plots, airframes):
            print(f"written: {path}", file=sys.stderr if args.json else sys.stdout)
    return 1 if (args.strict and misses) else 0
