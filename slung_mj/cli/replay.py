"""open a run's Rerun recording, or convert an MCAP to one

Open a run (folder, .rrd or .mcap written by slung-mj) in the Rerun viewer; an MCAP is converted to a Rerun
recording first. --save writes the recording instead, for headless use.
"""
from __future__ import annotations

from pathlib import Path

from ..config import ConfigError
from .options import add_command, ip_address, new_file


def register(sub) -> None:
    rp = add_command(sub, "replay", __doc__, execute)
    rp.add_argument("source", type=Path, metavar="RUN_OR_FILE")
    rp.add_argument("--save", type=new_file(".rrd"), default=None, metavar="OUT.rrd",
                    help="write the recording here, no viewer")
    rp.add_argument("--bind", type=ip_address, default=None, metavar="ADDRESS",
                    help="the IP address the viewer's server listens on (default 127.0.0.1, this machine only; "
                         "0.0.0.0 or :: serves the recording to every network interface)")


def execute(args) -> int:
    from ..runs.replay import rerun_recording

    if args.save is not None and args.bind is not None:
        raise ConfigError("--bind with --save: --save starts no viewer, so nothing listens; give one or the other")
    src = rerun_recording(args.source, args.save)
    if args.save is not None:
        print(f"saved {src}")
        return 0
    from ..io import rerun_log

    rerun_log.spawn_viewer(src, bind=args.bind or "127.0.0.1")
    return 0
