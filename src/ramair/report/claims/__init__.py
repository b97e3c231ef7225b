"""Every quantitative statement of §3–9 that ramair's models address, beside ramair's value.

The claims are data (`data/s3.toml` … `s9.toml`): the reference's value as stated, its unit
and quantity type, its kind, and the name of the quantity that computes ramair's value
(`compute.QUANTITIES`). Only the reference's values are typed in; every ramair value is
computed when the table is built.

Each claim has a kind:

- **input**: the value is given to the model (it must come back as given);
- **fitted**: a model parameter was chosen to meet it (`parameter` names it);
- **derived**: plain arithmetic on inputs (eqs (19)–(20), the mass ratio);
- **predicted**: what the model says on its own.

Only the predictions are a test of the model; the headline counts them alone.

**Bands from the statement.** A value stated as "3.8 s" is held to half its last stated
digit (±0.05 s) plus one model tolerance for its quantity type (`TOLERANCES`, each with its
reason); an input to half its last digit; a derived value to 1 % (or the digit, if
coarser). A statement that is not a number ("> 20 m/s", "almost zero") gives its own band
and its reason. A prediction's band wider than ±15 % of its value, or over ±1° on an angle
under 5°, must carry a written reason (`check`; an angle under 5° is judged by the
absolute rule alone).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from decimal import Decimal
from pathlib import Path

from ramair.report.claims.compute import QUANTITIES, Value

DATA = Path(__file__).with_name("data")
KINDS = ("input", "fitted", "derived", "predicted")


@dataclass(frozen=True)
class Tolerance:
    """One quantity type's model tolerance: `size` absolute (in the unit) or relative."""

    size: float
    relative: bool
    reason: str

    def of(self, reference: float) -> float:
        return self.size * abs(reference) if self.relative else self.size


#: The model tolerance of each quantity type, and why it is that.
TOLERANCES: dict[str, Tolerance] = {
    "angle": Tolerance(
        0.5,
        False,
        "0.5°: the rigging angles that set the trims and the pendulum's swing are stated to "
        "0.5° (μ 3.5°, 5°)",
    ),
    "speed": Tolerance(
        0.05,
        True,
        "5 %: V goes as 1/√C_R, and the flown speeds carry the apparent masses and damping "
        "of figures that are lost (Figs 24–26, §7.1)",
    ),
    "time": Tolerance(
        0.10,
        True,
        "10 %: a response's times and periods hang on its damping, from the same lost data",
    ),
    "rate": Tolerance(0.10, True, "10 %: a turn's rate is a time's inverse"),
    "ratio": Tolerance(
        0.05,
        True,
        "5 %: L/D and the response ratios are quotients of two model values, C_D built from "
        "parts stated to 0.001 of 0.15–0.18",
    ),
    "coefficient": Tolerance(
        0.05, True, "5 %: the lift slope (eq (3)) and the drag parts are stated to 2–3 digits"
    ),
    "length": Tolerance(
        0.10, True, "10 %: a height lost or a radius is a speed integrated over a time"
    ),
    "force": Tolerance(
        0.10,
        True,
        "10 %: the drop test's speed, altitude and disreef times are not given; the example "
        "states the ones it assumes (§9)",
    ),
}
#: A prediction's half-band beyond these needs a written reason.
WIDE_RELATIVE, WIDE_SMALL_ANGLE = 0.15, 1.0


def last_digit(stated: str) -> float:
    """The place of the last stated digit: "3.8" → 0.1, "0.50" → 0.01, "108" → 1, "10" → 1;
    the trailing zeros of thousands are not stated digits ("47000" → 1000)."""
    d = Decimal(stated)
    exponent = d.as_tuple().exponent
    if exponent >= 0 and abs(d) >= 1000:
        digits = str(abs(int(d)))
        exponent = len(digits) - len(digits.rstrip("0"))
    return float(Decimal(1).scaleb(exponent))


@dataclass(frozen=True)
class Claim:
    """One statement: where, what, the reference's value as stated, its kind and band."""

    section: str
    quantity: str
    stated: str
    unit: str
    type: str
    kind: str
    compute: str
    args: dict = field(default_factory=dict)
    reason: str = ""
    parameter: str = ""
    given_band: tuple[float, float] | None = None

    @property
    def reference(self) -> float:
        return float(self.stated)

    @property
    def half_band(self) -> float:
        """How far from the reference a value may fall (the band's half width)."""
        digit = 0.5 * last_digit(self.stated)
        if self.kind == "input":
            return digit
        if self.kind == "derived":
            return max(digit, 0.01 * abs(self.reference))
        return digit + TOLERANCES[self.type].of(self.reference)

    @property
    def band(self) -> tuple[float, float]:
        if self.given_band is not None:
            return self.given_band
        d = self.half_band
        return (self.reference - d, self.reference + d)

    @property
    def why(self) -> str:
        """The row's reason: its own, or, for a prediction banded by the rule, the rule's
        parts (the stated digit's and the type's tolerance)."""
        if self.reason:
            return self.reason
        digit = 0.5 * last_digit(self.stated)
        tol = TOLERANCES[self.type]
        share = f"{100 * tol.size:g} %" if tol.relative else f"{tol.size:g}°"
        return f"predicted: ±{digit:g} (half the stated digit) + {share} ({self.type})"

    def value(self, m) -> Value:
        v = QUANTITIES[self.compute](m, **self.args)
        return v if isinstance(v, Value) else Value(float(v))

    def judge(self, m) -> dict:
        v = self.value(m)
        low, high = self.band
        return {
            "section": self.section,
            "quantity": self.quantity,
            "reference": self.reference,
            "stated": self.stated,
            # a one-sided statement ("> 4.0") has no upper end: None in the JSON
            "band": [low, None if math.isinf(high) else high],
            "unit": self.unit,
            "kind": self.kind,
            "reason": self.why,
            "parameter": self.parameter,
            "ramair": v.value,
            "mark": v.mark,
            "difference": v.value - self.reference,
            "within": bool(low <= v.value <= high),
        }


def _section_key(section: str) -> tuple[int, ...]:
    return tuple(int(p) for p in section.split("."))


def load(folder: Path = DATA) -> tuple[Claim, ...]:
    """Every claim of the data files, in the order of their sections (stable within one)."""
    claims = []
    for path in sorted(folder.glob("s*.toml")):
        with path.open("rb") as f:
            rows = tomllib.load(f)["claim"]
        for row in rows:
            row = dict(row)
            band = row.pop("band", None)
            claims.append(Claim(**row, given_band=None if band is None else tuple(band)))
    claims.sort(key=lambda c: _section_key(c.section))
    return tuple(claims)


def check(claim: Claim) -> list[str]:
    """What is wrong with a claim's row (nothing, for a good one)."""
    problems = []
    if claim.kind not in KINDS:
        problems.append(f"kind {claim.kind!r} is not one of {', '.join(KINDS)}")
    if claim.type not in TOLERANCES:
        problems.append(f"type {claim.type!r} is not one of {', '.join(TOLERANCES)}")
    if claim.compute not in QUANTITIES:
        problems.append(f"compute {claim.compute!r} is not a quantity")
    if claim.kind in ("input", "fitted", "derived") and not claim.reason:
        problems.append(f"a {claim.kind} claim needs its reason")
    if claim.kind == "fitted" and not claim.parameter:
        problems.append("a fitted claim names the parameter fitted")
    if claim.given_band is not None and not claim.reason:
        problems.append("a band of its own needs its reason")
    if not claim.reason and claim.type in TOLERANCES:  # a wide band owes its reason
        low, high = claim.band
        half = max(claim.reference - low, high - claim.reference)
        ref = abs(claim.reference)
        if claim.type == "angle" and ref < 5.0:  # near zero a share of it means nothing
            if half > WIDE_SMALL_ANGLE:
                problems.append(f"a band of ±{half:.3g}° on an angle under 5°")
        elif ref > 0 and half > WIDE_RELATIVE * ref:
            problems.append(f"a band of ±{half:.3g} is over 15 % of {claim.stated}")
    return problems


CLAIMS: tuple[Claim, ...] = load()


#: The quantities read off a flown run or the modes: they depend on the dynamics model.
FLOWN = frozenset(
    {
        "key_figure",
        "key_figure_difference",
        "response_ratio",
        "response_ratio_difference",
        "start_lift_to_drag",
        "after",
        "at_largest_theta",
        "w_rises_to",
        "w_at_smallest_u",
        "largest_theta_after_smallest_w",
        "time_to_largest_theta_ratio",
        "phugoid_period",
        "least_damped_pitch_period",
    }
)


def dynamic(claim: Claim) -> bool:
    """Whether a claim is flown in the dynamics (a run's or the modes' quantity): the claims
    `ramair reproduce` also judges with the other model."""
    return claim.compute in FLOWN


def judge_all(m, beside=None) -> list[dict]:
    """Every claim with ramair's value and whether it falls in its band; with `beside` (the
    same examples flown in the other dynamics model) the claims that depend on the model
    carry its value too, as `ramair_<model>` and `within_<model>` (None for the others: a
    §7 claim read off the §6 trim, or off the scenario's set-up, comes out the same to the
    last bit in both, and is not counted as flown)."""
    out = []
    for c in CLAIMS:
        row = c.judge(m)
        if beside is not None:
            other = c.judge(beside) if dynamic(c) else None
            if other is not None and other["ramair"] == row["ramair"]:
                other = None
            row[f"ramair_{beside.model}"] = None if other is None else other["ramair"]
            row[f"within_{beside.model}"] = None if other is None else other["within"]
        out.append(row)
    return out


def tally(claims: list[dict]) -> dict[str, tuple[int, int]]:
    """kind → (within, of)."""
    return {
        kind: (
            sum(c["within"] for c in claims if c["kind"] == kind),
            sum(c["kind"] == kind for c in claims),
        )
        for kind in KINDS
    }
