"""Record each test's duration for the ``slow`` marker (see conftest.py): run the whole suite with
``python -m pytest --junitxml=/tmp/junit.xml`` and then ``python tests/durations.py /tmp/junit.xml``, which
writes ``tests/durations.json`` (test id without its folder -> seconds, as measured on the machine that ran
it). Tests that are not in the file yet count as fast until it is recorded again."""
from __future__ import annotations

import json
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

HERE = Path(__file__).resolve().parent


def test_key(classname: str, name: str) -> str:
    """``module.py::[Class::]name`` of a JUnit test case: the module's file name without its folder, so that
    a test keeps its duration when its file moves (the test files' names are unique)."""
    parts = classname.split(".")
    i = max(k for k, p in enumerate(parts) if p.startswith("test_"))
    return "::".join([parts[i] + ".py", *parts[i + 1:], name])


def main(junit: str) -> None:
    out = {}
    for case in ET.parse(junit).getroot().iter("testcase"):
        out[test_key(case.get("classname"), case.get("name"))] = round(float(case.get("time")), 3)
    (HERE / "durations.json").write_text(json.dumps(dict(sorted(out.items())), indent=0) + "\n")
    print(f"{len(out)} durations, {sum(out.values()):.0f} s in all")


if __name__ == "__main__":
    main(sys.argv[1])
