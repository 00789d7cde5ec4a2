"""pytest's configuration: the rendering backend for the tests that render, and the shared fixtures (the
shared helper functions are in ``helpers.py``)."""
from __future__ import annotations

import os

# offscreen rendering: MuJoCo reads this when it is first imported, which happens below
os.environ.setdefault("MUJOCO_GL", "osmesa")
os.environ.setdefault("PYOPENGL_PLATFORM", os.environ["MUJOCO_GL"] if os.environ["MUJOCO_GL"] != "glfw" else "")

import json
from pathlib import Path

import pytest

#: a test is ``slow`` when its recorded duration (tests/durations.json, written by tests/durations.py) is
#: longer than this [s]: ``pytest -m "not slow"`` is then about a minute on two cores
SLOW_S = 0.5
_DURATIONS = json.loads((Path(__file__).resolve().parent / "durations.json").read_text())


def pytest_collection_modifyitems(config, items):
    """Mark each test ``slow`` (by its recorded duration), ``compiled`` (it tests the compiled force callback
    against the Python one) and ``golden`` (the golden runs), as pyproject.toml declares the markers."""
    for item in items:
        name = Path(item.nodeid.split("::")[0]).name
        key = "::".join([name, *item.nodeid.split("::")[1:]])
        if _DURATIONS.get(key, 0.0) > SLOW_S:
            item.add_marker(pytest.mark.slow)
        if name.startswith("test_hotpath"):
            item.add_marker(pytest.mark.compiled)
        if name == "test_golden.py":
            item.add_marker(pytest.mark.golden)


@pytest.fixture(scope="session")
def padfield_reference():
    """Padfield's hover matrices, read from the package's data (the one copy, cited in its header)."""
    from slung_mj.studies.validation import reference_data

    return reference_data()
