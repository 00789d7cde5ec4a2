"""What the commands share, each defined once: the parser class, the value parsers, and the options
``--airframe``, ``--set``, ``--out``, ``--json``, ``--progress``, the flight condition (``--speed``, ``--climb``,
``--sideslip``, ``--turn-rate``) and the video options.

One unit rule for every option and every ``--set``, ``--sweep``, ``--grid`` and ``--sample`` value: a physical
value takes a unit suffix (``60kt``, ``500ft/min``, ``15m``, ``1100lb``, ``5deg``, ``3deg/s``, ``2min``, ``50Hz``;
the list is :data:`slung_mj.units.SUFFIXES`), and a bare number is SI (m/s, m, kg, rad, rad/s, s, Hz).  No option
reads a bare number in another unit: ``validate --speed``, which read bare knots, takes ``60kt`` and refuses a bare
``60`` (60 m/s, 116.6 kt, is no tabulated speed) with both readings (:func:`slung_mj.cli.validate.tabulated_speed`).
"""
from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

from ..config import BUILTIN_AIRFRAMES
from ..runs.status import EXIT_BAD_INPUT
from ..units import SI_UNIT, UnitError, parse_quantity

#: the named airframes (slung_mj/airframes/*.toml); a .toml path names another
AIRFRAMES = BUILTIN_AIRFRAMES
_AIRFRAME = f"{', '.join(AIRFRAMES)}, or the path of an airframe .toml file with the same schema"


class Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        # argparse takes "-2000ft/min" or "-5deg" for an option, since only plain numbers count as negative
        # numbers; no option of ours starts with a digit, so any "-<digit>..." is a value (a descent, a left turn)
        self._negative_number_matcher = re.compile(r"^-\.?\d")

    def error(self, message):  # exit 2 with a one-line message, like every other bad input
        self.print_usage(sys.stderr)
        print(f"slung-mj: error: {message}", file=sys.stderr)
        raise SystemExit(EXIT_BAD_INPUT)


def add_command(sub, name: str, doc: str, handler) -> argparse.ArgumentParser:
    """The parser of the command ``name``, from its module's docstring: the first paragraph is the one-line help
    in ``slung-mj --help``, the rest the description in ``slung-mj NAME --help``.  ``handler(args) -> int``
    runs it."""
    summary, _, description = doc.strip().partition("\n\n")
    p = sub.add_parser(name, help=" ".join(summary.split()), description=description or None)
    p.set_defaults(handler=handler)
    return p


# -- value parsers: each raises argparse.ArgumentTypeError, which argparse reports as exit 2 naming the option


def folder(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty folder name (give a path, e.g. runs)")
    return Path(text)


def nonempty(text: str) -> str:
    if not text.strip():
        raise argparse.ArgumentTypeError(f"empty (give a name: {', '.join(AIRFRAMES)}, or a .toml file)")
    return text


def duration(text: str) -> float:
    """A positive time [s]: a bare number is seconds, or a time suffix (s, ms, min)."""
    try:
        value = parse_quantity(text, "time")
    except UnitError as exc:
        raise argparse.ArgumentTypeError(f"--duration: {exc}") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"--duration {text!r}: must be a positive time (e.g. 60, 60s, 2min)")
    return value


duration.dimension = "time"


def rate(text: str) -> float:
    """A positive frequency [Hz]: a bare number or one with the suffix Hz."""
    try:
        value = float(text.removesuffix("Hz"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a rate in Hz") from None
    if not (value > 0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a positive rate in Hz")
    return value


rate.dimension = "frequency"


def quantity(dim: str):
    """A finite value of dimension ``dim`` in SI: a bare number is SI, or a suffix of that dimension."""

    def parse(text: str) -> float:
        try:
            v = parse_quantity(text, dim)
        except UnitError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError(f"{text!r}: must be finite")
        return v

    parse.dimension = dim  # what the option takes, for its help and the tests of the unit rule
    return parse


def new_file(*suffixes: str):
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


def ip_address(text: str) -> str:
    import ipaddress

    try:
        return str(ipaddress.ip_address(text.strip()))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: not an IP address (e.g. 127.0.0.1, or 0.0.0.0 for every "
                                         "interface)") from None


def size(text: str):
    from ..io.video import VideoError, parse_size

    try:
        return parse_size(text)
    except VideoError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


# -- the shared options


def bare_is(dim: str) -> str:
    """The unit rule in an option's help: 'a bare number is m/s'."""
    return f"a bare number is {SI_UNIT[dim]}"


def add_airframe(p: argparse.ArgumentParser, default: str = "bo105", *, only_named: bool = False) -> None:
    """``--airframe``: one name or .toml file (``default`` says what is used without it); ``only_named``: one of
    the named airframes, repeatable, each checked in turn (validate)."""
    if only_named:
        p.add_argument("--airframe", choices=AIRFRAMES, action="append", default=None,
                       help=f"check only this airframe: {', '.join(AIRFRAMES)} (repeatable; default all three)")
    else:
        p.add_argument("--airframe", type=nonempty, default=None, metavar="NAME_OR_TOML",
                       help=f"{_AIRFRAME} (default: {default})")


def add_set(p: argparse.ArgumentParser, note: str = "") -> None:
    """``--set KEY=VALUE`` (repeatable); ``note`` adds what the command's default configuration is."""
    p.add_argument("--set", dest="assignments", action="append", default=[], metavar="KEY=VALUE",
                   help="override a configuration field by dotted name, the value in SI or with a unit suffix, "
                        "e.g. --set load.mass=900kg --set sling.kind=chain --set airframe=lynx (repeatable)"
                        + (f"; {note}" if note else ""))


def add_out(p: argparse.ArgumentParser, what: str, itself: str | None = None) -> None:
    """``--out``: the parent folder (default runs) of the new ``what`` folder the command writes; or, given
    ``itself`` (what is used without it), the ``what`` folder itself (no default)."""
    if itself is None:
        p.add_argument("--out", type=folder, default=Path("runs"),
                       help=f"parent folder of the {what} folder (default: runs)")
    else:
        p.add_argument("--out", type=folder, default=None, help=f"the {what} folder (default {itself})")


def add_json(p: argparse.ArgumentParser, what: str = "the result") -> None:
    p.add_argument("--json", action="store_true", help=f"print {what} as JSON on stdout")


def add_progress(p: argparse.ArgumentParser) -> None:
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar on stderr (default: when stderr is a terminal)")


def add_video(p: argparse.ArgumentParser) -> None:
    p.add_argument("--size", type=size, default=(1280, 720), metavar="WxH",
                   help="video size, even, up to 1920x1080 (default 1280x720)")
    p.add_argument("--camera", choices=("chase", "side", "ground"), default="chase",
                   help="camera preset (default chase)")
    p.add_argument("--quality", choices=("fast", "high"), default="fast",
                   help="fast: no multisampling, x264 veryfast (default); high: 4x multisampling, x264 medium")
    p.add_argument("--gl", choices=("osmesa", "egl"), default=None,
                   help="offscreen OpenGL backend (default: $MUJOCO_GL, else osmesa)")


def add_flight(p: argparse.ArgumentParser, study: bool = False) -> None:
    """The flight condition of trim, linearize and stability (``study``: the airspeed only), with ``--airframe``,
    ``--set`` and ``--json``."""
    add_airframe(p)
    p.add_argument("--speed", type=quantity("speed"), default=0.0,
                   help=f"airspeed, e.g. 60kt ({bare_is('speed')}; default 0: hover)")
    if not study:
        p.add_argument("--climb", type=quantity("speed"), default=0.0,
                       help=f"climb rate, e.g. 500ft/min (up +; {bare_is('speed')})")
        p.add_argument("--sideslip", type=quantity("angle"), default=0.0,
                       help=f"sideslip, e.g. 5deg ({bare_is('angle')})")
        p.add_argument("--turn-rate", type=quantity("rate"), default=0.0,
                       help=f"coordinated turn rate, e.g. 3deg/s ({bare_is('rate')})")
    add_set(p, "the default configuration has no load (load.kind=none)")
    add_json(p)


# -- reading the parsed arguments


def progress(args) -> bool:
    return sys.stderr.isatty() if args.progress is None else args.progress


def assignments(args) -> list[str]:
    """--airframe and --set as one list of configuration assignments."""
    return ([f"airframe={args.airframe}"] if args.airframe else []) + args.assignments


def condition(args) -> dict:
    """The flight condition of trim and linearize, SI: airspeed [m/s], climb rate [m/s], sideslip [rad], turn
    rate [rad/s]."""
    return {"airspeed": args.speed, "climb_rate": args.climb, "sideslip": args.sideslip, "turn_rate": args.turn_rate}


def refuse_in_formation(cfg, options, what: str) -> None:
    """ConfigError naming the first of ``options`` ((flag, value) pairs; a value of None, False or 0 is not
    given) that a formation (``cfg.rig.helicopters`` > 1) cannot take: it is ``what`` (e.g. "trimmed in
    straight and level flight"), with --speed, --set and --json only."""
    from ..config import ConfigError

    for flag, value in options:
        if value is None or value is False or value == 0:
            continue
        # a number is shown (--climb = 1); a flag, a folder or a choice is named alone
        shown = f" = {value:g}" if isinstance(value, (int, float)) and not isinstance(value, bool) else ""
        raise ConfigError(f"{flag}{shown} with rig.helicopters = {cfg.rig.helicopters}: a formation is {what}; "
                          "allowed: --speed, --set, --json")


def flight_options(args) -> list[tuple[str, object]]:
    """(flag, value) of the flight condition's options beyond the airspeed: --climb, --sideslip, --turn-rate."""
    return [("--climb", args.climb), ("--sideslip", args.sideslip), ("--turn-rate", args.turn_rate)]


def report_study(args, name: str, write, data, text) -> int:
    """A study's end: ``write(folder)`` (its files, a list) into a new folder ``name-<time>`` under ``--out``, then
    ``data()`` with the folder and the files as JSON (``--json``), or ``text()`` and the folder."""
    from ..files import dumps
    from ..runs.runner import study_folder

    with study_folder(args.out, name) as folder:
        files = write(folder)
    if args.json:
        print(dumps(data() | {"folder": str(folder), "files": [str(f) for f in files]}, indent=1))
    else:
        print(text())
        print(f"written: {folder}")
    return 0
