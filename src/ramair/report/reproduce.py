"""`ramair reproduce`: the reference's figures and quantitative statements, from ramair's
models — PNG figures, a table of claims (CSV and JSON) and one HTML page linking them."""

from __future__ import annotations

import csv
import io
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

from ramair.errors import InputError
from ramair.files import write_atomic
from ramair.report import html as H
from ramair.report.claims import (
    KINDS,
    TOLERANCES,
    judge_all,
    last_digit,
    tally,
)
from ramair.report.figures import DIAGRAMS, FIGURES, Models

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@dataclass(frozen=True)
class Reproduction:
    """What `reproduce` wrote: the page, the figures (number → file) and the claims."""

    index: Path
    figures: dict[int, Path]
    claims: list[dict]
    seconds: float

    inconsistencies: list[dict] = ()

    @property
    def within(self) -> int:
        return sum(c["within"] for c in self.claims)

    @property
    def predictions(self) -> tuple[int, int]:
        """(within their band, of) the predictions: the headline."""
        return tally(self.claims)["predicted"]

    def to_dict(self) -> dict:
        within, of = self.predictions
        return {
            "index": str(self.index),
            "figures": {str(k): str(v) for k, v in self.figures.items()},
            "claims": self.claims,
            "claims_within": self.within,
            "claims_total": len(self.claims),
            "predictions_within": within,
            "predictions_total": of,
            "by_kind": {k: {"within": w, "total": n} for k, (w, n) in tally(self.claims).items()},
            "inconsistencies": list(self.inconsistencies),
            "seconds": self.seconds,
        }


#: The dynamics model the claims are judged in, and the one flown beside it for §7.
MODEL, BESIDE = "6dof", "9dof"


def to_stated(x: float, stated: str, half: float | None = None) -> str:
    """`x` to one digit finer than the reference is stated ("3.8" → 3.84), or finer still
    where the band is narrower (`half`, its half width, to two digits), so that the band,
    ramair's value and the difference read in one format and a value on a band's edge
    shows which side it is on; thousands with their separator."""
    digit = last_digit(stated)
    decimals = 0 if digit >= 1000 else max(0, -math.floor(math.log10(digit) + 1e-9)) + 1
    if half is not None and 0.0 < half < math.inf:
        decimals = max(decimals, -math.floor(math.log10(half) + 1e-9) + 1)
    return f"{x:,.{decimals}f}"


def half(c: dict) -> float:
    """A claim's band's half width (inf for a one-sided band)."""
    lo, hi = c["band"]
    return math.inf if hi is None else 0.5 * (hi - lo)


def _band(c: dict) -> str:
    lo, hi = c["band"]
    if hi is None:
        return f"≥\u00a0{to_stated(lo, c['stated'])}"
    width = half(c)
    return f"{to_stated(lo, c['stated'], width)}\u00a0–\u00a0{to_stated(hi, c['stated'], width)}"


def _value(c: dict, key: str = "ramair") -> str:
    """ramair's value, marked where the model says it is out of its range."""
    mark = f" ({c['mark']})" if c.get("mark") and key == "ramair" else ""
    return to_stated(c[key], c["stated"], half(c)) + mark


def _claims_html(claims: list[dict]) -> str:
    rows, classes = [], []
    for c in claims:
        other = c.get(f"ramair_{BESIDE}")
        if other is None:
            beside = ""
        else:
            beside = f"{_value(c, f'ramair_{BESIDE}')} ({'yes' if c[f'within_{BESIDE}'] else 'no'})"
        why = c["reason"]
        if c["parameter"]:
            why = f"{c['parameter']}: {why}"
        rows.append(
            (
                c["section"],
                c["quantity"],
                c["kind"],
                to_stated(c["reference"], c["stated"]) if c["reference"] >= 1000 else c["stated"],
                _band(c),
                _value(c),
                to_stated(c["difference"], c["stated"], half(c)),
                c["unit"],
                "yes" if c["within"] else "no",
                beside,
                why,
            )
        )
        classes.append(
            ("hit" if c["within"] else "miss") + ("" if c["kind"] == "predicted" else " given")
        )
    headers = (
        "§",
        "quantity",
        "kind",
        "reference",
        "band",
        "ramair (6-DOF)",
        "difference",
        "unit",
        "within",
        "9-DOF (within)",
        "why (kind, band)",
    )
    return H.table(headers, rows, text_columns=(0, 1, 2, 7, 8, 9, 10), row_classes=classes)


def inconsistencies(m: Models) -> list[dict]:
    """Places where the reference may disagree with itself, each with ramair's evidence and
    its verdict on them."""
    from ramair.report.claims.compute import glide_of, lanchester_period, modes_of, trim_of

    std, heavy = trim_of(m, "standard-300m2"), trim_of(m, "standard-300m2-1808kg")
    small_v, std_v = glide_of(m, "small-36m2").V, glide_of(m, "standard-300m2").V
    phugoid = {
        name: modes_of(m, name, 90.0).named("phugoid").period_s
        for name in ("small-36m2", "standard-300m2")
    }
    deg = math.degrees
    return [
        {
            "where": "§6.1 and §7.3",
            "what": "the standard system's trim α is 2.8° in §6.1 and 2.9° in §7.3, for the "
            "same system at the same brakes",
            "evidence": f"one system has one trim: ramair's is α {deg(std.alpha):.2f}°",
            "verdict": "inconsistent",
        },
        {
            "where": "§7.3",
            "what": "the 1808 kg system is quoted at α 2.7°, θ −10.8° against the 5229 kg "
            "system's 2.9°, −10.3°, although static trim (eqs (15)–(16), in coefficients) "
            "does not depend on the mass",
            "evidence": f"ramair's trims of the two: α {deg(heavy.alpha):.3f}° and "
            f"{deg(std.alpha):.3f}°, θ {deg(heavy.theta):.3f}° and {deg(std.theta):.3f}°",
            "verdict": "inconsistent",
        },
        {
            "where": "§8.2",
            "what": 'dC_D/dδ ≈ 0.11 per radian is read "from Figure 26", but Figure 26 is '
            "the pitching moment coefficient; the drag is Figure 25",
            "evidence": "the reference's own captions (Figs 24–26: C_L, C_D, C_m of the A = 2.5 "
            "wing without lines)",
            "verdict": "inconsistent",
        },
        {
            "where": "§7.2–7.3",
            "what": "the phugoid periods after the flare, at full brakes, 6.5 s and 10.8 s, "
            "look like Lanchester's T = π√2·V/g at the unbraked glide speeds",
            "evidence": f"Lanchester at the unbraked V {small_v:.1f} and {std_v:.1f} m/s gives "
            f"{lanchester_period(small_v):.2f} and {lanchester_period(std_v):.2f} s; but "
            f"ramair's own modes at full brakes give {phugoid['small-36m2']:.2f} and "
            f"{phugoid['standard-300m2']:.2f} s, as the text says: Lanchester's point mass is "
            "not the test of a pendulum system",
            "verdict": "not shown: the full model agrees with the text",
        },
    ]


def _tolerances_html() -> str:
    rows = [(name, f"{100 * t.size:g} %" if t.relative else f"{t.size:g}°", t.reason)
            for name, t in TOLERANCES.items()]  # fmt: skip
    return H.table(("quantity type", "model tolerance", "why"), rows, text_columns=(0, 1, 2))


def reproduce(out: str | Path, examples: str | Path = EXAMPLES) -> Reproduction:
    """Draw every computed figure of the reference into `out` and judge every claim."""
    t0 = time.perf_counter()
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError("--out", str(out), "must be a folder")
    examples = Path(examples)
    if not (examples / "standard-300m2.toml").exists():
        raise InputError("examples", str(examples), "must be ramair's examples folder")
    out.mkdir(parents=True, exist_ok=True)
    models = Models(examples, MODEL)
    files: dict[int, Path] = {}
    for number, caption, draw in FIGURES:
        fig = draw(models)
        # the figure's one title: the page shows the PNG without a caption of its own
        fig.suptitle(f"Fig {number}: {caption}", fontsize=10)
        path = out / f"fig-{number:02d}.png"
        write_atomic(path, H.png_bytes(fig))
        files[number] = path
    claims = judge_all(models, beside=Models(examples, BESIDE))
    buf = io.StringIO()
    writer = csv.writer(buf)
    writer.writerow(
        [
            "section",
            "quantity",
            "kind",
            "reason",
            "parameter",
            "reference",
            "low",
            "high",
            "unit",
            "ramair",
            "mark",
            "difference",
            "within",
            f"ramair_{BESIDE}",
            f"within_{BESIDE}",
        ]
    )
    for c in claims:
        writer.writerow(
            [
                c["section"],
                c["quantity"],
                c["kind"],
                c["reason"],
                c["parameter"],
                c["reference"],
                *c["band"],
                c["unit"],
                c["ramair"],
                c["mark"],
                c["difference"],
                c["within"],
                "" if c[f"ramair_{BESIDE}"] is None else c[f"ramair_{BESIDE}"],
                "" if c[f"within_{BESIDE}"] is None else c[f"within_{BESIDE}"],
            ]
        )
    write_atomic(out / "claims.csv", buf.getvalue())
    write_atomic(out / "claims.json", json.dumps(claims, indent=2))
    kinds = tally(claims)
    within, of = kinds["predicted"]
    flown = [c for c in claims if c[f"within_{BESIDE}"] is not None and c["kind"] == "predicted"]
    flown_6 = sum(c["within"] for c in flown)
    flown_9 = sum(c[f"within_{BESIDE}"] for c in flown)
    found = inconsistencies(models)
    gallery = "".join(
        f'<figure><img src="{H.esc(files[n].name)}" alt="Fig {n}: {H.esc(caption)}"></figure>'
        for n, caption, _ in FIGURES
    )
    not_drawn = H.table(
        ("Fig", "what it is"), [(n, what) for n, what in sorted(DIAGRAMS.items())], (1,)
    )
    others = "; ".join(
        f"{kinds[k][1]} {k} ({kinds[k][0]} within)" for k in KINDS if k != "predicted"
    )
    seconds = time.perf_counter() - t0
    parts = [
        '<p class="note">J. S. Lingard, <em>Ram-Air Parachute Design</em> (1995), redrawn '
        "from ramair's models. Only the reference's values in the table are typed in; every "
        "curve and every ramair value is computed by this run "
        f"({seconds:.0f} s). Rows in red fall outside their band: they are reported, not "
        'tuned. Data: <a href="claims.csv">claims.csv</a>, '
        '<a href="claims.json">claims.json</a>.</p>',
        f"<h2>Quantitative statements of §3–9</h2><p><strong>{within} of {of} predictions "
        f"within their band.</strong> The other {len(claims) - of} claims are not tests of "
        f"the model and are counted apart: {others}. An input is given to the model; a "
        "fitted value is one a model parameter was chosen to meet (the row names it); a "
        "derived value is plain arithmetic on inputs, held to 1 %. A prediction's band is "
        "half its last stated digit plus the model tolerance of its quantity type (below); "
        "a band of its own, for a statement that is not a number, says why. A value "
        "computed past the stall is marked so.</p>"
        f"<p>The {len(flown)} predictions flown in the dynamics (§7 and the flown turn of "
        "§8.2) are "
        f"judged in the rigid 6-DOF and, beside it, in the two-body 9-DOF (canopy and "
        f"payload joined at the riser confluence, the system files' [joint] defaults): "
        f"{flown_6} within with the 6-DOF, {flown_9} with the 9-DOF.</p>",
        _claims_html(claims),
        "<h2>Model tolerances</h2>",
        _tolerances_html(),
        "<h2>Where the reference disagrees with itself</h2>",
        H.table(
            ("§", "what", "ramair's evidence", "verdict"),
            [(f["where"], f["what"], f["evidence"], f["verdict"]) for f in found],
            text_columns=(0, 1, 2, 3),
        ),
        f"<h2>Figures</h2><p>{len(files)} figures computed.</p>",
        f'<div class="gallery">{gallery}</div>',
        "<h2>Figures not computed</h2>",
        not_drawn,
    ]
    index = out / "index.html"
    write_atomic(index, H.page("The reference, reproduced by ramair", parts))
    return Reproduction(index, files, claims, time.perf_counter() - t0, found)
