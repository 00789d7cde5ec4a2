"""Behaviour kept across refactoring (tests/golden/golden.py): bit for bit on the build the hashes were recorded
on, and within golden.RTOL of the reference arrays on any supported build."""
import functools
import json
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "golden"))
import golden  # noqa: E402

REF = json.loads(golden.HASHES.read_text())


@functools.cache
def outputs(case: str) -> dict:
    return golden.run_arrays(case)


@pytest.mark.parametrize("case", sorted(golden.CASES))
def test_bit_identical(case):
    if golden.versions() != REF["versions"]:
        pytest.skip(f"hashes recorded on {REF['versions']}, running on {golden.versions()}: another build may "
                    "round differently (install with -c constraints.txt, as the README's test command does; "
                    "re-record with tests/golden/golden.py --write); the tolerance tier still runs")
    got = golden.digests(case, outputs(case))
    ref = REF["cases"][case]
    changed = sorted(k for k in set(got) | set(ref) if got.get(k) != ref.get(k))
    assert not changed, f"{case}: arrays or keys changed: {changed}"


@pytest.mark.parametrize("case", sorted(golden.CASES))
def test_within_tolerance(case):
    with np.load(golden.REFERENCE) as z:
        ref = {k: z[k] for k in z.files if k.startswith(f"{case}/")}
    got = golden.reference_arrays(case, outputs(case))
    assert set(got) == set(ref), sorted(set(got) ^ set(ref))
    far = {k: golden.within_tolerance(ref[k], v) for k, v in got.items()}
    far = {k: r for k, r in far.items() if r is None or r > 1.0}
    assert not far, (f"{case}: beyond {golden.RTOL:g} of each array's scale (the ratio to the bound; None: the "
                     f"shape or the NaNs differ): {far}")


def test_tolerance_is_a_real_bound():
    """The comparison fails for a change of 2 RTOL of the scale and passes for half of it."""
    ref = np.array([1.0, -2.0, np.nan, 0.5])
    assert golden.within_tolerance(ref, ref + np.array([0, 2 * 2e-7, np.nan, 0])) > 1.0
    assert golden.within_tolerance(ref, ref + np.array([0, 0.5 * 2e-7, np.nan, 0])) <= 1.0
    assert golden.within_tolerance(ref, np.array([1.0, -2.0, 0.0, 0.5])) is None  # a NaN that became a number
