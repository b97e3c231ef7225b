"""The guidance laws, found by name in one registry.

A law is a module of this package holding `LAW`, a `GuidanceLaw`: its name, a line saying
what it does, the `[guidance]` keys it alone reads (`LawSetting`s), its own parameters (a
Layout and the function that fills it from the mission's `[guidance]` and the
`LawContext`), and its `steer`, compiled on its own to LAW_SIGNATURE
(`ramair.mission.gnc.layout`) when a flight first asks for it and passed to the flight
kernels — so that the kernels never name a law, and an edit to one law recompiles that law
alone.

docs/guidance.md, "Adding a guidance law", is the recipe; a new law is one module here and
one line in LAWS.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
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
class LawSetting:
    """A `[guidance]` key that one law alone reads: the name the law asks for it by
    (`GuidanceSettings.law_setting`), the file's key, its limits and unit (in "deg" the
    file's degrees become rad) and its value when the file leaves it out (None: the law
    works one out for the system)."""

    name: str
    key: str
    low: float
    high: float
    unit: str
    default: float | None = None

    @property
    def degrees(self) -> bool:
        return self.unit in ("deg", "deg/s")


@dataclass(frozen=True)
class GuidanceLaw:
    """One guidance law. params: its own Layout; parameters(settings, context) → the
    vector of it (settings: the mission's GuidanceSettings); steer: the law in Python's
    reach (compiled, callable on NumPy arrays); entry: the module-level function that calls
    steer, compiled as the kernels take it (`compiled`); guided: False for a law that flies
    no guidance (no navigation runs); settings: the `[guidance]` keys it alone reads."""

    name: str
    summary: str
    params: Any
    parameters: Callable
    steer: Any
    entry: Callable
    guided: bool = True
    settings: tuple[LawSetting, ...] = ()

    @cached_property
    def compiled(self):
        """The law as the kernels take it (`compile_law`), compiled the first time a flight
        asks: reading a mission that names the law compiles nothing."""
        return compile_law(self.steer, self.entry)

    def setting(self, name: str) -> LawSetting:
        """The law's own setting called `name`."""
        for declared in self.settings:
            if declared.name == name:
                return declared
        owned = ", ".join(d.name for d in self.settings) or "none"
        raise InputError("guidance", name, f"the law {self.name} takes no such setting ({owned})")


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
