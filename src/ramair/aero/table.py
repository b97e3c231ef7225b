"""An AeroModel from measured canopy data (CSV), and the choice of model for a system.

The reference's §6 works from measured-style wing data (Figs 24–26) that eqs (1)–(7) only
approximate; a designer with tunnel or flight data supplies them as a table:

    alpha_deg, brake_deg, CL, CD, Cm
    -4, 0, 0.21, 0.118, -0.098
    ...

CL, CD and Cm (about the quarter chord, referred to the constructed area and chord) are
those of the canopy as installed — with its arc — but without lines or payload, whose forces
the analytical model of §4 adds as for any system (eq 6, the store). `brake_deg` may be left
out for data at one deflection. Values are interpolated linearly in α and brake; the stall
is where CL peaks in α at each deflection.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path

import numpy as np

from ramair.aero.model import AeroModel, ForceCoefficients, SystemCoefficients
from ramair.aero.parachute import ParachuteAero
from ramair.errors import InputError
from ramair.files import atomic_path, read_csv_rows
from ramair.system import System

COLUMNS = ("alpha_deg", "CL", "CD", "Cm")


@dataclass(frozen=True, eq=False)
class CanopyTable:
    """Canopy coefficients on a grid: alpha (rad, rising), brake (rad, rising), (nα, nδ)."""

    alpha: np.ndarray
    brake: np.ndarray
    CL: np.ndarray
    CD: np.ndarray
    Cm: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        # One table serves every analysis of a system through the system_aero cache: its
        # arrays are read-only copies, so no caller can change what the others read.
        for name in ("alpha", "brake", "CL", "CD", "Cm"):
            values = np.array(getattr(self, name), dtype=float)
            values.setflags(write=False)
            object.__setattr__(self, name, values)

    @classmethod
    def read_csv(cls, path: str | Path) -> CanopyTable:
        """Read a table; every (α, brake) pair of a rectangular grid must be present once."""
        path = Path(path)
        rows = read_csv_rows(path, "canopy.table")
        if not rows:
            raise InputError("canopy.table", str(path), "has no data rows")
        missing = [c for c in COLUMNS if c not in rows[0]]
        if missing:
            raise InputError(
                "canopy.table",
                str(path),
                f"needs the columns {', '.join(COLUMNS)} (and brake_deg); "
                f"missing {', '.join(missing)}",
            )
        has_brake = "brake_deg" in rows[0]
        data = []
        for k, row in enumerate(rows, start=2):
            try:
                a = float(row["alpha_deg"])
                d = float(row["brake_deg"]) if has_brake else 0.0
                vals = [float(row[c]) for c in ("CL", "CD", "Cm")]
            except (TypeError, ValueError):
                raise InputError(
                    "canopy.table", str(path), f"line {k}: every value must be a number"
                ) from None
            if not all(math.isfinite(v) for v in (a, d, *vals)):
                raise InputError(
                    "canopy.table", str(path), f"line {k}: every value must be finite (no nan, inf)"
                )
            if not (abs(a) <= 180.0 and abs(d) <= 180.0 and all(abs(v) <= 10.0 for v in vals)):
                raise InputError(
                    "canopy.table",
                    str(path),
                    f"line {k}: angles must be within ±180° and CL, CD, Cm within ±10",
                )
            if vals[1] < 0:
                raise InputError(
                    "canopy.table", str(path), f"line {k}: CD = {vals[1]:g} must be >= 0"
                )
            data.append((a, d, *vals))
        arr = np.array(data)
        alphas, brakes = np.unique(arr[:, 0]), np.unique(arr[:, 1])
        if alphas.size < 2 or alphas.size * brakes.size != len(arr):
            raise InputError(
                "canopy.table",
                str(path),
                "rows must cover a rectangular grid of alpha_deg × brake_deg "
                "(at least two angles), each pair once",
            )
        grid = np.full((3, alphas.size, brakes.size), np.nan)
        ia = np.searchsorted(alphas, arr[:, 0])
        ib = np.searchsorted(brakes, arr[:, 1])
        grid[:, ia, ib] = arr[:, 2:].T
        if np.isnan(grid).any():
            raise InputError("canopy.table", str(path), "a pair of alpha_deg × brake_deg repeats")
        return cls(
            alpha=np.radians(alphas),
            brake=np.radians(brakes),
            CL=grid[0],
            CD=grid[1],
            Cm=grid[2],
            source=str(path),
        )

    def write_csv(self, path: str | Path) -> None:
        """Write the table in the format `read_csv` takes."""
        with atomic_path(path, field="path") as tmp, tmp.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["alpha_deg", "brake_deg", "CL", "CD", "Cm"])
            for i, a in enumerate(self.alpha):
                for j, d in enumerate(self.brake):
                    w.writerow(
                        [
                            f"{np.degrees(a):.6g}",
                            f"{np.degrees(d):.6g}",
                            f"{self.CL[i, j]:.8g}",
                            f"{self.CD[i, j]:.8g}",
                            f"{self.Cm[i, j]:.8g}",
                        ]
                    )


@dataclass(frozen=True, eq=False)
class TableAero:
    """AeroModel: canopy from a measured table, lines and payload from eqs (6) and the store.

    Exposes the attributes the analyses read of any system model: `lift_slope` (the table's
    dCL/dα near CL 0.5, 1/rad), `anhedral` (the arc's β = b/4R), `alpha_zero_lift` and
    `stall_angle(brake)`.
    """

    table: CanopyTable
    analytic: ParachuteAero

    @property
    def reference_area(self):
        return self.analytic.reference_area

    @property
    def reference_chord(self):
        return self.analytic.reference_chord

    @property
    def anhedral(self):
        return self.analytic.anhedral

    @property
    def rigging(self):
        return self.analytic.rigging

    @property
    def lift_slope(self) -> float:
        cl = self.table.CL[:, 0]
        i = int(np.argmin(np.abs(cl - 0.5)))
        i = min(max(i, 0), cl.size - 2)
        return float((cl[i + 1] - cl[i]) / (self.table.alpha[i + 1] - self.table.alpha[i]))

    @property
    def alpha_zero_lift(self) -> float:
        cl, a = self.table.CL[:, 0], self.table.alpha
        k = np.flatnonzero(np.diff(np.sign(cl)) != 0)
        if k.size == 0:
            return float(a[0] - cl[0] / self.lift_slope)
        k = k[0]
        return float(a[k] - cl[k] * (a[k + 1] - a[k]) / (cl[k + 1] - cl[k]))

    def with_rigging(self, rigging: float) -> TableAero:
        return TableAero(self.table, replace(self.analytic, rigging=float(rigging)))

    def _interp(self, values, alpha, brake):
        a, d = np.broadcast_arrays(np.asarray(alpha, dtype=float), np.asarray(brake, dtype=float))
        t = self.table
        if t.brake.size == 1:
            return np.interp(np.clip(a, t.alpha[0], t.alpha[-1]), t.alpha, values[:, 0])
        from scipy.interpolate import RegularGridInterpolator  # only for a tabled canopy

        f = RegularGridInterpolator((t.alpha, t.brake), values, bounds_error=False, fill_value=None)
        a_c = np.clip(a, t.alpha[0], t.alpha[-1])
        d_c = np.clip(d, t.brake[0], t.brake[-1])
        return np.reshape(f(np.stack([a_c, d_c], axis=-1)), a.shape)

    def coefficients(self, alpha, brake=0.0) -> SystemCoefficients:
        """Table canopy coefficients at α, δ (rad; clamped to the table), with the analytic
        lines and payload."""
        alpha = np.asarray(alpha, dtype=float)
        cl = self._interp(self.table.CL, alpha, brake)
        cd = self._interp(self.table.CD, alpha, brake)
        cm = self._interp(self.table.Cm, alpha, brake)
        base = self.analytic.coefficients(alpha)
        # the analytic part may broadcast over design parameters (an area sweep)
        shape = np.broadcast_shapes(
            np.shape(cl), np.shape(base.lines.CD), np.shape(base.payload.CD)
        )
        cl, cd, cm = (np.broadcast_to(v, shape) for v in (cl, cd, cm))
        return SystemCoefficients(
            alpha=np.broadcast_to(alpha, shape),
            canopy=ForceCoefficients(CL=cl, CD=cd, Cm=cm),
            lines=ForceCoefficients(
                np.broadcast_to(base.lines.CL, shape), np.broadcast_to(base.lines.CD, shape)
            ),
            payload=ForceCoefficients(
                np.broadcast_to(base.payload.CL, shape), np.broadcast_to(base.payload.CD, shape)
            ),
            drag_parts={
                "canopy": cd,
                "lines": np.broadcast_to(base.lines.CD, shape),
                "store": np.broadcast_to(base.payload.CD, shape),
            },
        )

    def stall_angle(self, brake=0.0) -> np.ndarray:
        """α (rad) of the table's peak CL at deflection `brake` (the table's last α if CL
        still rises there)."""
        a = self.table.alpha
        cl = self._interp(self.table.CL, a, np.full_like(a, float(np.asarray(brake).mean())))
        return np.asarray(a[int(np.argmax(cl))])


def system_aero(system: System) -> AeroModel:
    """The AeroModel of a system: its measured table when it names one, eqs (5)–(7) if not.
    Built once per system (and per version of its table file on disk), since trims and
    sweeps ask for it many times."""
    stamp = None
    if system.canopy.table is not None:
        try:
            info = Path(system.canopy.table).stat()
            stamp = (info.st_mtime_ns, info.st_size)
        except OSError:
            stamp = None  # read_csv says what is wrong with the path
    return _system_aero(system, stamp)


@lru_cache(maxsize=64)
def _system_aero(system: System, _table_stamp) -> AeroModel:
    analytic = ParachuteAero.from_system(system)
    if system.canopy.table is None:
        return analytic
    return TableAero(CanopyTable.read_csv(system.canopy.table), analytic)


def with_rigging(aero, rigging: float):
    """The same model with another rigging angle μ (rad)."""
    if isinstance(aero, TableAero):
        return aero.with_rigging(rigging)
    return replace(aero, rigging=float(rigging))
