"""The guidance laws, found by name in one registry.

A law is a module of this package holding `LAW`, a `GuidanceLaw`: its name, a line saying
what it does, its own parameters (a Layout and the function that fills it from the
mission's `[guidance]` and the `LawContext`), and its `steer`, compiled on its own to
LAW_SIGNATURE (`ramair.mission.gnc.layout`) and passed to the flight kernels — so that the
kernels never name a law, and an edit to one law recompiles that law alone.

docs/guidance.md, "Adding a guidance law", is the recipe; a new law is one module here and
one line in LAWS.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ramair.errors import InputError

#: Every law, by the name a mission file gives it, and the module that holds it.
LAWS = {
    "phased": "ramair.mission.gnc.laws.phased",
    "homing": "ramair.mission.gnc.laws.homing",
    "none": "ramair.mission.gnc.laws.none",
    "course": "ramair.mission.gnc.laws.course",
}
LAW_NAMES = tuple(LAWS)


@dataclass(frozen=True)
class LawContext:
    """What a law's parameters may be set from, besides the mission's `[guidance]`: the
    ground (m MSL), the canopy's unbraked glide near it (horizontal airspeed and sink,
    m/s, in the drop's air), the turn rate it reaches (rad/s) and the forecast the drop is
    planned with (anything with `at(altitude)`; None: no forecast)."""

    ground: float
    airspeed: float
    sink: float
    turn_rate: float
    forecast: Any = None


@dataclass(frozen=True)
class GuidanceLaw:
    """One guidance law. params: its own Layout; parameters(settings, context) → the
    vector of it (settings: the mission's GuidanceSettings); steer: the law in Python's
    reach (compiled, callable on NumPy arrays); compiled: the same, as the kernels take it
    (a numba cfunc of LAW_SIGNATURE); guided: False for a law that flies no guidance (no
    navigation runs)."""

    name: str
    summary: str
    params: Any
    parameters: Callable
    steer: Any
    compiled: Any
    guided: bool = True


def compile_law(steer, entry):
    """A law's compiled entry, as the kernels take it: `entry` (a module-level function of
    the law's module that calls its `steer`) compiled as a numba cfunc of LAW_SIGNATURE and
    cached; with numba's JIT off (NUMBA_DISABLE_JIT=1: the laws run as plain Python, as the
    kernels then do), `steer` itself."""
    from numba import cfunc, config

    from ramair.mission.gnc.layout import LAW_SIGNATURE

    if config.DISABLE_JIT:
        return steer
    return cfunc(LAW_SIGNATURE, cache=True)(entry)


def law(name: str) -> GuidanceLaw:
    """The law called `name` (one of LAW_NAMES)."""
    if name not in LAWS:
        raise InputError("guidance.law", name, f"must be one of {', '.join(LAW_NAMES)}")
    return importlib.import_module(LAWS[name]).LAW
