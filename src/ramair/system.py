"""What the hardware is: canopy, suspension lines, payload and rigging of a ram-air system.

Every part is a frozen dataclass validated on construction. Files give angles in degrees
with a ``_deg`` suffix; inside, angles are radians. Errors name the field as the file
spells it (``canopy.area``), the value and what is allowed.
"""

from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import tomli_w

from ramair.errors import InputError
from ramair.files import load_toml, write_atomic

#: Sea-level ISA density used by default for the mass ratio (kg/m³), as §7.3 does.
SEA_LEVEL_DENSITY = 1.225
#: Standard gravity (m/s²).
G0 = 9.80665
#: The envelope of validated input: canopy areas (m²), aspect ratios, masses (kg) and the
#: rigging angle (deg); outside it a file is refused with the envelope stated.
MIN_AREA, MAX_AREA = 0.1, 10_000.0
ASPECT_RATIOS = (0.5, 8.0)
MAX_MASS = 100_000.0
MAX_RIGGING_DEG = 45.0
#: The density of a payload whose size is not given, kg/m³: an airdrop container of
#: 1000 kg is about 1.2 × 1.2 × 1.5 m (460 kg/m³).
PAYLOAD_DENSITY = 500.0


def _spec(kind: str, toml: str | None = None, default: Any = MISSING, **extra: Any) -> Any:
    """A dataclass field with the file key, its kind and unit conversion recorded."""
    meta = {"kind": kind, "toml": toml, **extra}
    if default is MISSING:
        return field(metadata=meta)
    return field(default=default, metadata=meta)


def _key(f: Any) -> str:
    return f.metadata.get("toml") or f.name


def _file_value(f: Any, value: Any) -> Any:
    """The value as the file would write it (degrees for angle fields)."""
    if f.metadata.get("deg") and isinstance(value, float):
        return math.degrees(value)
    return value


class _Validated:
    """Mixin: range checks that report the file's field name and units."""

    SECTION = ""

    def _path(self, key: str) -> str:
        return f"{self.SECTION}.{key}" if self.SECTION else key

    def _require(self, attr: str, ok: bool, allowed: str) -> None:
        if not ok:
            f = next(f for f in fields(self) if f.name == attr)
            raise InputError(self._path(_key(f)), _file_value(f, getattr(self, attr)), allowed)

    def _positive(self, *attrs: str) -> None:
        for attr in attrs:
            value = getattr(self, attr)
            if value is not None:
                self._require(attr, value > 0, "must be a number > 0")

    def _non_negative(self, *attrs: str) -> None:
        for attr in attrs:
            value = getattr(self, attr)
            if value is not None:
                self._require(attr, value >= 0, "must be a number >= 0")

    def _at_most(self, limit: float, *attrs: str, unit: str = "") -> None:
        """The validated envelope: values above `limit` are refused, naming it."""
        for attr in attrs:
            value = getattr(self, attr)
            if value is not None:
                self._require(
                    attr,
                    value <= limit,
                    f"must be at most {limit:g}{unit} (the envelope ramair's methods cover)",
                )

    def _unusual(self, attr: str, low: float, high: float, why: str) -> list[str]:
        """A warning when a value lies outside [low, high], where the methods were checked."""
        value = getattr(self, attr)
        if value is None or low <= value <= high:
            return []
        f = next(f for f in fields(self) if f.name == attr)
        shown = _file_value(f, value)
        return [f"{self._path(_key(f))} = {shown:.6g} is outside {low:g}–{high:g}: {why}"]

    def _one_of(self, a: str, b: str, required: bool = True) -> None:
        given = [n for n in (a, b) if getattr(self, n) is not None]
        if len(given) == 2:
            raise InputError(self._path(b), getattr(self, b), f"give either {a} or {b}, not both")
        if required and not given:
            raise InputError(self._path(a), None, f"required: give {a} or {b}")


@dataclass(frozen=True)
class ProfileDrag(_Validated):
    """Profile-drag build-up of the canopy, §3.4 (Ware and Hassell)."""

    SECTION = "canopy.profile_drag"
    airfoil: float = _spec("number", default=0.015)  # basic section CD
    roughness: float = _spec("number", default=0.004)  # surface irregularities, fabric
    inlet_factor: float = _spec("number", default=0.5)  # CD = inlet_factor · h/c
    stabiliser_area: float = _spec("number", default=0.0)  # m², pennants + stabilisers
    stabiliser_flapping: bool = _spec("bool", default=False)
    stabiliser_steady_cd: float = _spec("number", default=0.0001)  # if they do not flap
    stabiliser_flap_factor: float = _spec("number", default=0.5)  # CD = factor · Sp/S

    def __post_init__(self) -> None:
        self._non_negative(
            "airfoil",
            "roughness",
            "inlet_factor",
            "stabiliser_area",
            "stabiliser_steady_cd",
            "stabiliser_flap_factor",
        )
        self._at_most(1.0, "airfoil", "roughness", "stabiliser_steady_cd")
        self._at_most(5.0, "inlet_factor", "stabiliser_flap_factor")
        self._at_most(MAX_AREA, "stabiliser_area", unit=" m²")

    def stabiliser_cd(self, area: float) -> float:
        """Pennant and stabiliser drag coefficient referred to canopy area `area` (m²), §3.4."""
        if self.stabiliser_area == 0.0:
            return 0.0
        if self.stabiliser_flapping:
            return self.stabiliser_flap_factor * self.stabiliser_area / area
        return self.stabiliser_steady_cd


@dataclass(frozen=True)
class SectionSpec(_Validated):
    """A named airfoil section whose a0, α_ZL and C_m0 the panel solver computes (§3.2).

    airfoil: a shipped name ('clarky', 'ls417', 'naca4412') or a `.dat` file path (relative
    paths are taken from the system file's folder); thickness: maximum thickness, chords
    (ordinates scaled); inlet: open-nose inlet height h/c (omit for a closed section);
    cut_angle: the inlet cut's angle to the chord normal (positive: lower lip aft); panels.
    """

    SECTION = "canopy.section"
    airfoil: str = _spec("str")
    thickness: float | None = _spec("number", default=None)
    inlet: float | None = _spec("number", default=None)
    cut_angle: float = _spec("number", "cut_angle_deg", default=0.0, deg=True)
    panels: int = _spec("int", default=200)

    def __post_init__(self) -> None:
        self._require("airfoil", bool(self.airfoil.strip()), "must name a section or a .dat file")
        if self.thickness is not None:
            self._require(
                "thickness",
                0.02 <= self.thickness <= 0.6,
                "must be a fraction of chord from 0.02 to 0.6 (the panel solver's envelope)",
            )
        if self.inlet is not None:
            self._require("inlet", 0 < self.inlet < 0.5, "must be a fraction of chord in (0, 0.5)")
        self._require(
            "cut_angle",
            abs(self.cut_angle) <= math.radians(60.0) + 1e-12,
            "must be between -60 and 60 degrees",
        )
        self._require("panels", 20 <= self.panels <= 2000, "must be a whole number from 20 to 2000")


@dataclass(frozen=True)
class Canopy(_Validated):
    """The inflated wing: constructed area S = b·c, aspect ratio, section data.

    The section's a0 and α_ZL are either given as numbers (defaults 6.89/rad and −7°, §3.2)
    or computed from `section`; not both.
    """

    SECTION = "canopy"
    area: float = _spec("number")  # m², constructed S = b·c
    aspect_ratio: float = _spec("number")  # A = b²/S
    inlet_height: float | None = _spec("number", default=None)  # h/c (default: section's)
    lift_slope_2d: float | None = _spec("number", default=None)  # a0, 1/rad (§3.2)
    alpha_zero_lift: float | None = _spec(
        "number", "alpha_zero_lift_deg", default=None, deg=True
    )  # rad
    mass: float = _spec("number", default=0.0)  # kg
    profile_drag: ProfileDrag = _spec("table", default=ProfileDrag(), cls=ProfileDrag)
    cm0: float | None = _spec("number", default=None)  # C_m about c/4 at zero lift
    aerodynamic_centre: float = _spec("number", default=0.25)  # x_ac/c of the circulation lift
    stall_cl: float = _spec("number", default=0.85)  # C_L of the flat wing at the stall (§3.3)
    section: SectionSpec | None = _spec("table", default=None, cls=SectionSpec)
    table: str | None = _spec("str", default=None)  # measured canopy data, CSV (aero/table.py)

    def __post_init__(self) -> None:
        if self.section is not None:
            for attr in ("lift_slope_2d", "alpha_zero_lift", "cm0"):
                self._require(
                    attr,
                    getattr(self, attr) is None,
                    "give either these numbers or canopy.section, not both",
                )
            if self.inlet_height is None and self.section.inlet is not None:
                object.__setattr__(self, "inlet_height", self.section.inlet)
        else:
            if self.lift_slope_2d is None:
                object.__setattr__(self, "lift_slope_2d", 6.89)
            if self.alpha_zero_lift is None:
                object.__setattr__(self, "alpha_zero_lift", math.radians(-7.0))
        if self.inlet_height is None:
            raise InputError(
                self._path("inlet_height"), None, "required (or give canopy.section with an inlet)"
            )
        self._positive("area", "aspect_ratio", "lift_slope_2d")
        self._at_most(MAX_AREA, "area", unit=" m²")
        self._require(
            "area", self.area >= MIN_AREA, f"must be at least {MIN_AREA:g} m² (the envelope)"
        )
        self._require(
            "aspect_ratio",
            ASPECT_RATIOS[0] <= self.aspect_ratio <= ASPECT_RATIOS[1],
            f"must be between {ASPECT_RATIOS[0]:g} and {ASPECT_RATIOS[1]:g} (the lifting-line "
            "and low-aspect-ratio methods of §3.3)",
        )
        self._at_most(4 * math.pi, "lift_slope_2d", unit=" /rad")
        self._at_most(MAX_MASS, "mass", unit=" kg")
        self._at_most(3.0, "stall_cl")
        self._require(
            "inlet_height", 0.0 <= self.inlet_height < 1.0, "must be a fraction of chord in [0, 1)"
        )
        if self.alpha_zero_lift is not None:
            self._require(
                "alpha_zero_lift",
                abs(self.alpha_zero_lift) < math.radians(30.0),
                "must be between -30 and 30 degrees",
            )
        self._non_negative("mass")
        self._positive("stall_cl")
        self._require(
            "aerodynamic_centre",
            0.0 <= self.aerodynamic_centre <= 1.0,
            "must be a fraction of chord in [0, 1]",
        )
        if self.cm0 is not None:
            self._require("cm0", abs(self.cm0) < 1.0, "must be between -1 and 1")

    def warnings(self) -> list[str]:
        """Values inside the envelope but outside what the reference's methods were
        checked against."""
        return [
            *self._unusual("aspect_ratio", 1.5, 4.5, "§3's wing data and checks span A 2–4"),
            *self._unusual("lift_slope_2d", 5.0, 8.0, "thin-airfoil sections give about 2π /rad"),
            *self._unusual("area", 5.0, 2000.0, "the reference's canopies are 36–1000 m²"),
        ]

    @property
    def span(self) -> float:
        """Constructed span b = √(A·S), m."""
        return math.sqrt(self.aspect_ratio * self.area)

    @property
    def chord(self) -> float:
        """Chord c = S/b, m."""
        return self.area / self.span

    @property
    def nominal_diameter(self) -> float:
        """D0 = √(4S/π), the diameter of a circle of the canopy's area, m (§7.3, §9)."""
        return math.sqrt(4.0 * self.area / math.pi)


@dataclass(frozen=True)
class LineSet(_Validated):
    """Suspension lines: how many, how thick, how long (§4.3)."""

    SECTION = "lines"
    diameter: float = _spec("number")  # m
    count: int | None = _spec("int", default=None)
    per_area: float | None = _spec("number", default=None)  # lines per m² of canopy
    length_ratio: float | None = _spec("number", default=None)  # R/b
    length: float | None = _spec("number", default=None)  # R, m
    cascade_factor: float = _spec("number", default=1.0)  # multiplies line drag
    drag_coefficient: float = _spec("number", default=1.0)  # of a line in cross-flow

    def __post_init__(self) -> None:
        self._one_of("count", "per_area")
        self._one_of("length_ratio", "length")
        self._non_negative("count", "diameter")
        self._positive("per_area", "length", "cascade_factor", "drag_coefficient")
        self._at_most(100_000, "count")
        self._at_most(100.0, "per_area", unit=" per m²")
        self._at_most(0.1, "diameter", unit=" m")
        if self.count != 0:
            # Without lines the length sets only the arc anhedral, and R → ∞ is the flat
            # wing of §3 (a limit the tests use); with lines it also sets their drag.
            self._at_most(1000.0, "length", unit=" m")
            self._at_most(20.0, "length_ratio")
        self._at_most(5.0, "cascade_factor", "drag_coefficient")
        if self.length_ratio is not None:
            # The arc-anhedral construction (§4.2) needs the lines to subtend < 180°.
            self._require(
                "length_ratio",
                self.length_ratio > 1.0 / (2.0 * math.pi),
                f"must be > 1/(2π) = {1 / (2 * math.pi):.3f} (arc of the canopy under 180°)",
            )


@dataclass(frozen=True)
class Payload(_Validated):
    """The suspended store: mass, drag and lift referred to canopy area."""

    SECTION = "payload"
    mass: float = _spec("number")  # kg
    drag_coefficient: float | None = _spec("number", default=None)  # CDs, on canopy area
    drag_area: float | None = _spec("number", default=None)  # (CD·S)s, m²
    lift_coefficient: float = _spec("number", default=0.0)  # CLs, on canopy area

    def __post_init__(self) -> None:
        self._one_of("drag_coefficient", "drag_area", required=False)
        self._non_negative("mass", "drag_coefficient", "drag_area")
        self._at_most(MAX_MASS, "mass", unit=" kg")
        self._at_most(10.0, "drag_coefficient")
        self._at_most(MAX_AREA, "drag_area", unit=" m²")
        self._require(
            "lift_coefficient", abs(self.lift_coefficient) <= 1.0, "must be between -1 and 1"
        )

    def warnings(self) -> list[str]:
        """Values inside the envelope but unusual."""
        return self._unusual("mass", 0.0, 25_000.0, "§1's systems carry 225–19,000 kg")


@dataclass(frozen=True)
class Brakes(_Validated):
    """Trailing-edge deflection ("brakes") as an equivalent plain flap (§6.2, docs/brakes.md).

    chord_fraction: cf/c of the equivalent flap — small, since a pulled fabric trailing edge
    turns the flow like a tab, not a rigid flap; saturation: δ_s, effective deflection
    δ_s·tanh(δ/δ_s), rad; full_drag: pressure drag of the deflected fabric at full brakes,
    growing as tanh(δ/δ_s); stall_shift: the part of the flap's incidence increment that
    lowers the stall angle (0: unchanged by the brakes); max: full brakes, rad.
    """

    SECTION = "brakes"
    chord_fraction: float = _spec("number", default=0.005)
    saturation: float = _spec("number", "saturation_deg", default=math.radians(90.0), deg=True)
    full_drag: float = _spec("number", default=0.09)
    stall_shift: float = _spec("number", default=0.0)
    max: float = _spec("number", "max_deg", default=math.radians(90.0), deg=True)

    def __post_init__(self) -> None:
        self._require(
            "chord_fraction",
            0.0 < self.chord_fraction < 0.6,
            "must be a fraction of chord in (0, 0.6)",
        )
        self._require(
            "saturation",
            0.0 < self.saturation <= math.radians(360.0),
            "must be between 0 and 360 degrees",
        )
        self._non_negative("full_drag", "stall_shift")
        self._at_most(2.0, "full_drag", "stall_shift")
        self._require(
            "max", 0.0 < self.max <= math.radians(120.0), "must be between 0 and 120 degrees"
        )


@dataclass(frozen=True)
class Rigging(_Validated):
    """Rigging angle μ between the line bank and the normal to the chord (§6.1, Fig 23)."""

    SECTION = "rigging"
    angle: float = _spec("number", "angle_deg", default=0.0, deg=True)  # rad

    def __post_init__(self) -> None:
        self._require(
            "angle",
            abs(self.angle) <= math.radians(MAX_RIGGING_DEG) + 1e-12,
            f"must be between -{MAX_RIGGING_DEG:g} and {MAX_RIGGING_DEG:g} degrees",
        )


@dataclass(frozen=True)
class Joint(_Validated):
    """The 9-DOF's riser confluence joint between canopy and payload (docs/dynamics.md).

    payload_size: side of the cube whose inertia the payload takes, m (default: a cube of
    PAYLOAD_DENSITY); riser_length: confluence point J to the top of the payload, m;
    riser_spread: the risers' spacing at the payload, m (default: its size); stiffnesses
    (N·m/rad) and dampings (N·m·s/rad) about the relative roll, pitch and yaw; each left out
    takes its default (`ramair.dynamics.model.JointProperties.of`).
    """

    SECTION = "joint"
    payload_size: float | None = _spec("number", default=None)
    riser_length: float = _spec("number", default=0.5)
    riser_spread: float | None = _spec("number", default=None)
    roll_stiffness: float | None = _spec("number", default=None)
    pitch_stiffness: float | None = _spec("number", default=None)
    yaw_stiffness: float | None = _spec("number", default=None)
    roll_damping: float | None = _spec("number", default=None)
    pitch_damping: float | None = _spec("number", default=None)
    yaw_damping: float | None = _spec("number", default=None)

    STIFFNESSES = ("roll_stiffness", "pitch_stiffness", "yaw_stiffness")
    DAMPINGS = ("roll_damping", "pitch_damping", "yaw_damping")

    def __post_init__(self) -> None:
        self._positive("payload_size", "riser_length", "riser_spread")
        self._at_most(20.0, "payload_size", "riser_length", "riser_spread", unit=" m")
        self._non_negative(*self.STIFFNESSES, *self.DAMPINGS)
        self._at_most(1e9, *self.STIFFNESSES, unit=" N·m/rad")
        self._at_most(1e9, *self.DAMPINGS, unit=" N·m·s/rad")


@dataclass(frozen=True)
class System(_Validated):
    """A complete ram-air parachute system."""

    canopy: Canopy = _spec("table", cls=Canopy)
    lines: LineSet = _spec("table", cls=LineSet)
    payload: Payload = _spec("table", cls=Payload)
    rigging: Rigging = _spec("table", default=Rigging(), cls=Rigging)
    brakes: Brakes = _spec("table", default=Brakes(), cls=Brakes)
    joint: Joint = _spec("table", default=Joint(), cls=Joint)
    name: str = _spec("str", default="")

    def __post_init__(self) -> None:
        if self.lines.length is not None:
            ratio = self.lines.length / self.canopy.span
            if ratio <= 1.0 / (2.0 * math.pi):
                raise InputError(
                    "lines.length",
                    self.lines.length,
                    f"must be > span/(2π) = {self.canopy.span / (2 * math.pi):.2f} m "
                    "(arc of the canopy under 180°)",
                )

    @property
    def payload_size(self) -> float:
        """Side of the payload's cube (its inertia's), m: joint.payload_size, or a cube of
        PAYLOAD_DENSITY."""
        if self.joint.payload_size is not None:
            return self.joint.payload_size
        return (self.payload.mass / PAYLOAD_DENSITY) ** (1.0 / 3.0)

    @property
    def confluence_height(self) -> float:
        """Distance of the riser confluence point above the payload's centre, m: half the
        payload's size and the riser length."""
        return 0.5 * self.payload_size + self.joint.riser_length

    def warnings(self) -> list[str]:
        """Values inside the validated envelope but outside what the methods were checked
        for; the command line prints them on stderr."""
        out = [*self.canopy.warnings(), *self.payload.warnings()]
        if self.mass > 0 and not 0.5 <= self.wing_loading <= 50.0:
            out.append(
                f"wing loading {self.wing_loading:.3g} kg/m² is outside 0.5–50 kg/m² "
                "(§5's chart spans 2–24)"
            )
        return out

    # --- derived geometry -------------------------------------------------------------
    @property
    def line_count(self) -> int:
        """Number of suspension lines n; from lines per area when given that way."""
        if self.lines.count is not None:
            return self.lines.count
        return round(self.lines.per_area * self.canopy.area)

    @property
    def line_length(self) -> float:
        """Mean line length R (canopy quarter chord to payload), m."""
        if self.lines.length is not None:
            return self.lines.length
        return self.lines.length_ratio * self.canopy.span

    @property
    def length_ratio(self) -> float:
        """R/b."""
        return self.line_length / self.canopy.span

    @property
    def anhedral(self) -> float:
        """Arc-anhedral angle β = b/(4R), rad (§4.2)."""
        return self.canopy.span / (4.0 * self.line_length)

    @property
    def mass(self) -> float:
        """Suspended mass plus canopy mass, kg."""
        return self.payload.mass + self.canopy.mass

    @property
    def weight(self) -> float:
        """System weight W = (ms + mc)·g, N (eq 11)."""
        return self.mass * G0

    @property
    def wing_loading(self) -> float:
        """Mass per canopy area, kg/m² (as §5 and §7.3 quote it)."""
        return self.mass / self.canopy.area

    def mass_ratio(self, density: float = SEA_LEVEL_DENSITY) -> float:
        """Mass ratio ms/(ρ·S^1.5) for air density `density` (kg/m³), §7.3."""
        return self.payload.mass / (density * self.canopy.area**1.5)

    @property
    def payload_drag_coefficient(self) -> float:
        """CDs = (CD·S)s / S, referred to canopy area (§4.3)."""
        if self.payload.drag_area is not None:
            return self.payload.drag_area / self.canopy.area
        return self.payload.drag_coefficient or 0.0

    def derived(self) -> dict[str, float]:
        """The derived quantities, SI with degrees named, for tables and JSON."""
        return {
            "span": self.canopy.span,
            "chord": self.canopy.chord,
            "nominal_diameter": self.canopy.nominal_diameter,
            "line_count": self.line_count,
            "line_length": self.line_length,
            "length_ratio": self.length_ratio,
            "anhedral_deg": math.degrees(self.anhedral),
            "mass": self.mass,
            "wing_loading": self.wing_loading,
            "mass_ratio_sea_level": self.mass_ratio(),
        }

    # --- files --------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> System:
        """Build and validate a system from a TOML-shaped mapping."""
        return _from_table(cls, data, "")

    def to_dict(self) -> dict[str, Any]:
        """The TOML-shaped mapping this system was (or could have been) read from."""
        return _to_table(self)

    def dump_toml(self, path: str | Path) -> None:
        """Write the system as a TOML file."""
        write_atomic(path, tomli_w.dumps(self.to_dict()), field="path")

    def with_changes(self, **sections: dict[str, Any]) -> System:
        """A copy with some fields of some sections replaced, validated again.

        ``system.with_changes(canopy={"area": 36.0}, lines={"per_area": 0.9})``
        """
        parts = {}
        for section, changes in sections.items():
            parts[section] = replace(getattr(self, section), **changes)
        return replace(self, **parts)


def load_system(path: str | Path) -> System:
    """Read and validate a system file (TOML)."""
    path = Path(path)
    data = load_toml(path)
    system = System.from_dict(data)
    if system.canopy.table is not None:
        # a table named in a system file is found beside the system file
        located = (path.parent / system.canopy.table).resolve()
        system = system.with_changes(canopy={"table": str(located)})
    section = system.canopy.section
    if section is not None and section.airfoil.lower().endswith(".dat"):
        # A section file named in a system file is found beside the system file.
        located = (path.parent / section.airfoil).resolve()
        system = system.with_changes(canopy={"section": replace(section, airfoil=str(located))})
    return system


# --- generic TOML <-> dataclass conversion ---------------------------------------------------
def _convert(kind: str, path: str, value: Any, f: Any) -> Any:
    if kind == "table":
        if not isinstance(value, dict):
            raise InputError(path, value, "must be a table ([section])")
        return _from_table(f.metadata["cls"], value, path)
    if kind == "bool":
        if not isinstance(value, bool):
            raise InputError(path, value, "must be true or false")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise InputError(path, value, "must be a string")
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(path, value, "must be a number")
    if not math.isfinite(value):
        raise InputError(path, value, "must be a finite number")
    if kind == "int":
        if value != int(value):
            raise InputError(path, value, "must be a whole number")
        return int(value)
    value = float(value)
    return math.radians(value) if f.metadata.get("deg") else value


def _from_table(cls: type, table: dict[str, Any], section: str) -> Any:
    specs = {_key(f): f for f in fields(cls)}
    for key in table:
        if key not in specs:
            path = f"{section}.{key}" if section else key
            raise InputError(path, table[key], f"unknown key; allowed: {', '.join(specs)}")
    kwargs = {}
    for key, f in specs.items():
        path = f"{section}.{key}" if section else key
        if key in table:
            kwargs[f.name] = _convert(f.metadata["kind"], path, table[key], f)
        elif f.default is MISSING:
            raise InputError(path, None, "required field is missing")
    return cls(**kwargs)


def _to_table(obj: Any) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for f in fields(obj):
        value = getattr(obj, f.name)
        if value is None:
            continue
        if f.metadata["kind"] == "table":
            out[_key(f)] = _to_table(value)
        else:
            out[_key(f)] = _file_value(f, value)
    # TOML needs plain keys before tables.
    return dict(sorted(out.items(), key=lambda kv: isinstance(kv[1], dict)))
