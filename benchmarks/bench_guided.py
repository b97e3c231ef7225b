"""Throughput of guided flight. Run: python benchmarks/bench_guided.py [N] [PAIRS]

N guided drops of the standard system from 25,000 ft (7,620 m) over sea-level ground, each
from its own offset, flown in one compiled batch with the guidance inside the kernel, in the
touchdown-only mode. The guidance's overhead is measured paired: the same drops, the same
kernel, with the guidance left out (`law = "none"`: no navigation, no guidance, the brakes
held at zero), the two batches timed in turn PAIRS times (the order swapped each pair), the
cost per step flown compared pair by pair — so that the machine's drift over minutes, which
is as large as the overhead, falls out of each ratio.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numba
import numpy as np

from ramair.dynamics.eom import S6
from ramair.dynamics.protocol import build_model
from ramair.dynamics.stepping import wind_at
from ramair.environment import Environment
from ramair.mission.flight import fly, guidance_params, law_params
from ramair.mission.gnc.estimator import guidance_wind
from ramair.mission.gnc.laws.phased import steer
from ramair.mission.gnc.layout import GS, GUIDANCE_STATE, NAV_SIZE
from ramair.mission.gnc.navigation import navigate
from ramair.mission.gnc.start import start_guidance
from ramair.mission.settings import GuidanceSettings
from ramair.system import load_system

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def main(n: int = 1000, pairs: int = 5) -> None:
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
    guided, unguided = "phased", "none"  # the laws flown
    fly(model, states[:2], gp, duration=10.0)  # compile or load

    def run(chosen):
        t0 = time.perf_counter()
        f = fly(model, states, gp, duration=1500.0, touchdown_only=True, guidance_law=chosen)
        elapsed = time.perf_counter() - t0
        landed = f.status == 1
        steps = float(np.sum(np.where(landed, f.stopped_at, 1500.0)) / 0.02)
        return f, elapsed, steps

    f, elapsed, steps = run(guided)
    landed = f.status == 1
    misses = np.array([f.touchdown(k).miss for k in np.flatnonzero(landed)])
    size = sum(a.nbytes for a in (f.states, f.brakes, f.phases, f.landing, f.guidance_state)) / n
    print(
        f"{n} guided drops from 7,620 m: {elapsed:.1f} s = {steps / elapsed:,.0f} steps/s "
        f"({steps:.2e} steps); {int(landed.sum())} landed, miss median {np.median(misses):.0f} m, "
        f"95 % {np.percentile(misses, 95):.0f} m; {size / 1000:.1f} kB a drop recorded"
    )
    ratios = []
    for k in range(pairs):
        order = (guided, unguided) if k % 2 else (unguided, guided)
        timed = {p: run(p) for p in order}
        _, tg, sg = timed[guided]
        _, tu, su = timed[unguided]
        ratios.append((tg / sg) / (tu / su))
        print(
            f"  pair {k + 1}: guided {tg:.1f} s / {sg:.2e} steps, unguided {tu:.1f} s / "
            f"{su:.2e} steps: overhead per step {ratios[-1] - 1:+.1%}"
        )
    print(
        f"guidance overhead per step flown, two threads, median of {pairs} pairs: "
        f"{statistics.median(ratios) - 1:+.1%} (range {min(ratios) - 1:+.1%} to "
        f"{max(ratios) - 1:+.1%})"
    )
    # one thread: no load imbalance between threads (the guided drops' lengths differ, so
    # one of two threads can run out of drops first), the per-step cost alone
    numba.set_num_threads(1)
    few = states[: max(n // 5, 1)]
    ratios = []
    for k in range(2 * pairs):
        order = (guided, unguided) if k % 2 else (unguided, guided)
        timed = {}
        for p in order:
            t0 = time.perf_counter()
            f = fly(model, few, gp, duration=1500.0, touchdown_only=True, guidance_law=p)
            timed[p] = (time.perf_counter() - t0, float(np.sum(f.stopped_at) / 0.02))
        (tg, sg), (tu, su) = timed[guided], timed[unguided]
        ratios.append((tg / sg) / (tu / su))
    call = guidance_call_cost(model, gp, x0)
    per_step = tu / su  # s a step of the unguided drops, one thread, the last pair
    print(
        f"one control period's guidance: {call * 1e9:.0f} ns, against its 10 steps "
        f"{10 * per_step * 1e9:,.0f} ns: {call / (10 * per_step):.1%}"
    )
    print(
        f"guidance overhead per step flown, one thread, {few.shape[0]} drops, median of "
        f"{2 * pairs} pairs: {statistics.median(ratios) - 1:+.1%} (range "
        f"{min(ratios) - 1:+.1%} to {max(ratios) - 1:+.1%})"
    )


@numba.njit
def _guidance_calls(x, t0, reps, gusts, wind_h, wind_v, gp, lp, gs, nav):  # pragma: no cover
    """What the guided kernel does once a control period besides the steps: the wind at the
    canopy, navigation, the guidance wind and the guidance and control, `reps` times."""
    wv, wg, wr = np.empty(3), np.empty(3), np.empty(3)
    acc = 0.0
    for k in range(reps):
        t = t0 + 0.2 * k
        wind_at(t, -x[S6.Z], gusts, wind_h, wind_v, wv, wg, wr)
        navigate(x, t, gp, gs, nav)
        wn, we = guidance_wind(nav[2], wv[0], wv[1], gp, gs)
        steer(nav, 0.2, wn, we, lp, gp, gs)
        acc += gs[GS.BRAKE_R]
    return acc


def guidance_call_cost(model, gp, x0) -> float:
    """Time (s) of one control period's guidance, compiled, on one thread."""
    from ramair.dynamics.integrate import _gusts
    from ramair.environment.wind import WindProfile
    from ramair.mission.flight import _winds

    wind_h, wind_v = _winds([WindProfile.calm()], 1)
    gusts = _gusts(None, 1)[0]
    gs, nav = np.zeros(GUIDANCE_STATE.size), np.empty(NAV_SIZE)
    x = x0.copy()
    x[S6.X] = 5000.0
    start_guidance(x, gp, gs)
    lp = law_params("phased", GuidanceSettings(), gp)
    args = (gusts, wind_h[0], wind_v[0], gp, lp, gs, nav)
    _guidance_calls(x, 0.0, 10, *args)
    reps = 200_000
    t0 = time.perf_counter()
    _guidance_calls(x, 0.0, reps, *args)
    return (time.perf_counter() - t0) / reps


if __name__ == "__main__":
    main(
        int(sys.argv[1]) if len(sys.argv) > 1 else 1000,
        int(sys.argv[2]) if len(sys.argv) > 2 else 5,
    )
