"""The cases of a sweep (:mod:`slung_mj.runs.sweep`): ``key=START:STOP:COUNT`` grids (all combinations),
``key=LOW:HIGH`` ranges sampled by a seeded Latin hypercube, and ``seed=FIRST:LAST`` seed studies, crossed
into one list in input order.

Values are read with their units (a bare number is SI) and every distinct grid value, and both ends of a
sampled range, are checked against the field's declared range before any case exists; the cases are counted
before any is built (at most :data:`MAX_CASES` unless ``max_cases`` says more, never more than
:data:`MAX_CASES_CEILING`).  Lists of cases: checked before a sweep plans anything, extended by the cases a
sweep folder lacks, and told apart in the message that refuses to resume another sweep.
``slung_mj.runs.sweep`` imports every public name, so that ``from slung_mj.runs.sweep import ...`` finds it.
"""
from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError, field_unit, override
from ..units import UnitError, parse_quantity

#: the most cases a sweep builds unless asked for more (``max_cases``, ``--max-cases``)
MAX_CASES = 10_000
#: the most ``max_cases`` may allow: each case costs about 1 kB of memory and of ``sweep.json`` before any runs,
#: and 10^5 cases of a few seconds each are already days of CPU time; split a larger study over folders
MAX_CASES_CEILING = 100_000
#: the most values one grid axis may have
MAX_AXIS = 10_000


@dataclass(frozen=True)
class SweepCase:
    """One run of a sweep: its index (input order, and its folder ``case-NNNN``) and inputs (``key -> SI
    value``)."""

    index: int
    inputs: dict

    @property
    def assignments(self) -> list[str]:
        return [_assignment(k, v) for k, v in self.inputs.items()]


def _assignment(key: str, value: float) -> str:
    return f"{key}={int(value) if key == 'seed' else repr(float(value))}"


def _value(cfg, key: str, text: str, option: str) -> float:
    """``text`` as an SI value [the field's unit] of field ``key``; ConfigError naming ``option`` if it is not
    a finite quantity of the field's dimension."""
    if key == "seed":
        try:
            return float(int(text))
        except ValueError:
            raise ConfigError(f"{option}: seed {text!r} is not a whole number") from None
    try:
        dim = field_unit(cfg, key)
    except ConfigError as exc:
        raise ConfigError(f"{option}: {exc}") from None
    try:
        value = parse_quantity(text, None if dim in ("dimensionless", "1/rad") else dim)
    except UnitError as exc:
        raise ConfigError(f"{option}: {exc}") from None
    if not math.isfinite(value):
        raise ConfigError(f"{option}: {key} = {text!r}: must be a finite number")
    return value


def current_value(cfg, key: str):
    """The value of dotted field ``key`` (``load.mass``, ``hook.position[2]``) in ``cfg``, or None where the
    path holds none (an unset vector)."""
    obj = cfg
    for part in key.split("."):
        name, _, idx = part.partition("[")
        obj = getattr(obj, name, None)
        if idx and obj is not None:
            i = int(idx.rstrip("]"))
            obj = obj[i] if isinstance(obj, tuple) and 0 <= i < len(obj) else None
    return obj


def _check_values(cfg, key: str, values, option: str) -> None:
    """Each distinct value of ``key`` set on ``cfg`` and the configuration validated: a value outside the
    field's declared range (or of the wrong kind) is refused here, before any case exists, with the field's
    own message.  The two ends first: a range that overshoots fails at once."""
    values = list(values)
    for v in dict.fromkeys([*values[:1], *values[-1:], *values]):
        try:
            override(cfg, [_assignment(key, v)])
        except ConfigError as exc:
            raise ConfigError(f"{option}: {str(exc).removeprefix('--set ')}") from None


def _grid_axis(cfg, spec: str) -> tuple[str, int, Callable[[], list[float]]]:
    """One ``--grid`` spec: (key, number of values, a function that builds the values [SI]).  The values are
    not built here, so that the cases can be counted first."""
    key, eq, rng = spec.partition("=")
    option = f"--grid {spec}"
    parts = rng.split(":")
    if not eq or not key:
        raise ConfigError(f"{option}: expected key=START:STOP:COUNT (seed=FIRST:LAST for seeds)")
    if key == "seed" and len(parts) == 2:
        a, b = (int(_value(cfg, key, p, option)) for p in parts)
        if b < a:
            raise ConfigError(f"{option}: seeds FIRST:LAST need LAST >= FIRST")
        return key, b - a + 1, lambda: [float(s) for s in range(a, b + 1)]
    if len(parts) != 3:
        raise ConfigError(f"{option}: expected key=START:STOP:COUNT (seed=FIRST:LAST for seeds)")
    try:
        n = int(parts[2])
    except ValueError:
        raise ConfigError(f"{option}: COUNT {parts[2]!r} is not a whole number") from None
    if not 1 <= n <= MAX_AXIS:
        raise ConfigError(f"{option}: COUNT = {n}, allowed 1 to {MAX_AXIS}")
    lo, hi = _value(cfg, key, parts[0], option), _value(cfg, key, parts[1], option)
    return key, n, lambda: [float(v) for v in np.linspace(lo, hi, n)]


def _check_count(count: int, max_cases: int, what: str) -> None:
    if not 1 <= max_cases <= MAX_CASES_CEILING:
        raise ConfigError(f"--max-cases = {max_cases}: allowed 1 to {MAX_CASES_CEILING:,}")
    if count > max_cases:
        raise ConfigError(f"{what} = {count:,} cases, more than the limit of {max_cases:,} (--max-cases raises "
                          f"it, up to {MAX_CASES_CEILING:,})")


def _grid_values(cfg, axes) -> list[tuple[str, list[float]]]:
    out = []
    for key, spec, _, make in axes:
        values = make()
        option = f"--grid {spec}"
        if key == "seed" and any(v != int(v) for v in values):
            raise ConfigError(f"{option}: the seeds {', '.join(f'{v:g}' for v in values[:4])} ... are not all "
                              f"whole numbers (seed=FIRST:LAST gives every seed between)")
        # the seed is a whole number >= 0 that no other field constrains: whole-number seeds between two
        # allowed ones are allowed, and a Monte Carlo of 10^4 seeds need not build 10^4 configurations here
        _check_values(cfg, key, [values[0], values[-1]] if key == "seed" else values, option)
        out.append((key, values))
    return out


def _parse_grid(cfg, specs: Sequence[str]) -> list[tuple[str, str, int, Callable[[], list[float]]]]:
    axes = []
    for spec in specs:
        key, n, make = _grid_axis(cfg, spec)
        if key in [a[0] for a in axes]:
            raise ConfigError(f"--grid {spec}: {key} has another --grid axis already")
        axes.append((key, spec, n, make))
    return axes


def grid(cfg, specs: Sequence[str], max_cases: int = MAX_CASES) -> list[dict]:
    """All combinations of ``key=START:STOP:COUNT`` (``seed=FIRST:LAST`` for seeds); [{}] without specs.

    Counted before they are built (ConfigError beyond ``max_cases``); each distinct value is checked against
    its field's range on ``cfg``.
    """
    axes = _parse_grid(cfg, specs)
    _check_count(math.prod(a[2] for a in axes), max_cases, "--grid " + " x ".join(str(a[2]) for a in axes))
    if not axes:
        return [{}]
    values = _grid_values(cfg, axes)
    keys = [k for k, _ in values]
    return [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*[v for _, v in values])]


def _parse_samples(cfg, specs: Sequence[str]) -> tuple[list[str], list[float], list[float]]:
    keys, lo, hi = [], [], []
    for spec in specs:
        key, eq, rng = spec.partition("=")
        option = f"--sample {spec}"
        parts = rng.split(":")
        if not eq or not key or len(parts) != 2:
            raise ConfigError(f"{option}: expected key=LOW:HIGH")
        if key in keys:
            raise ConfigError(f"{option}: {key} has another --sample range already")
        a, b = _value(cfg, key, parts[0], option), _value(cfg, key, parts[1], option)
        current = current_value(cfg, key)
        if key == "seed" or (isinstance(current, int) and not isinstance(current, bool)):
            raise ConfigError(f"{option}: {key} takes whole numbers, which a Latin hypercube does not give; "
                              f"use --grid {key}=...")
        # a field's declared range is an interval (or, where other fields bound it, still one interval), so
        # a range whose two ends are allowed has every sample allowed
        _check_values(cfg, key, (a, b), option)
        keys.append(key)
        lo.append(a)
        hi.append(b)
    return keys, lo, hi


def latin_hypercube(cfg, specs: Sequence[str], n: int, seed: int = 0, max_cases: int = MAX_CASES) -> list[dict]:
    """``n`` Latin-hypercube samples of the ``key=LOW:HIGH`` ranges (scipy.stats.qmc, seeded)."""
    from scipy.stats import qmc

    if not specs:
        return [{}]
    keys, lo, hi = _parse_samples(cfg, specs)
    if n < 1:
        raise ConfigError(f"--samples = {n}: at least 1")
    _check_count(n, max_cases, "--samples")
    u = qmc.LatinHypercube(d=len(keys), seed=seed).random(n)
    x = qmc.scale(u, lo, hi) if any(a != b for a, b in zip(lo, hi, strict=True)) else np.tile(lo, (n, 1))
    return [dict(zip(keys, (float(v) for v in row), strict=True)) for row in x]


def make_cases(cfg, grid_specs: Sequence[str] = (), sample_specs: Sequence[str] = (), samples: int = 0,
               seed: int = 0, max_cases: int = MAX_CASES) -> list[SweepCase]:
    """The sweep's cases in input order: every grid point crossed with every sample.

    ``cfg`` is the configuration the cases start from (the scenario's, with the sweep's ``--set``).  Raises
    ConfigError, before building any case, for more than ``max_cases`` cases, and for a grid value or sample
    range outside its field's range.
    """
    axes = _parse_grid(cfg, grid_specs)
    if samples and not sample_specs:
        raise ConfigError(f"--samples = {samples}: give the ranges to sample with --sample key=LOW:HIGH")
    if sample_specs and samples < 1:
        raise ConfigError(f"--samples = {samples}: at least 1 with --sample")
    n_grid = math.prod(a[2] for a in axes)
    what = " x ".join([*([f"--grid {' x '.join(str(a[2]) for a in axes)}"] if axes else []),
                       *([f"--samples {samples}"] if sample_specs else [])])
    _check_count(n_grid * (samples if sample_specs else 1), max_cases, what)
    clash = {a[0] for a in axes} & {s.partition("=")[0] for s in sample_specs}
    if clash:
        raise ConfigError(f"--sample {sorted(clash)[0]}: also a --grid axis; give each field one of them")
    values = _grid_values(cfg, axes)
    keys = [k for k, _ in values]
    g = [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*[v for _, v in values])] or [{}]
    s = latin_hypercube(cfg, sample_specs, samples, seed, max_cases) if sample_specs else [{}]
    return [SweepCase(i, {**a, **b}) for i, (a, b) in enumerate(itertools.product(g, s))]


# ----------------------------------------------------------------------------- lists of cases


def _fmt(inputs: dict) -> str:
    """A case's inputs as ``key=value`` text (``no inputs`` for none)."""
    return ", ".join(f"{k}={v:g}" for k, v in inputs.items()) or "no inputs"


def case_difference(held: list[SweepCase], cases: list[SweepCase]) -> str:
    """How the cases a folder ``held`` differ from a sweep's ``cases``: their counts, and the first case
    that is not the same (index and inputs), for the message refusing to resume."""
    text = f"{len(held)} case{'s' * (len(held) != 1)}"
    for h, c in zip(held, cases, strict=False):
        if (h.index, h.inputs) != (c.index, c.inputs):
            return f"{text}; its case {h.index} is {_fmt(h.inputs)}, this sweep's {c.index} is {_fmt(c.inputs)}"
    return f"{text}, this sweep {len(cases)}"


def checked_cases(cases: Sequence[SweepCase]) -> list[SweepCase]:
    """``cases`` as a list; ConfigError for two cases with one index (each names its own folder) or an input
    that is not a finite number."""
    cases = list(cases)
    if len({c.index for c in cases}) != len(cases):
        raise ConfigError("sweep cases: two cases share an index (each names its own case folder)")
    for c in cases:
        bad = [k for k, v in c.inputs.items() if not (isinstance(v, (int, float)) and math.isfinite(v))]
        if bad:
            raise ConfigError(f"case {c.index}: {bad[0]} = {c.inputs[bad[0]]!r}: expected a finite number")
    return cases


def extended_cases(held: list[SweepCase], cases: list[SweepCase], base) -> tuple[list[SweepCase], dict]:
    """The folder's cases ``held`` followed by those of ``cases`` it lacks, numbered on from its last, and the
    value on ``base`` of every key some case sets (what a case that leaves the key alone runs with).  Two
    cases are the same when they run with the same values of every key, set or left at the default."""
    keys = list(dict.fromkeys(k for c in [*held, *cases] for k in c.inputs))
    defaults = {k: current_value(base, k) for k in keys}

    def signature(c: SweepCase) -> tuple:
        return tuple(c.inputs.get(k, defaults[k]) for k in keys)

    seen = {signature(h) for h in held}
    union, nxt = list(held), max((h.index for h in held), default=-1) + 1
    for c in cases:
        if (s := signature(c)) not in seen:
            seen.add(s)
            union.append(SweepCase(nxt, c.inputs))
            nxt += 1
    return union, defaults
