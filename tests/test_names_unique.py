"""One name, one class: no class name is defined in two modules of the package (a configuration class and
the runtime class that uses it, e.g. ``config.Autopilot`` and ``control.autopilot.law.AutopilotLaw``, are
told apart by name).  An alias kept for an old name is an assignment, not a class, and is allowed."""
from __future__ import annotations

import ast
from collections import defaultdict
from pathlib import Path

import slung_mj

PKG = Path(slung_mj.__file__).resolve().parent


def class_modules(sources: dict[str, str]) -> dict[str, list[str]]:
    """Class name -> the modules (of ``sources``: module name -> source text) that define a class of that
    name, at any depth, where there are two or more."""
    where: dict[str, set[str]] = defaultdict(set)
    for module, text in sources.items():
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.ClassDef):
                where[node.name].add(module)
    return {name: sorted(mods) for name, mods in where.items() if len(mods) > 1}


def _package_sources() -> dict[str, str]:
    return {".".join(p.relative_to(PKG).with_suffix("").parts): p.read_text() for p in sorted(PKG.rglob("*.py"))}


def test_the_check_finds_a_name_defined_twice():
    found = class_modules({"a": "class Envelope:\n    pass\n", "b": "def f():\n    class Envelope: ...\n",
                           "c": "from a import Envelope as E\nEnvelope = E\n"})
    assert found == {"Envelope": ["a", "b"]}


def test_no_class_name_is_defined_in_two_modules():
    sources = _package_sources()
    assert len(sources) > 50  # the whole package was read
    dup = class_modules(sources)
    assert not dup, "class names defined in more than one module:\n" + "\n".join(
        f"  {name}: {', '.join(mods)}" for name, mods in sorted(dup.items()))


def test_renamed_runtime_classes_keep_their_old_names_as_aliases():
    from slung_mj.control.autopilot import law
    from slung_mj.runs import runner
    from slung_mj.runs.effects import EnvelopeMonitor

    assert law.Autopilot is law.AutopilotLaw and law.AutopilotLaw.__name__ == "AutopilotLaw"
    assert runner.Envelope is EnvelopeMonitor
