"""What the models will use for a system: its derived geometry, the section data (typed in
or computed by the panel solver) and the wing model's factors — the `ramair system` view."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from ramair.aero.section_data import section_data
from ramair.aero.wing import wing_factors
from ramair.quantities import Quantity, quantity
from ramair.system import System


@dataclass(frozen=True)
class SystemSummary:
    """A system's derived geometry and aerodynamic inputs.

    derived: span, chord (m), nominal diameter (m), lines, line length (m), R/b, anhedral
    (deg), mass (kg), wing loading (kg/m²), sea-level mass ratio, section a0 (1/rad), αZL
    (deg), Cm0, and the wing model's Hoerner k, a0' (1/rad), τ, δ and lift slope (1/rad);
    section_source: where the section numbers come from; table: the canopy table, if any.
    """

    system: System
    derived: dict
    section_source: str
    table: str | None

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("span", "span b", "m", 3),
        quantity("chord", "chord c", "m", 3),
        quantity("nominal_diameter", "nominal diameter D0", "m", 3),
        quantity("line_count", "lines n"),
        quantity("line_length", "line length R", "m", 3),
        quantity("length_ratio", "line length ratio R/b", "", 3),
        quantity("anhedral_deg", "arc anhedral β = b/4R", "deg", 3),
        quantity("mass", "mass (payload + canopy)", "kg", 3),
        quantity("wing_loading", "wing loading", "kg/m²", 3),
        quantity("mass_ratio_sea_level", "mass ratio ms/(ρ S^1.5), sea level", "", 3),
        quantity("a0", "section lift slope a0", "1/rad", 3),
        quantity("alpha_zero_lift_deg", "zero-lift angle αZL", "deg", 3),
        quantity("cm0", "Cm0 about c/4", "", 3),
        quantity("hoerner_k", "Hoerner's k", "", 3),
        quantity("a0_effective", "a0' = k·a0", "1/rad", 3),
        quantity("tau", "lifting-line τ", "", 3),
        quantity("delta", "lifting-line δ", "", 3),
        quantity("lift_slope_3d", "wing lift slope a, eq (1)", "1/rad", 3),
    )

    @property
    def source_note(self) -> str:
        """One line: where the canopy's aerodynamics come from."""
        if self.table:
            return "canopy from the table " + self.table
        return "section data: " + self.section_source

    def to_dict(self) -> dict:
        return {
            "system": self.system.to_dict(),
            "derived": dict(self.derived),
            "section_source": self.section_source,
        }


def system_summary(system: System) -> SystemSummary:
    """The derived geometry and the aerodynamic inputs of `system`."""
    section = section_data(system.canopy)
    derived = {
        **system.derived(),
        "a0": section.a0,
        "alpha_zero_lift_deg": math.degrees(section.alpha_zero_lift),
        "cm0": section.cm0,
        **wing_factors(system.canopy.aspect_ratio, section.a0),
    }
    return SystemSummary(system, derived, section.source, system.canopy.table)
