"""Stability sweep speed: 20 trimmed and linearised configurations (target: under 30 s on 2 cores).

Run: python benchmarks/sweep.py
"""
from __future__ import annotations

import time

import numpy as np

from slung_mj import make_config, override
from slung_mj.studies.stability import sweep


def main() -> None:
    base = override(make_config("lynx"), ["sling.kind=rigid", "load.kind=point"])
    t0 = time.perf_counter()
    s = sweep(base, "load.mass", np.linspace(200, 900, 20))
    dt = time.perf_counter() - t0
    print(f"20 configurations (Lynx, rigid sling, 13-state model): {dt:.2f} s, {dt / 20 * 1e3:.0f} ms each")
    base = override(make_config("bo105"), ["sling.kind=chain", "load.kind=point"])
    t0 = time.perf_counter()
    sweep(base, "load.mass", np.linspace(200, 900, 20), model="full")
    dt = time.perf_counter() - t0
    print(f"20 configurations (Bo105, 8-link chain, full 82-state model): {dt:.2f} s, {dt / 20 * 1e3:.0f} ms each")
    del s


if __name__ == "__main__":
    main()
