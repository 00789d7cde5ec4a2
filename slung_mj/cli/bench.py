"""the benchmark suite: speed ratios measured in one process

Step cost against a bare mj_step, the default run with and without logs, the chain sling against N, start-up, trim
and linearisation (medians and ratios, with the machine).
"""
from __future__ import annotations

from ..files import dumps
from .options import add_command, add_json, folder


def register(sub) -> None:
    bn = add_command(sub, "bench", __doc__, execute)
    bn.add_argument("--quick", action="store_true", help="fewer steps and repeats, no vibration study (CI)")
    add_json(bn)
    bn.add_argument("--plots", type=folder, default=None, metavar="DIR", help="write chain_scaling.png here")


def execute(args) -> int:
    from .. import bench

    res = bench.run(args.quick, args.plots)
    print(dumps(res, indent=1) if args.json else bench.table(res))
    return 0
