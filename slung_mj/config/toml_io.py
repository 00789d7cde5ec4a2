"""Configurations in and out: airframe TOML files, :func:`make_config`, ``--set`` overrides (:func:`override`),
the dotted field names' units (:func:`field_unit`), and the round trip :func:`to_dict` / :func:`from_dict`.

Which class a table builds is read from the resolved type hints of the class that holds it, so the sections
of a :class:`~slung_mj.config.run.Config` are written down once, as its fields.
"""
from __future__ import annotations

import dataclasses
import math
import re
import tomllib
import typing
from dataclasses import fields, is_dataclass
from pathlib import Path
from typing import Any

from ..units import UnitError, parse_quantity
from .airframe import Airframe
from .base import ConfigError, _did_you_mean, _hints, _item_class, _short, _without_none, validate
from .run import Config

AIRFRAME_DIR = Path(__file__).resolve().parent.parent / "airframes"
BUILTIN_AIRFRAMES = ("bo105", "lynx", "puma")
MAX_AIRFRAME_BYTES = 1_000_000

#: the sections of a Config besides its airframe: name -> configuration class (sling, load, hook, ...)
SECTIONS: dict[str, type] = {f.name: _item_class(_hints(Config)[f.name]) for f in fields(Config)
                             if f.name != "airframe" and _item_class(_hints(Config)[f.name]) is not None}
#: the plain fields of a Config, given with its sections
SETTINGS = tuple(f.name for f in fields(Config) if f.name != "airframe" and f.name not in SECTIONS)


# ----------------------------------------------------------------------------- TOML and dicts


def _from_dict(cls, data: dict, path: str):
    """Build dataclass ``cls`` from a TOML table, rejecting unknown keys."""
    if not isinstance(data, dict):  # e.g. main_rotor = 5, or a list of numbers where tables belong
        raise ConfigError(f"{path.rstrip('.')} = {_short(data)}: expected a table of {cls.__name__} fields")
    names = {f.name: f for f in fields(cls)}
    unknown = set(data) - set(names)
    if unknown:
        key = sorted(unknown)[0]
        raise ConfigError(f"{path}{key}: unknown key{_did_you_mean(key, names)}; allowed: {', '.join(names)}")
    kwargs = {}
    for name, f in names.items():
        if name not in data:
            if f.default is dataclasses.MISSING:
                raise ConfigError(f"{path}{name}: missing ({f.metadata.get('doc', '')})")
            continue
        value = data[name]
        sub = _item_class(_hints(cls)[name])
        if sub is not None and isinstance(value, list):
            kwargs[name] = tuple(_from_dict(sub, v, f"{path}{name}[{i}].") for i, v in enumerate(value))
        elif sub is not None:
            kwargs[name] = _from_dict(sub, value, f"{path}{name}.")
        elif isinstance(value, list):
            kwargs[name] = tuple(float(v) if isinstance(v, (int, float)) else v for v in value)
        else:
            kwargs[name] = value
    return cls(**kwargs)


def load_airframe(name_or_path: str | Path) -> Airframe:
    """Load a built-in airframe by name (``bo105``, ``lynx``, ``puma``) or any TOML file with the same schema."""
    text = str(name_or_path)
    if text.lower() in BUILTIN_AIRFRAMES:
        path = AIRFRAME_DIR / f"{text.lower()}.toml"
    else:
        path = Path(text)
        if not path.suffix == ".toml" or not path.exists():
            raise ConfigError(f"airframe = {text!r}: unknown; allowed: {', '.join(BUILTIN_AIRFRAMES)} "
                              f"or the path of an airframe .toml file")
    # a FIFO or a device (/dev/zero) would hang or fill memory: only a regular file of sensible size is read
    if not path.is_file() or path.stat().st_size > MAX_AIRFRAME_BYTES:
        raise ConfigError(f"airframe file {path}: not a regular file of at most {MAX_AIRFRAME_BYTES // 1000} kB")
    try:
        # utf-8-sig: a byte-order mark (Windows editors write one) is not part of the TOML
        source = path.read_text(encoding="utf-8-sig")
        data = tomllib.loads(source)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"airframe file {path}: not valid TOML ({exc})") from None
    except UnicodeDecodeError:
        raise ConfigError(f"airframe file {path}: not a text (UTF-8) file") from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        raise ConfigError(f"airframe file {path}: arrays or inline tables nested too deeply to read") from None
    data.pop("source", None)
    try:
        af = _from_dict(Airframe, data.get("airframe", data), "airframe.")
        validate(af, "airframe.")
    except RecursionError:  # a value nested too deeply even to print in the message
        raise ConfigError(f"airframe file {path}: a value nested too deeply (an airframe's are numbers, text "
                          f"and lists of numbers)") from None
    except ConfigError as exc:
        if path.parent == AIRFRAME_DIR:
            raise
        m = re.search(r"airframe\.([\w.\[\]]+) =", str(exc))
        line = _toml_line(source, m.group(1)) if m else None
        raise ConfigError(f"airframe file {path}{f', line {line}' if line else ''}: {exc}") from None
    return af


def _toml_line(text: str, field: str) -> int | None:
    """The line (1-based) of TOML ``text`` that sets ``field`` (``mass``, ``main_rotor.omega``,
    ``surfaces[1].area``; optionally under an ``[airframe]`` table), or None."""
    want = [(name, int(i) if i else None) for name, i in re.findall(r"([A-Za-z_][\w-]*)(?:\[(\d+)\])?", field)]
    current: list[tuple[str, int | None]] = []
    counts: dict[str, int] = {}
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if m := re.match(r"\[\[\s*([\w.-]+)\s*\]\]", line):
            names = m.group(1).split(".")
            counts[m.group(1)] = counts.get(m.group(1), -1) + 1
            current = [(n, None) for n in names[:-1]] + [(names[-1], counts[m.group(1)])]
        elif m := re.match(r"\[\s*([\w.-]+)\s*\]", line):
            current = [(n, None) for n in m.group(1).split(".")]
        elif m := re.match(r"([\w.-]+)\s*=", line):
            path = current + [(n, None) for n in m.group(1).split(".")]
            if path and path[0] == ("airframe", None):
                path = path[1:]
            if path == want:
                return number
    return None


def _section(key: str, data: dict) -> Any:
    """Section ``key`` of a Config built from a dict of its fields (lists as tuples)."""
    return _from_dict(SECTIONS[key], {k: tuple(v) if isinstance(v, list) else v for k, v in data.items()}, key + ".")


def make_config(airframe: str | Path | Airframe = "bo105", **sections) -> Config:
    """A validated :class:`Config`; ``sections`` are dataclass instances or dicts of fields."""
    af = airframe if isinstance(airframe, Airframe) else load_airframe(airframe)
    kwargs = {}
    for key, value in sections.items():
        if key in SETTINGS:
            kwargs[key] = value
        elif key not in SECTIONS:
            hint = _did_you_mean(key.split(".")[0], [*SECTIONS, "airframe", *SETTINGS])
            raise ConfigError(f"{key}: unknown section{hint}; allowed: airframe, {', '.join(SECTIONS)}, "
                              f"{', '.join(SETTINGS)}")
        else:
            kwargs[key] = _section(key, value) if isinstance(value, dict) else value
    cfg = Config(airframe=af, **kwargs)
    validate(cfg)
    return cfg


def from_dict(data: dict) -> Config:
    """The inverse of :func:`to_dict` for a whole :class:`Config` (e.g. read back from a log's metadata)."""
    af = _from_dict(Airframe, data["airframe"], "airframe.")
    kwargs = {k: _section(k, data[k]) for k in SECTIONS if k in data}
    cfg = Config(airframe=af, seed=int(data.get("seed", 0)), controller=data.get("controller", "stabiliser"),
                 **kwargs)
    validate(cfg)
    return cfg


def to_dict(obj: Any) -> Any:
    """A configuration as plain JSON-able data (for summaries and log metadata)."""
    if is_dataclass(obj):
        return {f.name: to_dict(getattr(obj, f.name)) for f in fields(obj)}
    if isinstance(obj, tuple):
        return [to_dict(v) for v in obj]
    return obj


# ----------------------------------------------------------------------------- --set overrides


def _dimension(meta: Any) -> str | None:
    """The dimension a field's quantity strings must have; None for a pure number (no unit suffix)."""
    unit = meta.get("unit", "dimensionless")
    return None if unit in ("dimensionless", "1/rad") else unit


def _numbers(text: str, dim: str | None) -> tuple[float, ...]:
    """``"1, 2, 3"``, ``"[1,2,3]"`` or ``"(1m, 2m, 3ft)"`` as SI numbers."""
    return tuple(parse_quantity(p, dim) for p in text.strip().strip("[]()").split(","))


def _parse_value(path: str, text: str, f: dataclasses.Field, hint: Any) -> Any:
    """``--set`` text for field ``f`` (type hint ``hint``), as the value the field holds (SI)."""
    meta, hint, dim = f.metadata, _without_none(hint), _dimension(f.metadata)
    try:
        if meta.get("choices"):
            return text.strip().lower()
        if hint is bool:
            low = text.strip().lower()
            if low in ("1", "true", "yes", "on"):
                return True
            if low in ("0", "false", "no", "off"):
                return False
            raise ConfigError(f"{path} = {text!r}: expected true or false")
        if meta.get("length") and len(text.strip().strip("[]()").split(",")) != meta["length"]:
            raise ConfigError(f"{path} = {text!r}: expected {meta['length']} comma-separated values")
        if meta.get("length") or typing.get_origin(hint) is tuple:
            return _numbers(text, dim)  # a vector, or a list of any length
        if hint is str:
            return text
        value = parse_quantity(text, dim)
        if hint is int and (not math.isfinite(value) or value != int(value)):
            raise ConfigError(f"{path} = {text!r}: expected a whole number")
        return int(value) if hint is int else value
    except UnitError as exc:
        raise ConfigError(f"{path}: {exc}") from None


def override(cfg: Config, assignments: list[str] | dict[str, str]) -> Config:
    """Apply ``key=value`` overrides by dotted field name; return a new validated Config.

    ``airframe=NAME_OR_PATH`` replaces the airframe; ``airframe.main_rotor.omega=42``
    changes one field.  Values take unit suffixes (``60kt``, ``1100lb``, ``50ft``).
    """
    items = list(assignments.items()) if isinstance(assignments, dict) else [_split(a) for a in assignments]
    # a new airframe first, so that airframe.<field> overrides given with it apply to it, in any order
    items = [kv for kv in items if kv[0].strip() == "airframe"] + [kv for kv in items if kv[0].strip() != "airframe"]
    for key, text in items:
        key = key.strip()
        if key == "airframe":
            cfg = dataclasses.replace(cfg, airframe=load_airframe(text.strip()))
            continue
        if key.startswith("hook.position[") and cfg.hook.position is None:
            # one element of the hook's position: the others are the airframe's hook, which None stands for
            cfg = dataclasses.replace(cfg, hook=dataclasses.replace(cfg.hook, position=cfg.airframe.hook_position))
        cfg = _set_path(cfg, key.split("."), text, key, "")
    validate(cfg)
    return cfg


def _split(assignment: str) -> tuple[str, str]:
    if "=" not in assignment:
        raise ConfigError(f"--set {assignment!r}: expected key=value, e.g. load.mass=900kg")
    key, _, value = assignment.partition("=")
    return key, value


def _key(part: str, full: str) -> tuple[str, int | None]:
    """``"surfaces[1]"`` -> ``("surfaces", 1)``; ``"mass"`` -> ``("mass", None)``."""
    if not (part.endswith("]") and "[" in part):
        return part, None
    name, _, idx = part[:-1].partition("[")
    try:
        return name, int(idx)
    except ValueError:
        raise ConfigError(f"--set {full}: {name}[{idx}]: an element's index is a whole number, e.g. "
                          f"{name}[0]") from None


def _set_path(obj: Any, parts: list[str], text: str, full: str, prefix: str) -> Any:
    """``obj`` with the field that dotted ``parts`` name set from ``text`` (``full``: the whole key, for
    messages; ``prefix``: the dotted path of ``obj`` in it)."""
    name, index = _key(parts[0], full)
    names = {f.name: f for f in fields(obj)}
    if name not in names:
        raise ConfigError(f"--set {full}: unknown key {prefix}{name}{_did_you_mean(name, names)}; "
                          f"allowed here: {', '.join(names)}")
    f, current = names[name], getattr(obj, name)
    if index is not None:
        value = _set_element(f, current, index, parts, text, full, prefix)
    elif len(parts) > 1:
        if not is_dataclass(current):
            raise ConfigError(f"--set {full}: {name} has no fields")
        value = _set_path(current, parts[1:], text, full, f"{prefix}{name}.")
    elif is_dataclass(current):
        raise ConfigError(f"--set {full}: {name} is a section; "
                          f"set one of its fields, e.g. {full}.{fields(current)[0].name}")
    else:
        value = _parse_value(full, text, f, _hints(type(obj))[name])
    return dataclasses.replace(obj, **{name: value})


def _set_element(f: dataclasses.Field, current: Any, index: int, parts: list[str], text: str, full: str,
                 prefix: str) -> tuple:
    """The tuple ``current`` of field ``f`` with element ``index`` set: a number of a vector
    (``hook.position[2]=1.5m``) or a field of one of a tuple of sections (``surfaces[1].area=2``)."""
    name, vector = f.name, bool(f.metadata.get("length"))
    if current is None and vector:
        raise ConfigError(f"--set {full}: {name} is not set yet; set the whole vector first, e.g. "
                          f"{prefix}{name}=0,0,1")
    if not isinstance(current, tuple) or not (0 <= index < len(current)):
        raise ConfigError(f"--set {full}: {name} has no element [{index}]")
    if len(parts) == 1 and vector:
        try:
            item = parse_quantity(text, _dimension(f.metadata))
        except UnitError as exc:
            raise ConfigError(f"{full}: {exc}") from None
    elif len(parts) == 1:
        raise ConfigError(f"--set {full}: name a field of {name}[{index}]")
    elif not is_dataclass(current[index]):
        raise ConfigError(f"--set {full}: {name}[{index}] has no fields")
    else:
        item = _set_path(current[index], parts[1:], text, full, f"{prefix}{name}[{index}].")
    return current[:index] + (item,) + current[index + 1:]


def field_unit(cfg: Config, key: str) -> str:
    """The unit dimension (``mass``, ``length``, ...) of the configuration field with dotted name ``key``."""
    obj: Any = cfg
    meta: Any = {}
    for part in key.split("."):
        name, _, idx = part.partition("[")
        if not is_dataclass(obj) or name not in {f.name for f in fields(obj)}:
            raise ConfigError(f"{key}: unknown configuration field")
        meta = {f.name: f for f in fields(obj)}[name].metadata
        obj = getattr(obj, name)
        if idx:
            # an element has its vector's unit; a vector whose default is computed (hook.position: None until
            # the airframe gives it) has no elements to index yet, and needs none for its unit
            try:
                obj = None if obj is None else obj[int(idx.rstrip("]"))]
            except (ValueError, IndexError, TypeError):
                raise ConfigError(f"{key}: no element [{idx} in {name}") from None
    return meta.get("unit", "dimensionless")
