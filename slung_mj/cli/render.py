"""render a run's log to MP4 without re-simulating

Render the recorded states of a run (folder or .mcap) to an MP4 (H.264, yuv420p, 30 fps by default): the whole
run or a part of it (--start, --end), in real time, as a time-lapse or in slow motion (--speed).
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from .options import add_command, add_progress, add_video, bare_is, new_file, progress, quantity


def _factor(text: str) -> float:
    """A positive, finite ratio: ``4`` or ``4x`` (sim seconds per video second)."""
    try:
        value = float(text.strip().removesuffix("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a factor, e.g. 4 or 4x (a 4x time-lapse)") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a positive factor")
    return value


def register(sub) -> None:
    rd = add_command(sub, "render", __doc__, execute)
    rd.add_argument("source", type=Path, metavar="RUN_OR_MCAP")
    rd.add_argument("-o", "--output", type=new_file(".mp4"), required=True, metavar="OUT.mp4")
    add_progress(rd)
    add_video(rd)
    # the ranges are checked where the video is made (slung_mj.io.video.check_timing, exit 2 naming the
    # option): importing that module here would slow every command's start
    rd.add_argument("--start", type=quantity("time"), default=0.0,
                    help=f"sim time of the first frame, e.g. 20s or 1min ({bare_is('time')}; default 0)")
    rd.add_argument("--end", type=quantity("time"), default=None,
                    help=f"sim time of the last frame, e.g. 45s ({bare_is('time')}; default the end of the log)")
    rd.add_argument("--fps", type=int, default=None, help="frames per second of video, 1..120 (default 30)")
    rd.add_argument("--speed", type=_factor, default=1.0, metavar="FACTOR",
                    help="sim seconds per video second: 4 (or 4x) is a 4x time-lapse, 0.5 half speed; "
                         "0.01..10000 (default 1: real time)")


def execute(args) -> int:
    from ..runs.replay import render_log

    timing = {"fps": args.fps} if args.fps is not None else {}
    n = render_log(args.source, args.output, size=args.size, camera=args.camera, quality=args.quality,
                   progress=progress(args), start=args.start, end=args.end, speed=args.speed, **timing)
    print(f"rendered {n} frames to {args.output}")
    return 0
