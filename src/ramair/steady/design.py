"""Design studies at a design lift coefficient: drag breakdown (§4.5) and sweeps (Figs 16–20).

§4.4 compares configurations by L/D at the practical C_L of 0.5, not by the maximum L/D,
which lies near or beyond the stall. Every sweep here is vectorised: the model is built
with arrays of design parameters and solved for α at all points at once.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np
from scipy.optimize import minimize_scalar

from ramair.aero.model import AeroModel, alpha_for_lift
from ramair.aero.parachute import ParachuteAero
from ramair.aero.table import system_aero
from ramair.errors import InputError
from ramair.quantities import Quantity, quantity
from ramair.steady.glide import ALPHA_SEARCH, DESIGN_CL, WingLoadingChart, wing_loading_chart
from ramair.system import System

#: One suspension line per 12 ft² (1.11 m²) of canopy, the basic design of §4.4.
LINES_PER_AREA = 1.0 / 1.11

#: The order a drag breakdown lists its items (others follow).
BREAKDOWN_ORDER = (
    "airfoil",
    "roughness",
    "inlet",
    "stabiliser",
    "induced",
    "normal_force",
    "lines",
    "store",
)


def _check_cl(CL: float) -> None:
    if not (np.isfinite(CL) and CL > 0):
        raise InputError("cl", CL, "design lift coefficient must be a number > 0")


@dataclass(frozen=True)
class DragBreakdown:
    """Where the drag comes from at one lift coefficient (the tables of §4.5)."""

    CL: float
    CD: float
    alpha: float  # rad
    contributions: dict[str, float]  # CD by item; they sum to CD

    COLUMNS: ClassVar[tuple[Quantity, ...]] = (
        quantity("item", "item"),
        quantity("CD", "CD", "", 4),
        quantity("percent", "% of total", "", 1),
    )

    @property
    def L_D(self) -> float:
        """Lift-to-drag ratio."""
        return self.CL / self.CD

    @property
    def fractions(self) -> dict[str, float]:
        """Each item's share of the total drag."""
        return {k: v / self.CD for k, v in self.contributions.items()}

    def records(self) -> list[dict]:
        """One row per item (CD and its percentage of the total), then the total."""
        rows = [
            {"item": k, "CD": v, "percent": 100 * self.fractions[k]}
            for k, v in self.contributions.items()
        ]
        return [*rows, {"item": "total", "CD": self.CD, "percent": 100.0}]

    def to_dict(self) -> dict:
        """`CL`, `CD`, `L_D`, `alpha_deg`, `contributions` (name → CD), `fractions`."""
        return {
            "CL": self.CL,
            "CD": self.CD,
            "L_D": self.L_D,
            "alpha_deg": float(np.degrees(self.alpha)),
            "contributions": dict(self.contributions),
            "fractions": self.fractions,
        }


def drag_breakdown_of(aero: AeroModel, CL: float = DESIGN_CL) -> DragBreakdown:
    """Drag breakdown of any AeroModel at total lift coefficient `CL`."""
    _check_cl(CL)
    alpha = float(alpha_for_lift(aero, CL, *ALPHA_SEARCH))
    c = aero.coefficients(alpha)
    parts = {k: float(v) for k, v in c.drag_parts.items()}
    ordered = {k: parts.pop(k) for k in BREAKDOWN_ORDER if k in parts}
    ordered.update(parts)
    return DragBreakdown(CL=float(c.CL), CD=float(c.CD), alpha=alpha, contributions=ordered)


def drag_breakdown(system: System, CL: float = DESIGN_CL) -> DragBreakdown:
    """Drag breakdown of `system` at design lift coefficient `CL` (§4.5): by item of eqs
    (5)–(7), or canopy/lines/store when the canopy comes from a measured table."""
    return drag_breakdown_of(system_aero(system), CL)


@dataclass(frozen=True)
class DesignGrid:
    """L/D at a design C_L over a grid of two design parameters (rows × columns)."""

    CL: float
    row_name: str
    rows: np.ndarray
    column_name: str
    columns: np.ndarray
    L_D: np.ndarray  # (rows, columns)
    CD: np.ndarray
    alpha: np.ndarray  # rad

    def best(self) -> dict:
        """The grid point of highest L/D."""
        i, j = np.unravel_index(np.argmax(self.L_D), self.L_D.shape)
        return {
            self.row_name: float(self.rows[i]),
            self.column_name: float(self.columns[j]),
            "L_D": float(self.L_D[i, j]),
        }

    def to_dict(self) -> dict:
        """Grid as nested lists, with the best point."""
        return {
            "CL": self.CL,
            self.row_name: self.rows.tolist(),
            self.column_name: self.columns.tolist(),
            "L_D": self.L_D.tolist(),
            "CD": self.CD.tolist(),
            "alpha_deg": np.degrees(self.alpha).tolist(),
            "best": self.best(),
        }

    def records(self) -> list[dict]:
        """One flat row per grid point (for CSV)."""
        out = []
        for i, r in enumerate(self.rows):
            for j, c in enumerate(self.columns):
                out.append(
                    {
                        self.row_name: float(r),
                        self.column_name: float(c),
                        "CL": self.CL,
                        "L_D": float(self.L_D[i, j]),
                        "CD": float(self.CD[i, j]),
                        "alpha_deg": float(np.degrees(self.alpha[i, j])),
                    }
                )
        return out


def sweep_aspect_length(
    system: System,
    aspect_ratios: np.ndarray,
    length_ratios: np.ndarray,
    CL: float = DESIGN_CL,
) -> DesignGrid:
    """L/D at design `CL` over aspect ratio × line length R/b, area and lines held (Figs 16–17).
    A system with a measured canopy table is refused: its canopy has one aspect ratio and
    one arc, and eqs (5)–(7) would sweep a different canopy than the one measured."""
    _check_cl(CL)
    if system.canopy.table is not None:
        raise InputError(
            "canopy.table",
            system.canopy.table,
            "a measured canopy has one aspect ratio and arc: the A × R/b sweep would change "
            "the canopy the table describes; sweep a copy of the system without its table",
        )
    A = np.asarray(aspect_ratios, dtype=float)
    Rb = np.asarray(length_ratios, dtype=float)
    for a in (A.min(), A.max()):
        for r in (Rb.min(), Rb.max()):
            # the ends of the sweep must each be a valid system (the file's envelope)
            system.with_changes(
                canopy={"aspect_ratio": float(a)},
                lines={"length_ratio": float(r), "length": None},
            )
    aero = ParachuteAero.from_system(system, aspect_ratio=A[:, None], length_ratio=Rb[None, :])
    return _grid(aero, CL, "aspect_ratio", A, "length_ratio", Rb)


@dataclass(frozen=True)
class AreaSweep:
    """L/D at a design C_L against canopy area (Figs 18–20)."""

    CL: float
    inlet_height: float
    area: np.ndarray  # m²
    line_count: np.ndarray
    L_D: np.ndarray
    CD: np.ndarray
    alpha: np.ndarray  # rad

    COLUMNS: ClassVar[tuple[Quantity, ...]] = (
        quantity("area", "area", "m²", None),
        quantity("line_count", "lines"),
        quantity("alpha_deg", "α", "deg", 2),
        quantity("CD", "CD", "", 4),
        quantity("L_D", "L/D", "", 3),
    )

    def to_dict(self) -> dict:
        """Plain lists."""
        return {
            "CL": self.CL,
            "inlet_height": self.inlet_height,
            "area": self.area.tolist(),
            "line_count": self.line_count.tolist(),
            "L_D": self.L_D.tolist(),
            "CD": self.CD.tolist(),
            "alpha_deg": np.degrees(self.alpha).tolist(),
        }

    def records(self) -> list[dict]:
        """One flat row per area (for CSV)."""
        return [
            {
                "area": float(s),
                "line_count": int(n),
                "inlet_height": self.inlet_height,
                "CL": self.CL,
                "L_D": float(ld),
                "CD": float(cd),
                "alpha_deg": float(np.degrees(a)),
            }
            for s, n, ld, cd, a in zip(
                self.area, self.line_count, self.L_D, self.CD, self.alpha, strict=True
            )
        ]


def sweep_area(
    system: System,
    areas: np.ndarray,
    CL: float = DESIGN_CL,
    inlet_height: float | None = None,
    lines_per_area: float = LINES_PER_AREA,
    *,
    continuous_lines: bool = False,
) -> AreaSweep:
    """L/D at design `CL` against canopy area, lines scaled with area (Figs 18–20).

    areas: S, m²; inlet_height: h/c (default: the system's); lines_per_area: lines per m²
    (default one per 1.11 m², §4.4). Aspect ratio, R/b and line diameter are the system's.
    A measured canopy table is honoured: its coefficients at every area (a geometric scale
    copy of the measured canopy), the lines and store from the equations.
    continuous_lines: the line drag of lines_per_area·S lines unrounded, for a curve against
    area without the steps of whole lines (`line_count` stays the nearest whole number).
    """
    _check_cl(CL)
    if not lines_per_area > 0:
        raise InputError("lines_per_area", lines_per_area, "must be > 0 lines per m²")
    S = np.asarray(areas, dtype=float)
    scaled = system.with_changes(lines={"count": None, "per_area": lines_per_area})
    h = system.canopy.inlet_height if inlet_height is None else float(inlet_height)
    for area in (S.min(), S.max()):
        # the ends of the sweep must each be a valid system (the file's envelope)
        scaled.with_changes(canopy={"area": float(area), "inlet_height": h})
    aero = ParachuteAero.from_system(scaled, area=S, inlet_height=h)
    if continuous_lines:
        aero = _unrounded_lines(scaled, aero, S, h, lines_per_area)
    if system.canopy.table is not None:
        # a measured canopy scaled geometrically: its coefficients are the table's at every
        # area; the lines (count with area, eq 6) and the store scale as the equations say
        if inlet_height is not None and h != system.canopy.inlet_height:
            raise InputError(
                "inlet_height",
                inlet_height,
                "a measured canopy has the inlet it was measured with; sweep area alone",
            )
        from ramair.aero.table import TableAero, system_aero

        aero = TableAero(system_aero(system).table, aero)  # the table as read (and cached)
    alpha = alpha_for_lift(aero, CL, *ALPHA_SEARCH)
    c = aero.coefficients(alpha)
    return AreaSweep(
        CL=float(CL),
        inlet_height=h,
        area=S,
        line_count=np.rint(lines_per_area * S).astype(int),
        L_D=c.L_D,
        CD=c.CD,
        alpha=alpha,
    )


def _unrounded_lines(
    system: System, aero: ParachuteAero, S: np.ndarray, h: float, lines_per_area: float
) -> ParachuteAero:
    """`aero` with the line drag factor of lines_per_area·S lines, not rounded to whole ones.

    Eq (6)'s f = κ·C_d·n·R·d/S is linear in n: the factor of one line at each area (same R,
    d, κ, C_d as the system's) times the unrounded count."""
    one = system.with_changes(lines={"count": 1, "per_area": None})
    per_line = ParachuteAero.from_system(one, area=S, inlet_height=h).line_factor
    return replace(aero, line_factor=per_line * (lines_per_area * S))


def _grid(
    aero: ParachuteAero, CL: float, rn: str, r: np.ndarray, cn: str, col: np.ndarray
) -> DesignGrid:
    alpha = alpha_for_lift(aero, CL, *ALPHA_SEARCH)
    c = aero.coefficients(alpha)
    shape = (r.size, col.size)
    return DesignGrid(
        CL=float(CL),
        row_name=rn,
        rows=r,
        column_name=cn,
        columns=col,
        L_D=np.broadcast_to(c.L_D, shape),
        CD=np.broadcast_to(c.CD, shape),
        alpha=np.broadcast_to(alpha, shape),
    )


@dataclass(frozen=True)
class MaximumLD:
    """The highest L/D of a model over a range of α, and where it occurs."""

    L_D: float
    alpha: float  # rad
    CL: float

    def to_dict(self) -> dict:
        """Plain numbers."""
        return {"L_D": self.L_D, "alpha_deg": float(np.degrees(self.alpha)), "CL": self.CL}


def maximum_lift_to_drag(
    aero: AeroModel, lower: float = 0.0, upper: float = np.radians(30.0)
) -> MaximumLD:
    """Maximum L/D of `aero` for α in [lower, upper] rad (§3.5: the wing alone).

    A dense scan finds the peak's neighbourhood; a bounded scalar search refines it.
    """
    grid = np.linspace(lower, upper, 601)
    ld = aero.coefficients(grid).L_D
    i = int(np.argmax(ld))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    res = minimize_scalar(
        lambda a: -float(aero.coefficients(a).L_D),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-10},
    )
    c = aero.coefficients(res.x)
    return MaximumLD(L_D=float(c.L_D), alpha=float(res.x), CL=float(c.CL))


def system_wing_loading_chart(
    system: System,
    wing_loading: np.ndarray,
    L_D: np.ndarray | None = None,
    CL: float = DESIGN_CL,
    altitude: float = 0.0,
) -> WingLoadingChart:
    """Fig 22 for a system: glide speeds over wing loading (kg/m²) for the given L/D, or
    for the system's own L/D at the design `CL` (from its drag breakdown) when none given."""
    if L_D is None:
        L_D = np.array([drag_breakdown(system, CL).L_D])
    return wing_loading_chart(wing_loading, L_D, CL, altitude)
