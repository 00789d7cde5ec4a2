"""derivatives, trim and modes against Padfield's Bo105, Lynx, Puma

Compare the linearisation with Padfield's Helisim models in hover and at 20, 60 and 120 kt (Padfield, Helicopter
Flight Dynamics, 2nd ed., 2007): every large A and B element (Bo105 within 10 %, Lynx and Puma 20 %), the modes
(period or time constant 10 % and damping ratio 0.02 for the Bo105; 20 % and 0.05 for the others), the trim
attitudes.  The model is set up as Helisim is (induced-power factor 1, no compressibility, blade-element profile
power, no hub drag).
"""
from __future__ import annotations

import sys

from ..files import dumps
from .options import add_airframe, add_command, add_json, folder


def register(sub) -> None:
    va = add_command(sub, "validate", __doc__, execute)
    add_json(va)
    add_airframe(va, only_named=True)
    va.add_argument("--speed", type=int, choices=(0, 20, 60, 120), action="append", default=None, metavar="KT",
                    help="check only this tabulated speed in knots: 0, 20, 60 or 120 (repeatable; default all)")
    va.add_argument("--plots", type=folder, default=None, metavar="DIR",
                    help="also write the charts trim_vs_airspeed.png and eigenvalues_vs_padfield.png into DIR "
                         "(the README's come from --plots docs)")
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
