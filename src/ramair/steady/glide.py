"""Steady gliding flight in still air, eqs (8)–(14) of §5, and the wing-loading chart (Fig 22).

In steady glide lift and drag balance the weight along and across the path:

    L/D = C_L/C_D = 1/tan γ                       (10)
    W = ½ρV²S·C_T,   C_T = √(C_L² + C_D²)         (11), (12)
    V = √(2/ρ · W/S · 1/C_T)                      (13)
    u = V cos γ,   w = V sin γ                    (14)

w is the rate of descent (positive down).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ramair.aero.model import AeroModel, alpha_for_lift
from ramair.aero.table import system_aero
from ramair.environment.atmosphere import density
from ramair.errors import InputError
from ramair.quantities import Quantity, quantity
from ramair.system import G0, System

#: Bracket of angle of attack (rad) searched for a requested lift coefficient.
ALPHA_SEARCH = (np.radians(-20.0), np.radians(45.0))

#: The largest wing loading the glide chart takes, kg/m² (Fig 22 spans 2–24).
MAX_WING_LOADING = 500.0

#: The practical design lift coefficient of current ram-air parachutes (§4.4).
DESIGN_CL = 0.5


def glide_angle(CL: np.ndarray | float, CD: np.ndarray | float) -> np.ndarray:
    """Glide angle γ (rad, below the horizon) from tan γ = C_D/C_L, eq (10)."""
    return np.arctan2(CD, CL)


def glide_speed(
    wing_loading: np.ndarray | float, air_density: np.ndarray | float, CT: np.ndarray | float
) -> np.ndarray:
    """Speed along the glide path V = √(2/ρ · W/S · 1/C_T), eq (13).

    wing_loading: W/S, N/m²; air_density: ρ, kg/m³; CT: tangent coefficient.
    """
    return np.sqrt(2.0 * np.asarray(wing_loading) / (np.asarray(air_density) * CT))


def _scalar(x: np.ndarray) -> float | np.ndarray:
    x = np.asarray(x)
    return float(x) if x.ndim == 0 else x


@dataclass(frozen=True)
class GlideResult:
    """A steady glide: angles in rad, speeds in m/s (w positive down), altitude m, ρ kg/m³."""

    alpha: float | np.ndarray
    CL: float | np.ndarray
    CD: float | np.ndarray
    gamma: float | np.ndarray
    CT: float | np.ndarray
    V: float | np.ndarray
    u: float | np.ndarray
    w: float | np.ndarray
    altitude: float | np.ndarray
    density: float | np.ndarray
    warnings: tuple[str, ...] = ()
    #: The canopy's stall angle with the brakes off (rad; inf for a model without a stall).
    stall_alpha: float = np.inf

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("alpha_deg", "angle of attack α", "deg", 2),
        quantity("CL", "lift coefficient CL", "", 4),
        quantity("CD", "drag coefficient CD", "", 4),
        quantity("L_D", "lift-to-drag ratio L/D", "", 3),
        quantity("gamma_deg", "glide angle γ", "deg", 2),
        quantity("CT", "tangent coefficient CT", "", 4),
        quantity("V", "speed on the path V", "m/s", 2),
        quantity("u", "horizontal speed u", "m/s", 2),
        quantity("w", "rate of descent w", "m/s", 2),
        quantity("density", "air density ρ", "kg/m³", 4),
        quantity("stall_alpha_deg", "stall angle", "deg", 2),
        quantity("stalled", "stalled (glide beyond the stall)"),
    )

    @property
    def stalled(self) -> bool | np.ndarray:
        """Whether the glide lies beyond the stall, where eqs (1)–(7) do not hold."""
        beyond = np.asarray(self.alpha) > self.stall_alpha
        return bool(beyond) if beyond.ndim == 0 else beyond

    @property
    def L_D(self) -> float | np.ndarray:
        """Lift-to-drag ratio, = 1/tan γ."""
        return self.CL / self.CD

    def to_dict(self) -> dict:
        """Plain numbers (lists for arrays) with degrees named."""
        d = {
            "alpha_deg": np.degrees(self.alpha),
            "CL": self.CL,
            "CD": self.CD,
            "L_D": self.L_D,
            "gamma_deg": np.degrees(self.gamma),
            "CT": self.CT,
            "V": self.V,
            "u": self.u,
            "w": self.w,
            "altitude": self.altitude,
            "density": self.density,
            "stalled": self.stalled,
        }
        out = {k: np.asarray(v).tolist() for k, v in d.items()}
        finite = np.isfinite(self.stall_alpha)
        out["stall_alpha_deg"] = float(np.degrees(self.stall_alpha)) if finite else None
        return out


def steady_glide(
    aero: AeroModel,
    weight: float,
    *,
    alpha: float | np.ndarray | None = None,
    CL: float | np.ndarray | None = None,
    altitude: float | np.ndarray = 0.0,
) -> GlideResult:
    """Steady glide of a system of weight `weight` (N) at a given α (rad) or total C_L.

    Give exactly one of `alpha` and `CL`; altitude (m, ISA) broadcasts with them.
    Eqs (10)–(14).
    """
    if (alpha is None) == (CL is None):
        raise InputError("alpha/CL", None, "give exactly one of alpha and CL")
    if not weight > 0:
        raise InputError(
            "payload.mass", weight / G0, "glide needs a weight: payload mass + canopy mass > 0"
        )
    if alpha is None:
        alpha = alpha_for_lift(aero, CL, *ALPHA_SEARCH)
    coeffs = aero.coefficients(alpha)
    cl, cd = coeffs.CL, coeffs.CD
    if np.any(cl <= 0):
        bad = np.degrees(np.broadcast_to(alpha, np.shape(cl))[cl <= 0].ravel()[0])
        raise InputError("alpha_deg", float(bad), "no glide: the system gives no lift there")
    rho = density(altitude)
    ct = np.hypot(cl, cd)
    gamma = glide_angle(cl, cd)
    V = glide_speed(weight / aero.reference_area, rho, ct)
    alpha, cl, cd, gamma, ct, V, h, rho = np.broadcast_arrays(
        alpha, cl, cd, gamma, ct, V, np.asarray(altitude, dtype=float), rho
    )
    # A model without a stall (the wing alone of §3) gives no warning.
    stall = float(aero.stall_angle(0.0)) if hasattr(aero, "stall_angle") else np.inf
    beyond = np.asarray(alpha) > stall
    warnings = ()
    if np.any(beyond):
        worst = float(np.degrees(np.max(np.asarray(alpha)[beyond])))
        warnings = (
            f"α {worst:.1f}° lies beyond the stall (α {np.degrees(stall):.1f}°): eqs (1)–(7) "
            "have no stall, so this glide is not one the canopy can fly",
        )
    return GlideResult(
        alpha=_scalar(alpha),
        CL=_scalar(cl),
        CD=_scalar(cd),
        gamma=_scalar(gamma),
        CT=_scalar(ct),
        V=_scalar(V),
        u=_scalar(V * np.cos(gamma)),
        w=_scalar(V * np.sin(gamma)),
        altitude=_scalar(h),
        density=_scalar(rho),
        warnings=warnings,
        stall_alpha=stall,
    )


def glide(
    system: System,
    *,
    alpha: float | np.ndarray | None = None,
    CL: float | np.ndarray | None = None,
    altitude: float | np.ndarray = 0.0,
) -> GlideResult:
    """Steady glide of `system` with the analytical model of §4 (see `steady_glide`)."""
    return steady_glide(system_aero(system), system.weight, alpha=alpha, CL=CL, altitude=altitude)


@dataclass(frozen=True)
class WingLoadingChart:
    """Fig 22: glide speeds over wing loading (rows) and L/D (columns)."""

    wing_loading: np.ndarray  # kg/m²
    L_D: np.ndarray
    CL: float
    altitude: float
    V: np.ndarray  # m/s, shape (n_loading, n_LD)
    u: np.ndarray
    w: np.ndarray

    def records(self) -> list[dict]:
        """One flat row per (wing loading, L/D) pair (for CSV)."""
        return [
            {
                "wing_loading": float(m),
                "L_D": float(l_d),
                "V": float(self.V[i, j]),
                "u": float(self.u[i, j]),
                "w": float(self.w[i, j]),
            }
            for i, m in enumerate(self.wing_loading)
            for j, l_d in enumerate(self.L_D)
        ]

    def to_dict(self) -> dict:
        """Plain lists."""
        return {
            "CL": self.CL,
            "altitude": self.altitude,
            "wing_loading": self.wing_loading.tolist(),
            "L_D": self.L_D.tolist(),
            "V": self.V.tolist(),
            "u": self.u.tolist(),
            "w": self.w.tolist(),
        }


def wing_loading_chart(
    wing_loading: np.ndarray,
    L_D: np.ndarray,
    CL: float = DESIGN_CL,
    altitude: float = 0.0,
) -> WingLoadingChart:
    """Horizontal and vertical speeds against wing loading for several L/D, Fig 22.

    wing_loading: mass per area, kg/m²; L_D: lift-to-drag ratios; CL: design lift
    coefficient; altitude: m (ISA). Eqs (10), (13), (14).
    """
    m_s = np.asarray(wing_loading, dtype=float)
    ld = np.asarray(L_D, dtype=float)
    if not np.all((m_s > 0) & (m_s <= MAX_WING_LOADING)):
        raise InputError(
            "wing_loading", m_s.tolist(), f"must be > 0 and at most {MAX_WING_LOADING:g} kg/m²"
        )
    if not np.all((ld >= 0.5) & (ld <= 20.0)):
        raise InputError("L_D", ld.tolist(), "must be from 0.5 to 20")
    if not CL > 0:
        raise InputError("CL", CL, "must be > 0")
    cd = CL / ld[None, :]
    V = glide_speed(m_s[:, None] * G0, density(altitude), np.hypot(CL, cd))
    gamma = glide_angle(CL, cd)
    return WingLoadingChart(
        wing_loading=m_s,
        L_D=ld,
        CL=float(CL),
        altitude=float(altitude),
        V=V,
        u=V * np.cos(gamma),
        w=V * np.sin(gamma),
    )
