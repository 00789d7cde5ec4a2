"""render a run's log to MP4 without re-simulating

Render the recorded states of a run (folder or .mcap) to an MP4 (H.264, yuv420p, 30 fps).
"""
from __future__ import annotations

from pathlib import Path

from .options import add_command, add_progress, add_video, new_file, progress


def register(sub) -> None:
    rd = add_command(sub, "render", __doc__, execute)
    rd.add_argument("source", type=Path, metavar="RUN_OR_MCAP")
    rd.add_argument("-o", "--output", type=new_file(".mp4"), required=True, metavar="OUT.mp4")
    add_progress(rd)
    add_video(rd)


def execute(args) -> int:
    from ..runs.replay import render_log

    n = render_log(args.source, args.output, size=args.size, camera=args.camera, progress=progress(args))
    print(f"rendered {n} frames to {args.output}")
    return 0
