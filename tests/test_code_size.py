"""The code stays readable: no Python module over 600 lines, no function over 80 lines, no function above
cyclomatic complexity 20 (radon's measure, as the structure of dm_control and MuJoCo Menagerie keeps)."""
from __future__ import annotations

from pathlib import Path

from radon.complexity import cc_visit

import slung_mj

PKG = Path(slung_mj.__file__).resolve().parent
MAX_MODULE_LINES, MAX_FUNCTION_LINES, MAX_COMPLEXITY = 600, 80, 20
MODULES = sorted(p for p in PKG.rglob("*.py"))


def _blocks():
    """Every function and method of the package (radon lists a class's methods beside the class)."""
    seen = set()
    for path in MODULES:
        for block in cc_visit(path.read_text()):
            for b in (block, *getattr(block, "methods", ())):
                if type(b).__name__ == "Function" and (path, b.lineno) not in seen:
                    seen.add((path, b.lineno))
                    yield path, b


def test_modules_are_short():
    long = {str(p.relative_to(PKG)): n for p in MODULES if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES}
    assert not long, f"modules over {MAX_MODULE_LINES} lines: {long}"


def test_functions_are_short_and_simple():
    bad = []
    for path, b in _blocks():
        name = f"{path.relative_to(PKG)}:{b.lineno} {b.name}"
        if b.complexity > MAX_COMPLEXITY:
            bad.append(f"{name}: complexity {b.complexity}")
        if b.endline - b.lineno + 1 > MAX_FUNCTION_LINES:
            bad.append(f"{name}: {b.endline - b.lineno + 1} lines")
    assert not bad, "\n".join(bad)
