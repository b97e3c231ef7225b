"""Declared layouts of the compiled models' state and parameter vectors.

A dynamics model runs compiled over plain float64 vectors, so that one kernel serves every
system and N trajectories sit in one array. Where each quantity lives in those vectors is
declared once, as a `Layout` of named `Slot`s with their units and meanings; from it come
the offsets the kernels index by (an IntEnum, which numba compiles to constants), the
vector's length, the names of the output columns and the tables of docs/dynamics.md.
A layout can extend another, so two models share the offsets of what they share.

It lies at the top of the package, with frames and errors, because every layer declares
its vectors with it: the environment (the turbulence's state), the dynamics and the
guidance alike.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np


@dataclass(frozen=True)
class Slot:
    """One named quantity of a vector: its unit, its meaning and how many floats it takes
    (a 6 × 6 matrix, row-major, takes 36)."""

    name: str
    unit: str
    text: str
    size: int = 1


class Layout:
    """A vector's slots in order. `index` is an IntEnum of their offsets by upper-case name
    (`layout.index.THETA`); `size` the vector's length."""

    def __init__(self, name: str, slots: tuple[Slot, ...], base: Layout | None = None):
        self.name = name
        self.slots = tuple(base.slots if base else ()) + tuple(slots)
        names = [s.name.upper() for s in self.slots]
        if len(set(names)) != len(names):
            raise ValueError(f"{name}: a slot name is declared twice")
        offsets, at = [], 0
        for s in self.slots:
            offsets.append((s.name.upper(), at))
            at += s.size
        self.index = IntEnum(name.replace(" ", "_").replace("-", "_"), offsets)
        self.size = at

    def __len__(self) -> int:
        return self.size

    def slot(self, name: str) -> Slot:
        for s in self.slots:
            if s.name == name:
                return s
        raise KeyError(name)

    def zeros(self) -> np.ndarray:
        """A vector of the layout's size, zeros."""
        return np.zeros(self.size)

    def markdown(self) -> str:
        """The layout as a Markdown table (offset, name, unit, meaning)."""
        rows = ["| offset | name | unit | meaning |", "|---|---|---|---|"]
        for s in self.slots:
            at = int(self.index[s.name.upper()])
            where = f"{at}" if s.size == 1 else f"{at}–{at + s.size - 1}"
            rows.append(f"| {where} | `{s.name}` | {s.unit or '—'} | {s.text} |")
        return "\n".join(rows)
