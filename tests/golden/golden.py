"""Golden runs: the behaviour the package must keep across refactoring, in two tiers.

Each case is a command-line run; each array of its ``trajectory.npz`` (or each key of its JSON output) is
kept two ways:

* **bit-identical**: a SHA-256 of its dtype, shape and bytes, in ``hashes.json``, with the build it was
  recorded on (:func:`build`: the MuJoCo, NumPy, SciPy and Python versions, and the machine's architecture,
  C library and the CPU features NumPy dispatches on, since another build or CPU may round differently).
  ``constraints.txt`` installs that build (the README's test command uses it); on another build this tier
  skips and says why;
* **within tolerance**: the arrays themselves, decimated to one row a second, in ``reference.npz``, compared
  on any supported build to :data:`RTOL` of each array's largest magnitude.  A perturbation of 1e-13 of the
  air density moves the hover case by at most 6e-12 of each channel's scale (rounding is not amplified in
  these closed-loop runs), so RTOL = 1e-7 leaves five orders of magnitude for another build's rounding and
  still catches any change of the physics.

``python tests/golden/golden.py --write`` records both; ``tests/runs/test_golden.py`` compares.  A deliberate
change of a number is recorded again with ``--write`` and named in the commit.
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


#: the tolerance tier's bound, relative to each array's largest finite magnitude (see the module docstring)
RTOL = 1e-7
#: rows of a run's trajectory kept in reference.npz: one a second at the runs' 50 Hz log rate
DECIMATE = 50
REFERENCE = HERE / "reference.npz"


def versions() -> dict[str, str]:
    """The build the numbers depend on: library versions, and the machine (architecture, C library, the CPU
    features NumPy's kernels dispatch on: another set may round a transcendental function differently)."""
    import platform

    import mujoco
    import scipy

    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # pragma: no cover - another NumPy layout
        features = {}
    cpu = ",".join(sorted(k for k, on in features.items() if on))
    return {"mujoco": mujoco.__version__, "numpy": np.__version__, "scipy": scipy.__version__,
            "python": sys.version.split()[0],
            "machine": f"{platform.machine()} {'-'.join(platform.libc_ver())}",
            "cpu_features": hashlib.sha256(cpu.encode()).hexdigest()[:12]}


def run_arrays(name: str) -> dict[str, np.ndarray | object]:
    """The outputs of one case: array name -> array (a run's trajectory.npz), or JSON key -> value."""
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
                return {k: z[k] for k in sorted(z.files) if not k.startswith("__")}
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            rc = main(args)
        if rc != 0:
            raise RuntimeError(f"{name}: exit status {rc}")
        return dict(sorted(json.loads(buf.getvalue()).items()))


def digests(name: str, outputs: dict) -> dict[str, str]:
    """Hashes of one case's outputs: array name (or JSON key) -> digest."""
    if CASES[name][0] == "run":
        return {k: _digest_array(v) for k, v in outputs.items()}
    return {k: _digest_json(v) for k, v in outputs.items()}


def run_case(name: str) -> dict[str, str]:
    """Hashes of one case: array name (or JSON key) -> digest."""
    return digests(name, run_arrays(name))


def reference_arrays(name: str, outputs: dict) -> dict[str, np.ndarray]:
    """The numeric outputs of one case as the tolerance tier keeps them (``CASE/NAME`` -> float array): a
    run's arrays every :data:`DECIMATE` rows and the last row; a JSON output's numeric values (null: NaN)."""
    out = {}
    for k, v in outputs.items():
        if CASES[name][0] == "run":
            a = np.asarray(v, dtype=float)
            out[f"{name}/{k}"] = np.concatenate([a[::DECIMATE], a[-1:]]) if a.shape[0] else a
            continue
        try:
            a = np.array(v, dtype=float)  # None (null) -> NaN
        except (TypeError, ValueError):  # text (mode names): the bit tier keeps it
            continue
        out[f"{name}/{k}"] = a
    return out


def within_tolerance(ref: np.ndarray, got: np.ndarray) -> float | None:
    """The largest difference of ``got`` from ``ref`` over :data:`RTOL` times ``ref``'s largest finite
    magnitude (<= 1 passes), or None if the shapes or the NaN patterns differ."""
    if ref.shape != got.shape or not np.array_equal(np.isnan(ref), np.isnan(got)):
        return None
    finite = np.isfinite(ref)
    if not finite.any():
        return 0.0
    scale = float(np.max(np.abs(ref[finite]))) or 1.0
    return float(np.max(np.abs(got[finite] - ref[finite]))) / (RTOL * scale)


def compute(names=None) -> dict[str, dict]:
    """Each case's outputs (:func:`run_arrays`)."""
    return {n: run_arrays(n) for n in (names or CASES)}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", action="store_true", help="record the hashes and the reference arrays")
    p.add_argument("cases", nargs="*", help="only these cases (default all)")
    a = p.parse_args(argv)
    outputs = compute(a.cases or None)
    got = {n: digests(n, o) for n, o in outputs.items()}
    if a.write:
        if a.cases:
            raise SystemExit("--write records every case: give no case names")
        HASHES.write_text(json.dumps({"versions": versions(), "cases": got}, indent=1, sort_keys=True) + "\n")
        arrays = {}
        for n, o in outputs.items():
            arrays |= reference_arrays(n, o)
        np.savez_compressed(REFERENCE, **arrays)
        print(f"wrote {HASHES} and {REFERENCE}")
        return 0
    ref = json.loads(HASHES.read_text())
    bad = [f"{case}.{k}" for case, hs in got.items() for k in sorted(set(hs) | set(ref["cases"][case]))
           if hs.get(k) != ref["cases"][case].get(k)]
    same_build = versions() == ref["versions"]
    print(("bit-identical" if not bad else "changed: " + ", ".join(bad))
          + ("" if same_build else f" (recorded on {ref['versions']}, this is {versions()})"))
    with np.load(REFERENCE) as z:
        far = [k for n, o in outputs.items() for k, v in reference_arrays(n, o).items()
               if (r := within_tolerance(z[k], v)) is None or r > 1.0]
    print("within tolerance" if not far else "beyond tolerance: " + ", ".join(far))
    return 1 if far or (bad and same_build) else 0


if __name__ == "__main__":
    sys.exit(main())
