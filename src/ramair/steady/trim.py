"""Rigging and longitudinal static stability, eqs (15)–(16) of §6: pitching moment, trim,
the rigging angle for a design C_L, the brake sweep and the glide into a head wind.

The system is taken as rigid, the canopy mass at its quarter chord. About that point,

    C_M = C_m,c/4 + (R/c)[C_L,s sin φ − C_D,s cos φ] + (R/2c)[C_L,l sin φ − C_D,l cos φ]
          − (m_s/m)(R/c)·C_T·sin θ,              φ = α + μ,  θ = α + μ − γ

where the last term is eq (16)'s m_s g R sin θ/(½ρV²Sc) with ½ρV²S = W/C_T from eq (13):
in a steady glide it depends on α only. The payload angle θ follows the glide,
tan γ = C_D/C_L. A trim is an α with C_M = 0; it is statically stable where dC_M/dα < 0.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np
from scipy.optimize import brentq

from ramair.aero.model import AeroModel, alpha_for_lift
from ramair.aero.table import system_aero, with_rigging
from ramair.environment.atmosphere import density
from ramair.errors import AnalysisError, InputError, NoSolutionError
from ramair.quantities import Quantity, quantity
from ramair.steady.glide import ALPHA_SEARCH, glide_angle, glide_speed
from ramair.system import System

#: Angles of attack (rad) searched for trim points, and the scan step.
TRIM_SEARCH = (np.radians(-10.0), np.radians(60.0))
TRIM_STEP = np.radians(0.25)
#: Largest head (or tail) wind taken for the glide over the ground, m/s.
MAX_HEADWIND = 100.0
#: Rigging angles (rad) searched by `rig_for_cl`.
RIGGING_SEARCH = (np.radians(-30.0), np.radians(40.0))


class NoTrimError(AnalysisError):
    """No statically stable equilibrium exists in the searched range of angle of attack."""


@dataclass(frozen=True)
class PitchGeometry:
    """What eq (16) needs of the system besides its aerodynamics.

    R_over_c: payload distance from the quarter chord over chord; payload_fraction: m_s/m
    (the canopy's own mass sits at the quarter chord and adds no moment); rigging: μ, rad.
    """

    R_over_c: float
    payload_fraction: float
    rigging: float

    @classmethod
    def of(cls, system: System) -> PitchGeometry:
        if not system.mass > 0:
            raise InputError(
                "payload.mass",
                system.payload.mass,
                "trim needs a weight: payload mass + canopy mass > 0",
            )
        return cls(
            R_over_c=system.line_length / system.canopy.chord,
            payload_fraction=system.payload.mass / system.mass,
            rigging=system.rigging.angle,
        )


@dataclass(frozen=True)
class MomentBalance:
    """Eq (16) term by term at angles of attack α (rad) with brakes δ (rad)."""

    alpha: np.ndarray
    CL: np.ndarray
    CD: np.ndarray
    gamma: np.ndarray
    theta: np.ndarray
    canopy: np.ndarray  # C_m,c/4
    payload_aero: np.ndarray  # (R/c)[C_L,s sin φ − C_D,s cos φ]
    lines: np.ndarray  # (R/2c)[C_L,l sin φ − C_D,l cos φ]
    weight: np.ndarray  # −(m_s/m)(R/c) C_T sin θ

    @property
    def CM(self) -> np.ndarray:
        """The system's pitching moment coefficient about the canopy quarter chord."""
        return self.canopy + self.payload_aero + self.lines + self.weight

    @property
    def CT(self) -> np.ndarray:
        return np.hypot(self.CL, self.CD)


def moment_balance(
    aero: AeroModel,
    geometry: PitchGeometry,
    alpha: np.ndarray | float,
    brake: np.ndarray | float = 0.0,
) -> MomentBalance:
    """The terms of eq (16) for any AeroModel; α and δ (rad) broadcast."""
    c = aero.coefficients(alpha, brake)
    if c.canopy.Cm is None:
        raise InputError(
            "canopy.cm0",
            None,
            "trim needs the canopy's pitching moment: give canopy.cm0 or canopy.section",
        )
    alpha = np.asarray(alpha, dtype=float)
    CL, CD = c.CL, c.CD
    gamma = glide_angle(CL, CD)
    phi = alpha + geometry.rigging
    theta = phi - gamma
    s, co = np.sin(phi), np.cos(phi)
    Rc = geometry.R_over_c
    return MomentBalance(
        alpha=np.broadcast_to(alpha, np.shape(CL)),
        CL=CL,
        CD=CD,
        gamma=gamma,
        theta=theta,
        canopy=c.canopy.Cm,
        payload_aero=Rc * (c.payload.CL * s - c.payload.CD * co),
        lines=0.5 * Rc * (c.lines.CL * s - c.lines.CD * co),
        weight=-geometry.payload_fraction * Rc * np.hypot(CL, CD) * np.sin(theta),
    )


def pitching_moment(
    system: System,
    alpha: np.ndarray | float,
    brake: np.ndarray | float = 0.0,
    rigging: float | None = None,
) -> np.ndarray:
    """C_M about the canopy quarter chord, eq (16), at α and δ (rad); μ (rad) overrides the
    system's rigging angle."""
    aero, geometry = _model(system, rigging)
    return moment_balance(aero, geometry, alpha, brake).CM


def _model(
    system: System, rigging: float | None = None, aero: AeroModel | None = None
) -> tuple[AeroModel, PitchGeometry]:
    aero = system_aero(system) if aero is None else aero
    geometry = PitchGeometry.of(system)
    if rigging is not None:
        aero = with_rigging(aero, rigging)
        geometry = replace(geometry, rigging=float(rigging))
    return aero, geometry


@dataclass(frozen=True)
class TrimResult:
    """A trimmed steady glide: angles rad, speeds m/s (w down), dCm_dalpha per rad."""

    alpha: float
    brake: float
    rigging: float
    CL: float
    CD: float
    gamma: float
    theta: float
    CT: float
    V: float
    u: float
    w: float
    dCm_dalpha: float
    stall_alpha: float
    altitude: float
    density: float
    headwind: float = 0.0
    other_trims: tuple[dict, ...] = ()
    warnings: tuple[str, ...] = field(default=())

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("alpha_deg", "angle of attack α", "deg", 2, "α"),
        quantity("CL", "lift coefficient CL", "", 4, "CL"),
        quantity("CD", "drag coefficient CD", "", 4, "CD"),
        quantity("L_D", "lift-to-drag ratio L/D", "", 3, "L/D"),
        quantity("gamma_deg", "glide angle γ", "deg", 2, "γ"),
        quantity("theta_deg", "payload angle θ", "deg", 2, "θ"),
        quantity("V", "speed on the path V", "m/s", 2, "V"),
        quantity("u", "horizontal speed u", "m/s", 2, "u"),
        quantity("w", "rate of descent w", "m/s", 2, "w"),
        quantity("dCm_dalpha", "static stability dCM/dα", "1/rad", 3, "dCM/dα"),
        quantity("stall_alpha_deg", "stall angle", "deg", 2, "stall α"),
        quantity("stalled", "stalled (trim beyond the stall)"),
    )
    #: Shown when there is a head wind.
    HEADWIND_QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("ground_gamma_deg", "glide angle over the ground", "deg", 2, "γ ground"),
        quantity("ground_speed", "speed over the ground (− : drifting back)", "m/s", 2, "u ground"),
    )
    RIGGING: ClassVar[Quantity] = quantity("rigging_deg", "rigging angle μ", "deg", 2, "μ")

    @property
    def L_D(self) -> float:
        return self.CL / self.CD

    @property
    def penetrates(self) -> bool:
        """The system makes way over the ground into the head wind."""
        return bool(self.u > self.headwind)

    @property
    def stalled(self) -> bool:
        """The trim lies beyond the canopy's stall angle."""
        return self.alpha > self.stall_alpha

    @property
    def ground_speed(self) -> float:
        """Horizontal speed over the ground into the head wind, m/s (negative: drifting back)."""
        return self.u - self.headwind

    @property
    def ground_gamma(self) -> float | None:
        """Glide angle over the ground into the head wind, rad; None when the head wind is at
        or above the horizontal airspeed (no penetration: the system drifts back)."""
        if not self.penetrates:
            return None
        return float(np.arctan2(self.w, self.ground_speed))

    def to_row(self) -> dict:
        """`to_dict` without its lists (other trims, warnings): one flat table row."""
        return {k: v for k, v in self.to_dict().items() if k not in ("other_trims", "warnings")}

    def to_dict(self) -> dict:
        """Plain numbers, angles in degrees."""
        return {
            "alpha_deg": float(np.degrees(self.alpha)),
            "CL": self.CL,
            "CD": self.CD,
            "L_D": self.L_D,
            "gamma_deg": float(np.degrees(self.gamma)),
            "theta_deg": float(np.degrees(self.theta)),
            "CT": self.CT,
            "V": self.V,
            "u": self.u,
            "w": self.w,
            "dCm_dalpha": self.dCm_dalpha,
            "stalled": self.stalled,
            "stall_alpha_deg": float(np.degrees(self.stall_alpha)),
            "brakes_deg": float(np.degrees(self.brake)),
            "rigging_deg": float(np.degrees(self.rigging)),
            "altitude": self.altitude,
            "density": self.density,
            "headwind": self.headwind,
            "ground_speed": self.ground_speed,
            "penetrates": self.penetrates,
            "ground_gamma_deg": None
            if self.ground_gamma is None
            else float(np.degrees(self.ground_gamma)),
            "other_trims": [dict(t) for t in self.other_trims],
            "warnings": list(self.warnings),
        }


def ground_gamma_deg(trims) -> np.ndarray:
    """Glide angles over the ground of trims, deg; NaN (a gap in a plot) where the system
    does not penetrate the head wind."""
    return np.array(
        [np.nan if t.ground_gamma is None else np.degrees(t.ground_gamma) for t in trims]
    )


def _crossings(cm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Indices i where C_M changes sign between grid points i and i+1: falling (stable)
    and rising (unstable)."""
    s = np.sign(cm)
    falling = np.flatnonzero((s[:-1] > 0) & (s[1:] <= 0))
    rising = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
    return falling, rising


def trim(
    system: System,
    brake: float = 0.0,
    altitude: float = 0.0,
    headwind: float = 0.0,
    rigging: float | None = None,
    aero: AeroModel | None = None,
) -> TrimResult:
    """The statically stable trim of `system` at brake deflection `brake` (rad).

    Scans α over TRIM_SEARCH for the zeros of C_M (eq 16); the stable ones (C_M falling
    through zero) are refined and the lowest is returned — the equilibrium reached from
    normal flight; the others are listed in `other_trims`. A trim beyond the stall carries
    a warning and `stalled`; no stable zero raises NoTrimError with the reason.
    altitude: m (ISA); headwind: m/s, for the glide angle over the ground; rigging: μ, rad;
    aero: the AeroModel to trim (default the system's own, `system_aero`).
    """
    aero, geometry = _model(system, rigging, aero)
    return _trim(system, aero, geometry, brake, altitude, headwind)


def _trim(
    system: System,
    aero: AeroModel,
    geometry: PitchGeometry,
    brake: float,
    altitude: float,
    headwind: float,
) -> TrimResult:
    check_headwind(headwind)
    _check_brake(system, brake)
    grid = np.arange(TRIM_SEARCH[0], TRIM_SEARCH[1] + TRIM_STEP / 2, TRIM_STEP)
    cm = moment_balance(aero, geometry, grid, brake).CM
    falling, rising = _crossings(cm)
    if falling.size == 0:
        side = (
            "nose-up (positive)"
            if np.all(cm > 0)
            else (
                "nose-down (negative)" if np.all(cm < 0) else "rising through zero only (unstable)"
            )
        )
        raise NoTrimError(
            f"no stable trim for α between {np.degrees(TRIM_SEARCH[0]):g}° and "
            f"{np.degrees(TRIM_SEARCH[1]):g}° at brakes {np.degrees(brake):g}° and rigging "
            f"{np.degrees(geometry.rigging):g}°: the pitching moment is {side} throughout"
        )

    def cm_at(a: float) -> float:
        return float(moment_balance(aero, geometry, a, brake).CM)

    roots = [brentq(cm_at, grid[i], grid[i + 1], xtol=1e-12) for i in falling]
    # An equilibrium without lift is no glide (γ would pass 90°): it is not a trim.
    lifting = [a for a in roots if float(moment_balance(aero, geometry, a, brake).CL) > 0]
    if not lifting:
        raise NoTrimError(
            f"no gliding trim at brakes {np.degrees(brake):g}° and rigging "
            f"{np.degrees(geometry.rigging):g}°: the pitching moment balances only at α "
            + ", ".join(f"{np.degrees(a):.1f}°" for a in roots)
            + ", where the system gives no lift"
        )
    roots = lifting
    unstable = [brentq(cm_at, grid[i], grid[i + 1], xtol=1e-12) for i in rising]
    alpha = roots[0]
    h = 1e-5
    slope = (cm_at(alpha + h) - cm_at(alpha - h)) / (2 * h)
    b = moment_balance(aero, geometry, alpha, brake)
    rho = float(density(altitude))
    ct = float(b.CT)
    V = float(glide_speed(system.weight / aero.reference_area, rho, ct))
    gamma = float(b.gamma)
    stall = float(aero.stall_angle(brake))
    others = tuple({"alpha_deg": float(np.degrees(a)), "stable": True} for a in roots[1:]) + tuple(
        {"alpha_deg": float(np.degrees(a)), "stable": False} for a in unstable
    )
    warnings = []
    if alpha > stall:
        warnings.append(
            f"trim at α {np.degrees(alpha):.1f}° lies beyond the stall "
            f"(α {np.degrees(stall):.1f}°): eqs (1)–(7) hold only before the stall, so this is "
            "not a normal glide — increase the rigging angle or reduce the brakes"
        )
    u = V * np.cos(gamma)
    if headwind >= u:
        warnings.append(
            f"no penetration: the {headwind:g} m/s head wind is at or above the horizontal "
            f"airspeed ({u:.2f} m/s), so the system drifts back at {headwind - u:.2f} m/s"
        )
    if len(roots) > 1:
        warnings.append(
            f"{len(roots)} stable trims; the lowest (α {np.degrees(alpha):.1f}°) is reported, "
            "the one reached from normal flight"
        )
    return TrimResult(
        alpha=float(alpha),
        brake=float(brake),
        rigging=float(geometry.rigging),
        CL=float(b.CL),
        CD=float(b.CD),
        gamma=gamma,
        theta=float(b.theta),
        CT=ct,
        V=V,
        u=u,
        w=V * np.sin(gamma),
        dCm_dalpha=float(slope),
        stall_alpha=stall,
        altitude=float(altitude),
        density=rho,
        headwind=float(headwind),
        other_trims=others,
        warnings=tuple(warnings),
    )


def check_headwind(headwind: float) -> float:
    """A head wind (m/s) a trim can be asked for, or InputError naming it."""
    if not (np.isfinite(headwind) and abs(headwind) <= MAX_HEADWIND):
        raise InputError(
            "headwind",
            headwind,
            f"must be a speed between -{MAX_HEADWIND:g} and {MAX_HEADWIND:g} m/s",
        )
    return headwind


def _check_brake(system: System, brake: float) -> None:
    if not 0.0 <= brake <= system.brakes.max + 1e-12:
        raise InputError(
            "brakes_deg",
            float(np.degrees(brake)),
            f"must be between 0 and {np.degrees(system.brakes.max):g} (full brakes)",
        )


def rig_for_cl(system: System, CL: float, brake: float = 0.0, altitude: float = 0.0) -> TrimResult:
    """The rigging angle μ that trims `system` at total lift coefficient `CL` (§6.1).

    For each μ the α giving `CL` is found; μ is then where C_M vanishes there. The trim at
    that μ is recomputed and must be the stable one at `CL`, or NoSolutionError says why.
    """
    if not (np.isfinite(CL) and CL > 0):
        raise InputError("cl", CL, "design lift coefficient must be a number > 0")
    _check_brake(system, brake)
    base, geometry = _model(system)

    def residual(mu: float) -> float:
        aero = with_rigging(base, mu)
        a = alpha_for_lift(aero, CL, *ALPHA_SEARCH, brake=brake)
        return float(moment_balance(aero, replace(geometry, rigging=float(mu)), a, brake).CM)

    mus = np.linspace(*RIGGING_SEARCH, 36)
    res = np.array([residual(m) for m in mus])
    change = np.flatnonzero(np.sign(res[:-1]) != np.sign(res[1:]))
    if change.size == 0:
        raise NoSolutionError(
            f"no rigging angle between {np.degrees(RIGGING_SEARCH[0]):g}° and "
            f"{np.degrees(RIGGING_SEARCH[1]):g}° trims the system at CL {CL:g}"
        )
    mu = brentq(residual, mus[change[0]], mus[change[0] + 1], xtol=1e-12)
    result = _trim(
        system,
        with_rigging(base, mu),
        replace(geometry, rigging=float(mu)),
        brake,
        altitude,
        0.0,
    )
    if abs(result.CL - CL) > 1e-6:
        raise NoSolutionError(
            f"rigging {np.degrees(mu):.2f}° balances the moment at CL {CL:g}, but that "
            f"equilibrium is not the stable trim (which is at CL {result.CL:.3f})"
        )
    return result


@dataclass(frozen=True)
class BrakeSweep:
    """Trims over a range of brake deflection (Figs 31–33, 36)."""

    trims: tuple[TrimResult | None, ...]
    brakes: np.ndarray  # rad
    failures: tuple[str, ...]  # the reason where a trim is None

    COLUMNS: ClassVar[tuple[Quantity, ...]] = (
        quantity("brakes_deg", "brakes δ", "deg", 0, "δ"),
        *(
            q
            for q in TrimResult.QUANTITIES
            if q.key not in ("V", "dCm_dalpha", "stall_alpha_deg", "stalled")
        ),
    )

    def records(self) -> list[dict]:
        """One flat row per deflection (a failed trim gives its reason instead)."""
        return [
            t.to_row()
            if t is not None
            else {"brakes_deg": float(np.degrees(d)), "trimmed": False, "reason": why}
            for d, t, why in zip(self.brakes, self.trims, self.failures, strict=True)
        ]

    def warnings(self) -> list[str]:
        """The trims' warnings, one line for each kind over the range of brakes it spans."""
        trims = [t for t in self.trims if t is not None]

        def span(kind) -> str:
            d = [np.degrees(t.brake) for t in trims if kind(t)]
            return f"{d[0]:.0f}°" if len(d) == 1 else f"{d[0]:.0f}° to {d[-1]:.0f}°"

        out = []
        if any(t.stalled for t in trims):
            out.append(f"the trim lies beyond the stall at brakes {span(lambda t: t.stalled)}")
        if any(not t.penetrates for t in trims):
            out.append(
                f"no penetration into the {trims[0].headwind:g} m/s head wind at brakes "
                f"{span(lambda t: not t.penetrates)}: the system drifts back"
            )
        if any(len(t.other_trims) and sum(o["stable"] for o in t.other_trims) for t in trims):
            out.append("more than one stable trim at some deflections; the lowest is reported")
        return out

    def to_dict(self) -> dict:
        rows = []
        for d, t, why in zip(self.brakes, self.trims, self.failures, strict=True):
            rows.append(
                t.to_dict()
                if t is not None
                else {"brakes_deg": float(np.degrees(d)), "trimmed": False, "reason": why}
            )
        return {"rows": rows}


def brake_sweep(
    system: System,
    brakes: np.ndarray | None = None,
    altitude: float = 0.0,
    headwind: float = 0.0,
    aero: AeroModel | None = None,
) -> BrakeSweep:
    """Trim at each brake deflection (rad; default 0 to full brakes in 46 steps); `aero`
    as for `trim`."""
    if brakes is None:
        brakes = np.linspace(0.0, system.brakes.max, 46)
    aero, geometry = _model(system, aero=aero)
    trims, failures = [], []
    for d in np.asarray(brakes, dtype=float):
        try:
            trims.append(_trim(system, aero, geometry, float(d), altitude, headwind))
            failures.append("")
        except NoTrimError as exc:
            trims.append(None)
            failures.append(str(exc))
    return BrakeSweep(
        trims=tuple(trims), brakes=np.asarray(brakes, dtype=float), failures=tuple(failures)
    )


@dataclass(frozen=True)
class MomentCurves:
    """C_M against α for several rigging angles (Figs 27–30, 34–35)."""

    alpha: np.ndarray  # rad
    rigging: np.ndarray  # rad
    brake: float  # rad
    CM: np.ndarray  # (n_rigging, n_alpha)
    stall_alpha: float

    def to_dict(self) -> dict:
        return {
            "alpha_deg": np.degrees(self.alpha).tolist(),
            "rigging_deg": np.degrees(self.rigging).tolist(),
            "brakes_deg": float(np.degrees(self.brake)),
            "CM": self.CM.tolist(),
            "stall_alpha_deg": float(np.degrees(self.stall_alpha)),
        }


def moment_curves(
    system: System, rigging: np.ndarray, brake: float = 0.0, alpha: np.ndarray | None = None
) -> MomentCurves:
    """C_M(α) of eq (16) for each rigging angle in `rigging` (rad) at brakes `brake` (rad)."""
    alpha = np.radians(np.linspace(-5.0, 30.0, 141)) if alpha is None else np.asarray(alpha)
    base, geometry = _model(system)
    rows = [
        moment_balance(
            with_rigging(base, mu), replace(geometry, rigging=float(mu)), alpha, brake
        ).CM
        for mu in np.asarray(rigging, dtype=float)
    ]
    return MomentCurves(
        alpha=alpha,
        rigging=np.asarray(rigging, dtype=float),
        brake=float(brake),
        CM=np.array(rows),
        stall_alpha=float(base.stall_angle(brake)),
    )
