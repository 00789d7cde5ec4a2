"""The parser of ``_hotpath_fields.h``, the compiled force callback's one declaration (see
:mod:`slung_mj.model.hotpath`): its integer constants and its X-macro field lists, and the ctypes Structures
made from them.  It reads exactly the C that the header's own comment allows, and refuses anything else."""
from __future__ import annotations

import ast
import ctypes
import re

_ENTRY = re.compile(r"\b(X|X1|X2)\(([^()]*)\)")
_NAME = re.compile(r"[A-Za-z_]\w*")


class HeaderError(ValueError):
    """``_hotpath_fields.h`` holds something its Python parser does not read."""


def _integer(text: str, constants: dict[str, int], where: str) -> int:
    """An integer, or a sum or product of integers and constants (the header's dimensions and #defines)."""
    def value(node: ast.AST) -> int:
        if isinstance(node, ast.Constant) and type(node.value) is int:
            return node.value
        if isinstance(node, ast.Name) and node.id in constants:
            return constants[node.id]
        if isinstance(node, ast.BinOp) and isinstance(node.op, (ast.Add, ast.Mult)):
            return value(node.left) + value(node.right) if isinstance(node.op, ast.Add) \
                else value(node.left) * value(node.right)
        raise HeaderError(f"{where}: {text.strip()!r} is not an integer, a constant defined above, or their sum "
                          "or product")
    try:
        return value(ast.parse(text.strip(), mode="eval").body)
    except SyntaxError:
        raise HeaderError(f"{where}: {text.strip()!r} is not an integer expression") from None


def parse_header(text: str) -> tuple[dict[str, int], dict[str, list[tuple[str, str, tuple[int, ...]]]]]:
    """``_hotpath_fields.h`` read: (its integer constants by name, its field lists by macro name, each a list
    of (type, name, dimensions), dimensions () for a scalar).  Raises HeaderError for what it does not read."""
    text = re.sub(r"/\*.*?\*/", " ", text.replace("\\\n", " "), flags=re.S)
    constants: dict[str, int] = {}
    lists: dict[str, list[tuple[str, str, tuple[int, ...]]]] = {}
    for line in text.splitlines():
        line = line.strip()
        if not line.startswith("#define"):
            continue
        m = re.fullmatch(r"#define\s+(\w+)\(X, X1, X2\)\s+(.*)", line)
        if m:
            entries, names = [], set()
            body = m.group(2)
            for kind, args in _ENTRY.findall(body):
                parts = [a.strip() for a in args.split(",")]
                if len(parts) != {"X": 2, "X1": 3, "X2": 4}[kind]:
                    raise HeaderError(f"{m.group(1)}: {kind}({args}) has {len(parts)} arguments")
                type_, name, *dims = parts
                if not _NAME.fullmatch(name) or name in names:
                    raise HeaderError(f"{m.group(1)}: field name {name!r} is not a C name, or repeated")
                names.add(name)
                entries.append((type_, name, tuple(_integer(d, constants, f"{m.group(1)}.{name}") for d in dims)))
            if _ENTRY.sub("", body).strip():
                raise HeaderError(f"{m.group(1)}: {(_ENTRY.sub('', body).strip())[:60]!r} is no X, X1 or X2 entry")
            lists[m.group(1)] = entries
            continue
        m = re.fullmatch(r"#define\s+(\w+)\s+(.+)", line)
        if m:
            constants[m.group(1)] = _integer(m.group(2), constants, m.group(1))
    return constants, lists


def structure(name: str, entries, types: dict[str, type]) -> type[ctypes.Structure]:
    """A ctypes Structure of the header's ``entries`` (from :func:`parse_header`), ``types`` the ctypes of the
    header's type names."""
    fields = []
    for type_, field, dims in entries:
        if type_ not in types:
            raise HeaderError(f"{name}.{field}: type {type_!r} is none of {', '.join(types)}")
        t = types[type_]
        for n in reversed(dims):  # double x[n][m] is (c_double * m) * n
            t = t * n
        fields.append((field, t))
    return type(name, (ctypes.Structure,), {"_fields_": fields, "__doc__": f"``{name}`` of ``_hotpath_fields.h``."})
