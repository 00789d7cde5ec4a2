"""Behaviour kept bit for bit: the golden runs' arrays against the hashes recorded in tests/golden/."""
import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "golden"))
import golden  # noqa: E402

REF = json.loads(golden.HASHES.read_text())


@pytest.mark.parametrize("case", sorted(golden.CASES))
def test_bit_identical(case):
    if golden.versions() != REF["versions"]:
        pytest.skip(f"hashes recorded with {REF['versions']}, running {golden.versions()}: "
                    "another build may round differently; re-record with tests/golden/golden.py --write")
    got = golden.run_case(case)
    ref = REF["cases"][case]
    changed = sorted(k for k in set(got) | set(ref) if got.get(k) != ref.get(k))
    assert not changed, f"{case}: arrays or keys changed: {changed}"
