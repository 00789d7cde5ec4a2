"""Golden hashes: the behaviour the package must keep bit for bit across refactoring.

Each case is a command-line run; each array of its ``trajectory.npz`` (or each key of its JSON output) is
reduced to a SHA-256 of its dtype, shape and bytes.  ``python tests/golden/golden.py --write`` records
them in ``hashes.json`` (with the library versions, since another MuJoCo or NumPy build may round
differently); ``tests/test_golden.py`` compares.  A deliberate change of a number is recorded again
with ``--write`` and named in the commit.
"""
from __future__ import annotations

import argparse
import contextlib
import hashlib
import io
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
HASHES = HERE / "hashes.json"

#: name -> command-line arguments (``run`` cases write a trajectory.npz; the others print JSON)
CASES: dict[str, list[str]] = {
    "run-hover": ["run", "hover"],
    "run-cruise": ["run", "cruise"],
    "run-pickup": ["run", "pickup"],
    "run-hover-chain": ["run", "hover", "--set", "sling.kind=chain"],
    "run-hover-rigid-box": ["run", "hover", "--set", "sling.kind=rigid", "--set", "load.kind=box"],
    "run-hover-puma": ["run", "hover", "--set", "airframe=puma"],
    "linearize-80kt-slung": ["linearize", "--speed", "80kt", "--model", "slung", "--set", "sling.kind=rigid",
                             "--set", "load.kind=point", "--json"],
    "trim-100kt": ["trim", "--speed", "100kt", "--json"],
}


def _digest_array(a: np.ndarray) -> str:
    a = np.ascontiguousarray(a)
    h = hashlib.sha256(f"{a.dtype.str}{a.shape}".encode())
    h.update(a.tobytes())
    return h.hexdigest()[:20]


def _digest_json(obj) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True).encode()).hexdigest()[:20]


def versions() -> dict[str, str]:
    import mujoco
    import scipy

    return {"mujoco": mujoco.__version__, "numpy": np.__version__, "scipy": scipy.__version__,
            "python": sys.version.split()[0]}


def run_case(name: str) -> dict[str, str]:
    """Hashes of one case: array name (or JSON key) -> digest."""
    from slung_mj.cli import main

    args = list(CASES[name])
    with tempfile.TemporaryDirectory() as tmp:
        if args[0] == "run":
            args += ["--out", tmp, "--no-mcap", "--no-rrd", "--no-progress"]
            with contextlib.redirect_stdout(io.StringIO()):
                rc = main(args)
            if rc != 0:
                raise RuntimeError(f"{name}: exit status {rc}")
            (npz,) = Path(tmp).glob("*/trajectory.npz")
            with np.load(npz) as z:
                return {k: _digest_array(z[k]) for k in sorted(z.files) if not k.startswith("__")}
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            rc = main(args)
        if rc != 0:
            raise RuntimeError(f"{name}: exit status {rc}")
        out = json.loads(buf.getvalue())
        return {k: _digest_json(v) for k, v in sorted(out.items())}


def compute(names=None) -> dict[str, dict[str, str]]:
    return {n: run_case(n) for n in (names or CASES)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", action="store_true", help="record the hashes in hashes.json")
    p.add_argument("cases", nargs="*", help="only these cases (default all)")
    a = p.parse_args(argv)
    got = compute(a.cases or None)
    if a.write:
        HASHES.write_text(json.dumps({"versions": versions(), "cases": got}, indent=1, sort_keys=True) + "\n")
        print(f"wrote {HASHES}")
        return 0
    ref = json.loads(HASHES.read_text())
    bad = [f"{case}.{k}" for case, hs in got.items() for k in sorted(set(hs) | set(ref["cases"][case]))
           if hs.get(k) != ref["cases"][case].get(k)]
    print("bit-identical" if not bad else "changed: " + ", ".join(bad))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
