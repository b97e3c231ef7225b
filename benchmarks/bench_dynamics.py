"""Throughput of the integrator, 6-DOF and 9-DOF. Run: python benchmarks/bench_dynamics.py [N]

Reports, for each model, the compile time (numba caches the compiled kernels on disk, so a
second process starts warm), one 600 s trajectory at dt = 0.02 s as a multiple of real time
(with the model's stable time step beside it) on the serial kernel it flies by default and
on the parallel one (`simulate(parallel=True)`), and a batch of N trajectories × 600 s
(default 1000) in trajectory-steps per second on all cores.

The machine this runs on is shared and its speed wanders by up to 2× within an hour, so a
fixed compiled workload (ten libm calls a point, the kind of arithmetic the derivative
does) is timed beside the figures: compare runs by it, not by the clock alone.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

from ramair.dynamics.inputs import ControlSchedule, Ramp
from ramair.dynamics.integrate import simulate
from ramair.dynamics.modes import stable_time_step
from ramair.dynamics.protocol import MODELS, build_model
from ramair.system import load_system

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


@njit
def _reference_work(xs):  # pragma: no cover - compiled
    acc = 0.0
    for a in xs:
        b, c = 1.1 * a, 0.9 * a
        acc += np.cos(a) + np.sin(a) + np.cos(b) + np.sin(b) + np.cos(c) + np.sin(c)
        acc += np.arctan2(a, 1.0 + b) + np.arctan2(b, 1.0 + c) + np.arctan2(c, 1.0 + a)
        acc += np.arcsin(0.3 * a)
    return acc


def machine_reference() -> float:
    """ns per point of `_reference_work` (lower is a faster machine; best of five)."""
    xs = np.random.default_rng(0).uniform(-0.5, 0.5, 1_000_000)
    _reference_work(xs[:10])
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        _reference_work(xs)
        best = min(best, time.perf_counter() - t0)
    return best / xs.size * 1e9


def bench(name: str, n: int) -> None:
    """The figures of the dynamics model `name` (MODELS)."""
    system = load_system(EXAMPLES / "standard-300m2.toml")
    # start high enough that no trajectory lands within the 600 s
    model = build_model(system, name, 7000.0)
    x0, _ = model.equilibrium(0.0, 7000.0)
    t0 = time.perf_counter()
    simulate(model, x0, 1.0, 0.02)
    print(
        f"[{name}] first call (compile, or load from the numba cache): "
        f"{time.perf_counter() - t0:.2f} s; stable time step {stable_time_step(model):.3f} s"
    )
    flare = ControlSchedule((Ramp(3.0, 1.7, np.radians(90.0)), Ramp(300.0, 1.7, 0.0)))
    # the serial kernel a trajectory flies by default, and the parallel batch kernel
    # (`parallel=True`: its body inlined; a minute or two of compiling on its first use)
    simulate(model, x0, 1.0, 0.02, parallel=True)
    for kernel, parallel in (("serial kernel", None), ("parallel kernel", True)):
        times = []
        for _ in range(7):  # the median of seven: a shared machine's timings scatter
            t0 = time.perf_counter()
            h = simulate(model, x0, 600.0, 0.02, controls=flare, record_every=50, parallel=parallel)
            times.append(time.perf_counter() - t0)
        dt, best = sorted(times)[3], min(times)
        print(
            f"[{name}] one trajectory, 600 s at dt 0.02 s (30,000 RK4 steps), {kernel}: "
            f"median {dt * 1e3:.1f} ms = {600.0 / dt:,.0f}× real time, best "
            f"{600.0 / best:,.0f}× (status: {h.reason()})"
        )
    rng = np.random.default_rng(1)
    schedules = [
        ControlSchedule(
            (Ramp(float(rng.uniform(2, 20)), 1.7, float(np.radians(rng.uniform(0, 90)))),)
        )
        for _ in range(n)
    ]
    x = np.repeat(x0[None], n, axis=0)
    t0 = time.perf_counter()
    simulate(model, x, 600.0, 0.02, controls=schedules, record_every=50)
    dt = time.perf_counter() - t0
    steps = n * 30000
    print(
        f"[{name}] {n} trajectories × 600 s in one batch: {dt:.1f} s = "
        f"{steps / dt:,.0f} trajectory-steps/s"
    )


def main(n: int = 1000) -> None:
    for name in MODELS:
        bench(name, n)
    print(f"machine reference: {machine_reference():.0f} ns a point (140 on a quiet day)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1000)
