"""Compile every kernel once, ahead of the first real run (`ramair warm-up`).

numba compiles ramair's kernels on their first call and caches them on disk; a fresh
install's first `ramair fly` would otherwise spend that time in front of the user. Each
part is compiled by the smallest real call that reaches it, on the shipped examples.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from ramair.errors import InputError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@dataclass(frozen=True)
class WarmedUp:
    """One part compiled (or found in the cache) and the time it took (s)."""

    part: str
    seconds: float


def _laws(examples: Path) -> None:
    from ramair.mission.gnc.laws import LAW_NAMES, law

    for name in LAW_NAMES:
        law(name)


def _guided(examples: Path) -> None:
    # the serial guided flight kernel (the 6-DOF and the 9-DOF: one kernel), and on the way
    # the serial integrator (the flown turn and flare the guidance is set up from)
    from ramair.mission import load_mission
    from ramair.mission.flight import fly, released

    r = released(load_mission(examples / "missions" / "small-guided-light-wind.toml"))
    fly(r.model, r.state, r.gp, wind=r.profile, duration=1.0, lp=r.lp)


def _batches(examples: Path) -> None:
    # the parallel kernels a batch of PARALLEL_FROM or more runs: guided and plain
    import numpy as np

    from ramair.dynamics.integrate import simulate
    from ramair.dynamics.stepping import PARALLEL_FROM
    from ramair.mission import load_mission
    from ramair.mission.flight import fly, released

    r = released(load_mission(examples / "missions" / "small-guided-light-wind.toml"))
    states = np.stack([r.state] * PARALLEL_FROM)
    fly(r.model, states, r.gp, wind=r.profile, duration=1.0, lp=r.lp)
    simulate(r.model, states, 1.0)


def _reduced(examples: Path) -> None:
    from ramair.mission import load_mission
    from ramair.mission.montecarlo import Study, fly_chunk

    mission = load_mission(examples / "missions" / "small-guided-light-wind.toml")
    fly_chunk(Study.of(mission, seed=0, plant="reduced"), [0])


def _openings(examples: Path) -> None:
    from ramair.inflation import Deployment, inflate
    from ramair.system import load_system

    system = load_system(examples / "small-36m2.toml")
    inflate(system, Deployment(40.0, 1000.0, math.radians(30.0)), steps=200)


def _sections(examples: Path) -> None:
    from ramair.system import load_system

    load_system(examples / "small-36m2-clarky-section.toml")


#: What is compiled, in order, and the call that compiles it.
PARTS: tuple[tuple[str, Callable[[Path], None]], ...] = (
    ("guidance laws", _laws),
    ("guided flight (6-DOF, 9-DOF) and the integrator", _guided),
    ("batches of drops: the parallel kernels (Monte Carlo)", _batches),
    ("the reduced plant", _reduced),
    ("openings (§9)", _openings),
    ("section panels (§3.2)", _sections),
)


def warm_up(examples: str | Path = EXAMPLES, progress=None) -> list[WarmedUp]:
    """Compile every part of PARTS (or load it from numba's cache), on the examples in
    `examples` (ramair's examples folder); progress(part) is called before each."""
    examples = Path(examples)
    if not (examples / "missions" / "small-guided-light-wind.toml").exists():
        raise InputError("--examples", str(examples), "must be ramair's examples folder")
    done = []
    for part, call in PARTS:
        if progress is not None:
            progress(part)
        start = time.perf_counter()
        call(examples)
        done.append(WarmedUp(part, time.perf_counter() - start))
    return done
