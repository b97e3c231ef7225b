"""The low-aspect-ratio ram-air wing alone, eqs (1)–(4) of §3.3–3.4.

Angles are radians; x = α − α_ZL is the angle from zero lift. Every function broadcasts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ramair.aero.lifting_line import solve_lifting_line
from ramair.aero.model import ForceCoefficients, SystemCoefficients
from ramair.aero.section_data import section_data
from ramair.system import Brakes, Canopy


def hoerner_factor(aspect_ratio: np.ndarray | float, a0: float) -> np.ndarray:
    """Hoerner's reduction of the section slope for small A: k = (2πA/a0)·tanh(a0/(2πA)), §3.3."""
    A = np.asarray(aspect_ratio, dtype=float)
    return 2.0 * np.pi * A / a0 * np.tanh(a0 / (2.0 * np.pi * A))


def wing_lift_slope(aspect_ratio: np.ndarray | float, a0: float) -> tuple[np.ndarray, np.ndarray]:
    """Lift-curve slope a (1/rad) of a rectangular wing, eq (1), and its δ (eq 4).

    a0' = k·a0 (Hoerner); τ and δ come from the lifting line solved with a0', so that
    eq (1)'s a = πA a0' / (πA + a0'(1 + τ)) is the lifting-line slope for that section.

    aspect_ratio: A; a0: two-dimensional lift-curve slope, 1/rad.
    Returns (a, δ).
    """
    A = np.asarray(aspect_ratio, dtype=float)
    a0_eff = a0 * hoerner_factor(A, a0)
    ll = solve_lifting_line(A, a0_eff)
    a = np.pi * A * a0_eff / (np.pi * A + a0_eff * (1.0 + ll.tau))
    return a, ll.delta


def wing_factors(aspect_ratio: float, a0: float) -> dict[str, float]:
    """The wing model's numbers for one canopy: Hoerner's k, a0' = k·a0 (1/rad), the
    lifting-line τ and δ solved with a0', and the lift slope a of eq (1) (1/rad)."""
    k = float(hoerner_factor(aspect_ratio, a0))
    ll = solve_lifting_line(aspect_ratio, a0 * k)
    a, _ = wing_lift_slope(aspect_ratio, a0)
    return {
        "hoerner_k": k,
        "a0_effective": a0 * k,
        "tau": float(ll.tau),
        "delta": float(ll.delta),
        "lift_slope_3d": float(a),
    }


def nonlinear_factor(aspect_ratio: np.ndarray | float) -> np.ndarray:
    """k1 of the normal-force lift and drag increments, eq (2): 3.33 − 1.33A for A ≤ 2.5, else 0."""
    A = np.asarray(aspect_ratio, dtype=float)
    return np.where(A <= 2.5, 3.33 - 1.33 * A, 0.0)


def circulation_lift(a: np.ndarray | float, x: np.ndarray) -> np.ndarray:
    """Circulation lift coefficient C_LC = a·(α − α_ZL), §3.4 (a in 1/rad, x in rad)."""
    return a * x


def nonlinear_lift(k1: np.ndarray | float, x: np.ndarray) -> np.ndarray:
    """Lift increment from the normal velocity, k1·sin²x·cos x (second term of eq 3)."""
    s = np.sin(x)
    return k1 * s * s * np.cos(x)


def nonlinear_drag(k1: np.ndarray | float, x: np.ndarray) -> np.ndarray:
    """Drag increment from the normal velocity, k1·sin³x (third term of eq 4)."""
    s = np.sin(x)
    return k1 * s * s * s


def induced_drag(
    circulation_cl: np.ndarray, aspect_ratio: np.ndarray | float, delta: np.ndarray | float
) -> np.ndarray:
    """Induced drag C_LC²(1 + δ)/(πA), eq (4), from the circulation lift only."""
    return circulation_cl * circulation_cl * (1.0 + delta) / (np.pi * aspect_ratio)


def flap_effectiveness(chord_fraction: float) -> float:
    """Thin-aerofoil flap effectiveness τ_f = 1 − (θ_f − sin θ_f)/π, cos θ_f = 2·cf/c − 1.

    A flap deflected by δ raises the section lift as an incidence increment τ_f·δ (Glauert).
    """
    theta = np.arccos(2.0 * chord_fraction - 1.0)
    return float(1.0 - (theta - np.sin(theta)) / np.pi)


def flap_moment_factor(chord_fraction: float) -> float:
    """Thin-aerofoil ΔC_m about c/4 per radian of flap deflection: −¼(2 sin θ_f − sin 2θ_f)."""
    theta = np.arccos(2.0 * chord_fraction - 1.0)
    return float(-0.25 * (2.0 * np.sin(theta) - np.sin(2.0 * theta)))


def effective_deflection(brake: np.ndarray | float, saturation: float) -> np.ndarray:
    """Deflection that still turns the flow, δ_e = δ_s·tanh(δ/δ_s) (rad): equal to δ when small,
    saturating at δ_s once the flow leaves the deflected fabric."""
    return saturation * np.tanh(np.asarray(brake, dtype=float) / saturation)


def brake_profile_drag(
    brake: np.ndarray | float, full_drag: float, saturation: float, full: float
) -> np.ndarray:
    """Pressure drag of the deflected fabric, ΔC_D·tanh(δ/δ_s)/tanh(δ_max/δ_s): it grows with
    the flow turning the brakes produce, in step with their lift (§6.2: "C_L and C_D
    increase almost in proportion"), to `full_drag` at full brakes δ_max (rad)."""
    return (
        full_drag
        * np.tanh(np.asarray(brake, dtype=float) / saturation)
        / np.tanh(full / saturation)
    )


@dataclass(frozen=True)
class FlapModel:
    """Symmetric trailing-edge deflection as an equivalent plain flap (docs/brakes.md).

    tau: τ_f; moment: section ΔC_m/δ_e about c/4 (thin aerofoil); saturation: δ_s, rad;
    full_drag: fabric pressure drag at full brakes `full` (rad); stall_shift: part of τ_f·δ_e
    that lowers the stall angle.
    On the wing the lift increment is reduced like all lift (low aspect ratio, arc); the
    camber moment is kept (lifting line: section moments do not feel the downwash).
    """

    tau: float
    moment: float
    saturation: float
    full_drag: float
    full: float
    stall_shift: float

    @classmethod
    def from_brakes(cls, brakes: Brakes) -> FlapModel:
        """The flap model of a system's [brakes] description."""
        return cls(
            tau=flap_effectiveness(brakes.chord_fraction),
            moment=flap_moment_factor(brakes.chord_fraction),
            saturation=brakes.saturation,
            full_drag=brakes.full_drag,
            full=brakes.max,
            stall_shift=brakes.stall_shift,
        )

    def incidence(self, brake: np.ndarray | float) -> np.ndarray:
        """Incidence increment τ_f·δ_e (rad) for brake deflection `brake` (rad)."""
        return self.tau * effective_deflection(brake, self.saturation)

    def moment_increment(self, brake: np.ndarray | float) -> np.ndarray:
        """ΔC_m about c/4 of the camber the brakes add, moment·δ_e (thin aerofoil)."""
        return self.moment * effective_deflection(brake, self.saturation)

    def drag(self, brake: np.ndarray | float) -> np.ndarray:
        """Profile drag of the deflected fabric."""
        return brake_profile_drag(brake, self.full_drag, self.saturation, self.full)


def profile_drag_parts(
    canopy: Canopy,
    inlet_height: np.ndarray | float | None = None,
    area: np.ndarray | float | None = None,
) -> dict:
    """Profile drag C_D0 by item, §3.4: airfoil, roughness, inlet 0.5·h/c, stabiliser.

    inlet_height h/c and area S (m²) default to the canopy's own.
    """
    pd = canopy.profile_drag
    h = canopy.inlet_height if inlet_height is None else inlet_height
    return {
        "airfoil": pd.airfoil,
        "roughness": pd.roughness,
        "inlet": pd.inlet_factor * np.asarray(h, dtype=float),
        "stabiliser": pd.stabiliser_cd(canopy.area if area is None else area),
    }


@dataclass(frozen=True)
class WingAero:
    """The wing alone (no lines, no store, no anhedral): an AeroModel for eqs (3)–(4)."""

    reference_area: float  # S, m²
    reference_chord: float  # c, m
    aspect_ratio: float
    lift_slope: float  # a, 1/rad (eq 1)
    delta: float  # δ, eq (4)
    k1: float  # eq (2)
    alpha_zero_lift: float  # rad
    profile: dict  # C_D0 by item

    flap: FlapModel | None = None  # brakes; None: no trailing-edge deflection modelled

    @classmethod
    def from_canopy(cls, canopy: Canopy, brakes: Brakes | None = None) -> WingAero:
        """The wing model of a canopy's geometry and section data (brakes: default [brakes])."""
        section = section_data(canopy)
        a, delta = wing_lift_slope(canopy.aspect_ratio, section.a0)
        return cls(
            reference_area=canopy.area,
            reference_chord=canopy.chord,
            aspect_ratio=canopy.aspect_ratio,
            lift_slope=float(a),
            delta=float(delta),
            k1=float(nonlinear_factor(canopy.aspect_ratio)),
            alpha_zero_lift=section.alpha_zero_lift,
            profile={k: float(v) for k, v in profile_drag_parts(canopy).items()},
            flap=FlapModel.from_brakes(brakes or Brakes()),
        )

    def coefficients(
        self, alpha: np.ndarray | float, brake: np.ndarray | float = 0.0
    ) -> SystemCoefficients:
        """Eqs (3)–(4) at angle of attack `alpha` with brake deflection `brake` (rad)."""
        alpha = np.asarray(alpha, dtype=float)
        x = alpha - self.alpha_zero_lift
        braked = np.any(brake != 0.0) and self.flap is not None
        clc = circulation_lift(self.lift_slope, x + self.flap.incidence(brake) if braked else x)
        shape = np.broadcast_shapes(np.shape(clc), np.shape(brake))
        parts = {k: np.broadcast_to(v, shape) for k, v in self.profile.items()}
        parts["induced"] = np.broadcast_to(induced_drag(clc, self.aspect_ratio, self.delta), shape)
        parts["normal_force"] = np.broadcast_to(nonlinear_drag(self.k1, x), shape)
        parts["brakes"] = np.broadcast_to(self.flap.drag(brake) if braked else 0.0, shape)
        zero = np.zeros(shape)
        return SystemCoefficients(
            alpha=alpha,
            canopy=ForceCoefficients(
                CL=np.broadcast_to(clc + nonlinear_lift(self.k1, x), shape),
                CD=sum(parts.values()),
            ),
            lines=ForceCoefficients(zero, zero),
            payload=ForceCoefficients(zero, zero),
            drag_parts=parts,
        )
