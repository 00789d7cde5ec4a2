"""Every JSON slung-mj writes is strict (RFC 8259): no bare NaN or Infinity, which strict parsers reject;
a value that is not finite or not defined is ``null``."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from slung_mj.cli import main
from slung_mj.files import dumps, to_json


def strict_loads(text: str):
    def refuse(name):
        raise ValueError(f"non-standard JSON constant {name}")
    return json.loads(text, parse_constant=refuse)


def test_dumps_writes_null_for_non_finite_numbers():
    obj = {"a": math.nan, "b": [math.inf, -math.inf, 1.5], "c": np.float64("nan"), "d": np.array([1.0, np.nan]),
           "e": (np.int64(3), np.bool_(True)), "f": "NaN"}
    assert strict_loads(dumps(obj)) == {"a": None, "b": [None, None, 1.5], "c": None, "d": [1.0, None],
                                        "e": [3, True], "f": "NaN"}
    assert to_json(2.5) == 2.5


@pytest.mark.parametrize("args", [
    ["trim", "--json"],  # no load: the tension and cable angles are not defined
    ["linearize", "--model", "helicopter", "--json"],
    ["run", "--duration", "1s", "--set", "load.kind=none", "--no-mcap", "--no-rrd", "--json"],
])
def test_command_json_is_strict(args, tmp_path, capsys):
    if args[0] == "run":
        args = [*args, "--out", str(tmp_path)]
    assert main(args) == 0
    out = strict_loads(capsys.readouterr().out)
    if args[0] == "trim":
        assert out["tension"] is None
    if args[0] == "run":
        assert out["max_cable_angle_deg"] is None
        (folder,) = tmp_path.iterdir()
        for name in ("summary.json", "config.json"):
            strict_loads((folder / name).read_text())
