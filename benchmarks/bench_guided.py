"""Throughput of guided flight. Run: python benchmarks/bench_guided.py [N]

N guided drops of the standard system from 25,000 ft (7,620 m) over sea-level ground, each
from its own offset, flown in one compiled batch with the guidance inside the kernel, in the
touchdown-only mode; beside them the same drops flown with the brakes held at zero for as
long (the guidance's overhead).
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from ramair.dynamics.eom import S6
from ramair.dynamics.integrate import simulate
from ramair.dynamics.protocol import build_model
from ramair.environment import Environment
from ramair.mission.flight import fly, guidance_params
from ramair.mission.settings import GuidanceSettings
from ramair.system import load_system

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main(n: int = 1000) -> None:
    system = load_system(EXAMPLES / "standard-300m2.toml")
    h0 = 7620.0
    model = build_model(system, "6dof", h0, environment=Environment(ground=0.0))
    gp = guidance_params(model, GuidanceSettings(), 0.0)
    rng = np.random.default_rng(3)
    x0, _ = model.equilibrium(0.0, h0, heading=math.pi)
    states = np.repeat(x0[None], n, axis=0)
    bearing = rng.uniform(0, 2 * np.pi, n)
    distance = rng.uniform(3000.0, 12000.0, n)
    states[:, S6.X], states[:, S6.Y] = distance * np.cos(bearing), distance * np.sin(bearing)
    states[:, S6.PSI] = bearing + np.pi
    fly(model, states[:2], gp, duration=10.0)  # compile or load
    t0 = time.perf_counter()
    f = fly(model, states, gp, duration=1500.0, touchdown_only=True)
    guided = time.perf_counter() - t0
    landed = f.status == 1
    flown = np.where(landed, f.stopped_at, 1500.0)
    steps = float(np.sum(flown) / 0.02)
    misses = np.array([f.touchdown(k).miss for k in np.flatnonzero(landed)])
    size = sum(a.nbytes for a in (f.states, f.brakes, f.phases, f.landing, f.guidance_state)) / n
    print(
        f"{n} guided drops from 7,620 m: {guided:.1f} s = {steps / guided:,.0f} steps/s "
        f"({steps:.2e} steps); {int(landed.sum())} landed, miss median {np.median(misses):.0f} m, "
        f"95 % {np.percentile(misses, 95):.0f} m; {size / 1000:.1f} kB a drop recorded"
    )
    t0 = time.perf_counter()
    simulate(model, states, float(np.max(flown)), dt=0.02, record_every=2500)
    free = time.perf_counter() - t0
    print(f"the same drops unguided, flown to the longest's time: {free:.1f} s")
    per_guided = guided / steps
    per_free = free / (n * np.max(flown) / 0.02)
    print(f"guidance overhead (per step flown): {per_guided / per_free - 1:+.0%}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1000)
