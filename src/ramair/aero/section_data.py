"""The section numbers the wing model uses — typed in, or solved by the panel method of §3.2.

Kept apart from `section.py` so that a canopy whose a0 and αZL are typed in never loads the
panel solver (numba, SciPy's splines): `ramair glide` on such a system starts faster.
"""

from __future__ import annotations

from dataclasses import dataclass

from ramair.errors import InputError
from ramair.system import Canopy


@dataclass(frozen=True)
class SectionData:
    """The section numbers the wing model uses: a0 (1/rad), α_ZL (rad), C_m0 (None if not
    known), and where they came from."""

    a0: float
    alpha_zero_lift: float
    cm0: float | None
    source: str


def section_data(canopy: Canopy) -> SectionData:
    """a0, α_ZL and C_m0 of a canopy: typed in, or computed from its `section` (cached)."""
    spec = canopy.section
    if spec is None:
        return SectionData(
            a0=canopy.lift_slope_2d,
            alpha_zero_lift=canopy.alpha_zero_lift,
            cm0=canopy.cm0,
            source="given",
        )
    from ramair.aero.section import named_section

    try:
        ch = named_section(spec.airfoil, spec.thickness, spec.inlet, spec.cut_angle, spec.panels)
    except InputError as exc:
        field = {
            "airfoil": "airfoil",
            "inlet": "inlet",
            "thickness": "thickness",
            "cut_angle_deg": "cut_angle_deg",
        }.get(exc.field.split(".")[-1], "airfoil")
        raise InputError(f"canopy.section.{field}", exc.value, exc.allowed) from None
    return SectionData(
        a0=ch.a0,
        alpha_zero_lift=ch.alpha_zero_lift,
        cm0=ch.cm0,
        source=f"panel solution: {ch.name}",
    )
