"""The ram-air parachute system: wing with arc-anhedral, suspension lines and store, eqs (5)–(7).

Canopy (§4.2, eq 5 and the canopy terms of eq 7):

    C_L,c = a·x·cos²β + k1·sin²x·cos x,      x = α − α_ZL,  β = b/(4R)
    C_D,c = C_D0 + a²x²(1 + δ)/(πA) + k1·sin³x

Lines (eq 6, §6.1): each line of diameter d and length R sees the cross-flow component
V·cos(α + μ) and has a cross-flow drag coefficient ≈ 1, so its normal force per unit
dynamic pressure is n·R·d·cos²(α + μ), resolved into

    C_D,l =  f·cos³(α + μ),   C_L,l = −f·cos²(α + μ)·sin(α + μ),   f = κ·C_d·n·R·d / S

where κ is the cascade factor (0.8 for cascaded lines, §4.5) and μ the rigging angle.
With μ = 0 this is eq (6) of §4.3; §6.1 writes it with α + μ.

Store: C_D,s = (C_D·S)_s / S and a lift C_L,s, both referred to canopy area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ramair.aero.model import ForceCoefficients, SystemCoefficients
from ramair.aero.section_data import section_data
from ramair.aero.wing import (
    FlapModel,
    circulation_lift,
    induced_drag,
    nonlinear_drag,
    nonlinear_factor,
    nonlinear_lift,
    profile_drag_parts,
    wing_lift_slope,
)
from ramair.errors import InputError
from ramair.system import System

#: Shortest lines the arc-anhedral construction allows: the canopy arc under 180°.
MIN_LENGTH_RATIO = 1.0 / (2.0 * np.pi)


def anhedral_angle(span: np.ndarray | float, line_length: np.ndarray | float) -> np.ndarray:
    """Arc-anhedral angle β = b/(4R), rad (§4.2, Fig 14); span b and line length R in m."""
    return np.asarray(span, dtype=float) / (4.0 * np.asarray(line_length, dtype=float))


def line_drag_factor(
    count: np.ndarray | float,
    length: np.ndarray | float,
    diameter: float,
    area: np.ndarray | float,
    drag_coefficient: float = 1.0,
    cascade_factor: float = 1.0,
) -> np.ndarray:
    """f = κ·C_d·n·R·d/S, the line drag coefficient at zero cross-flow angle (eq 6).

    count n; length R, m; diameter d, m; area S, m²; drag_coefficient C_d of a line in
    cross-flow (≈ 1.0, §4.3); cascade_factor κ.
    """
    return cascade_factor * drag_coefficient * np.asarray(count) * length * diameter / area


def line_coefficients(
    factor: np.ndarray | float, alpha: np.ndarray, rigging: np.ndarray | float
) -> ForceCoefficients:
    """Line lift and drag for angle of attack `alpha` and rigging angle `rigging` (rad), eq (6)."""
    phi = alpha + rigging
    c = np.cos(phi)
    fc2 = factor * c * c
    return ForceCoefficients(CL=-fc2 * np.sin(phi), CD=fc2 * c)


@dataclass(frozen=True)
class ParachuteAero:
    """The analytical system AeroModel of §4, eqs (5)–(7).

    Every parameter may be an array; coefficients then broadcast over design points and
    angles of attack together (the design sweeps use this).
    """

    reference_area: np.ndarray | float  # S, m²
    reference_chord: np.ndarray | float  # c, m
    aspect_ratio: np.ndarray | float  # A
    lift_slope: np.ndarray | float  # a, 1/rad (eq 1)
    delta: np.ndarray | float  # δ (eq 4)
    k1: np.ndarray | float  # eq (2)
    alpha_zero_lift: float  # rad
    anhedral: np.ndarray | float  # β, rad
    profile: dict  # C_D0 by item (eq 7's C_D0)
    line_factor: np.ndarray | float  # f = κ C_d n R d / S
    rigging: float  # μ, rad
    payload_cd: np.ndarray | float  # C_D,s
    payload_cl: float  # C_L,s
    flap: FlapModel  # brakes
    cm0: float | None  # canopy C_m about c/4 at zero lift; None if not known
    aerodynamic_centre: float  # x_ac/c of the canopy lift
    stall_cl: float  # flat-wing circulation C_L at the stall

    @classmethod
    def from_system(
        cls,
        system: System,
        *,
        area: np.ndarray | float | None = None,
        aspect_ratio: np.ndarray | float | None = None,
        inlet_height: np.ndarray | float | None = None,
        length_ratio: np.ndarray | float | None = None,
    ) -> ParachuteAero:
        """The model of `system`, optionally with some design parameters replaced by arrays.

        What a replaced parameter leaves fixed follows the system file: lines given per area
        scale in number with area, a line length given as R/b scales with span, a store
        drag area stays an area.

        area: S, m²; aspect_ratio: A; inlet_height: h/c; length_ratio: R/b.
        """
        canopy, lines = system.canopy, system.lines
        S = np.asarray(canopy.area if area is None else area, dtype=float)
        A = np.asarray(canopy.aspect_ratio if aspect_ratio is None else aspect_ratio, dtype=float)
        for name, value in (("area", S), ("aspect_ratio", A)):
            if np.any(~np.isfinite(value)) or np.any(value <= 0):
                raise InputError(name, value.tolist(), "must be > 0")
        if inlet_height is not None:
            h = np.asarray(inlet_height, dtype=float)
            if np.any(~((h >= 0) & (h < 1))):
                raise InputError(
                    "inlet_height", h.tolist(), "must be a fraction of chord in [0, 1)"
                )
        span = np.sqrt(A * S)
        if length_ratio is not None:
            R = np.asarray(length_ratio, dtype=float) * span
        elif lines.length_ratio is not None:
            R = lines.length_ratio * span
        else:
            R = np.broadcast_to(system.line_length, span.shape)
        if np.any(R / span <= MIN_LENGTH_RATIO):
            raise InputError(
                "length_ratio",
                np.asarray(R / span).tolist(),
                f"must be > 1/(2π) = {MIN_LENGTH_RATIO:.3f} (arc of the canopy under 180°)",
            )
        count = np.rint(lines.per_area * S) if lines.count is None else lines.count
        section = section_data(canopy)
        a, delta = wing_lift_slope(A, section.a0)
        if system.payload.drag_area is not None:
            payload_cd = system.payload.drag_area / S
        else:
            payload_cd = system.payload_drag_coefficient
        return cls(
            reference_area=S,
            reference_chord=S / span,
            aspect_ratio=A,
            lift_slope=a,
            delta=delta,
            k1=nonlinear_factor(A),
            alpha_zero_lift=section.alpha_zero_lift,
            anhedral=anhedral_angle(span, R),
            profile=profile_drag_parts(canopy, inlet_height, S),
            line_factor=line_drag_factor(
                count, R, lines.diameter, S, lines.drag_coefficient, lines.cascade_factor
            ),
            rigging=system.rigging.angle,
            payload_cd=payload_cd,
            payload_cl=system.payload.lift_coefficient,
            flap=FlapModel.from_brakes(system.brakes),
            cm0=section.cm0,
            aerodynamic_centre=canopy.aerodynamic_centre,
            stall_cl=canopy.stall_cl,
        )

    def coefficients(
        self, alpha: np.ndarray | float, brake: np.ndarray | float = 0.0
    ) -> SystemCoefficients:
        """Eqs (5)–(7) at angle of attack `alpha` with symmetric brake deflection `brake`
        (both rad); broadcasts with the parameters.

        The brakes add the flap incidence τ_f·δ_e to the circulation lift (so also to the
        induced drag), the profile drag of the deflected fabric and the flap's camber moment.
        The canopy moment about its quarter chord is C_m0 − (x_ac − ¼)·C_L,c + ΔC_m,flap.
        """
        alpha = np.asarray(alpha, dtype=float)
        x = alpha - self.alpha_zero_lift
        braked = np.any(brake != 0.0)
        clc = circulation_lift(self.lift_slope, x + self.flap.incidence(brake) if braked else x)
        cos_b = np.cos(self.anhedral)
        canopy_cl = clc * (cos_b * cos_b)
        induced = induced_drag(clc, self.aspect_ratio, self.delta)
        shape = np.shape(canopy_cl)
        parts = {k: np.broadcast_to(v, shape) for k, v in self.profile.items()}
        parts["induced"] = induced
        if np.any(self.k1 != 0.0):
            canopy_cl = canopy_cl + nonlinear_lift(self.k1, x)
            parts["normal_force"] = np.broadcast_to(nonlinear_drag(self.k1, x), shape)
        else:  # A > 2.5: no normal-force terms; skip their trigonometry
            parts["normal_force"] = np.broadcast_to(0.0, shape)
        parts["brakes"] = np.broadcast_to(self.flap.drag(brake) if braked else 0.0, shape)
        canopy_cd = sum(parts.values())
        lines = line_coefficients(self.line_factor, alpha, self.rigging)
        parts["lines"] = lines.CD
        payload_cd = np.broadcast_to(self.payload_cd, shape)
        parts["store"] = payload_cd
        canopy_cm = None
        if self.cm0 is not None:
            canopy_cm = self.cm0 - (self.aerodynamic_centre - 0.25) * canopy_cl
            if braked:
                # Lifting line: a section's moment about its quarter chord does not feel the
                # downwash, so the wing keeps the thin-aerofoil camber moment of the flap.
                canopy_cm = canopy_cm + self.flap.moment_increment(brake)
            canopy_cm = np.broadcast_to(canopy_cm, shape)
        return SystemCoefficients(
            alpha=alpha,
            canopy=ForceCoefficients(CL=canopy_cl, CD=canopy_cd, Cm=canopy_cm),
            lines=lines,
            payload=ForceCoefficients(CL=np.broadcast_to(self.payload_cl, shape), CD=payload_cd),
            drag_parts=parts,
        )

    def stall_angle(self, brake: np.ndarray | float = 0.0) -> np.ndarray:
        """Angle of attack (rad) at which the canopy stalls.

        Clean: where the flat wing's circulation lift a·(α − α_ZL) reaches `stall_cl` (its
        centre section sees the full incidence; the arc only tilts the outer sections).
        Braked: lowered by `stall_shift`·τ_f·δ_e — 0 keeps the stall angle (the brakes raise
        C_L,max by their whole lift), 1 keeps C_L,max (the stall comes τ_f·δ_e earlier).
        """
        clean = self.alpha_zero_lift + self.stall_cl / self.lift_slope
        return clean - self.flap.stall_shift * self.flap.incidence(brake)
