"""Speed ratios measured in one run: full physics step vs bare mj_step, and the default run's real-time factor.

Run: python benchmarks/step.py [--steps N]
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import mujoco

from slung_mj import Simulator, hover_trim, make_config, override
from slung_mj.runs.runner import run_scenario
from slung_mj.runs.scenario import get

CASES = {
    "helicopter alone": ["load.kind=none"],
    "elastic tendon + point load": ["sling.kind=elastic", "load.kind=point"],
    "rigid tendon + box load": ["sling.kind=rigid", "load.kind=box"],
    "chain (8) + point load": ["sling.kind=chain", "load.kind=point"],
}


def _time_steps(m, d, n: int, repeat: int = 5) -> float:
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(m, d)
        best = min(best, time.perf_counter() - t)
    return best / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=4000)
    args = ap.parse_args()
    print(f"{'case':32s} {'bare us':>9s} {'full us':>9s} {'ratio':>7s}")
    for name, sets in CASES.items():
        sim = Simulator(override(make_config("bo105"), sets), altitude=200.0)
        hover_trim(sim, position=(0, 0, -200.0))
        state = mujoco.MjData(sim.model)
        mujoco.mj_copyData(state, sim.model, sim.data)
        full = _time_steps(sim.model, sim.data, args.steps)
        cb = mujoco.get_mjcb_control()
        mujoco.set_mjcb_control(None)
        try:
            bare = _time_steps(sim.model, state, args.steps)
        finally:
            mujoco.set_mjcb_control(cb)
        print(f"{name:32s} {bare * 1e6:9.2f} {full * 1e6:9.2f} {full / bare:7.2f}")
        sim.close()
    with tempfile.TemporaryDirectory() as tmp:
        res = run_scenario(get("hover"), out=Path(tmp), progress=False)
    print(f"default run (hover, {res.sim_time:.0f} s, CSV+NPZ logging): {res.sim_time / res.wall_time:.1f}x real time")


if __name__ == "__main__":
    main()
