"""Control schedules as arrays the integrator reads (gusts and winds: `ramair.environment.wind`).

A control schedule is a piecewise-linear history of the left and right trailing-edge
deflections; "full brakes over 1 s from t = 3 s" is the ramp (3, 0) → (4, 90°).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ramair.errors import InputError


@dataclass(frozen=True)
class Ramp:
    """Move a brake from its value at `start` (s) to `to` (rad) by `start + duration`."""

    start: float
    duration: float
    to: float
    side: str = "both"  # "left", "right" or "both"

    def __post_init__(self) -> None:
        if self.side not in ("left", "right", "both"):
            raise InputError("controls.side", self.side, "must be left, right or both")
        if not self.duration >= 0:
            raise InputError("controls.duration", self.duration, "must be >= 0 s")
        if not self.start >= 0:
            raise InputError("controls.start", self.start, "must be >= 0 s")
        if not 0 <= self.to <= np.radians(120.0):
            raise InputError(
                "controls.to_deg", float(np.degrees(self.to)), "must be between 0 and 120 degrees"
            )


@dataclass(frozen=True)
class ControlSchedule:
    """Brake history built from ramps, starting from `initial` (left, right) rad."""

    ramps: tuple[Ramp, ...] = ()
    initial: tuple[float, float] = (0.0, 0.0)

    def breakpoints(self) -> tuple[np.ndarray, np.ndarray]:
        """Times (K,) and (left, right) values (K, 2) of the piecewise-linear history."""
        times = [0.0]
        values = [np.array(self.initial, dtype=float)]
        current = np.array(self.initial, dtype=float)
        for ramp in sorted(self.ramps, key=lambda r: r.start):
            if ramp.start < times[-1] - 1e-12:
                raise InputError(
                    "controls.start",
                    ramp.start,
                    f"ramps on the schedule overlap (one ends at {times[-1]:g} s)",
                )
            times.append(ramp.start)
            values.append(current.copy())
            target = current.copy()
            if ramp.side in ("left", "both"):
                target[0] = ramp.to
            if ramp.side in ("right", "both"):
                target[1] = ramp.to
            times.append(ramp.start + max(ramp.duration, 1e-9))
            values.append(target)
            current = target
        return np.array(times), np.array(values)

    def at(self, t: np.ndarray) -> np.ndarray:
        """(left, right) deflections (…, 2) at times `t` (s)."""
        times, values = self.breakpoints()
        t = np.asarray(t, dtype=float)
        return np.stack(
            [np.interp(t, times, values[:, 0]), np.interp(t, times, values[:, 1])], axis=-1
        )
