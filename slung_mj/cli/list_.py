"""list the scenarios, one line each

List the scenarios, one line each.
"""
from __future__ import annotations

from .options import add_command


def register(sub) -> None:
    # the module is list_ because a submodule named list would rebind the builtin in the package's namespace
    add_command(sub, "list", __doc__, execute)


def execute(args) -> int:
    from ..runs import scenario

    found = scenario.available()
    width = max(map(len, found), default=0)
    for name, sc in found.items():
        print(f"{name:{width}s}  {sc.description}")
    return 0
