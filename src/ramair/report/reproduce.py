"""`ramair reproduce`: the reference's figures and quantitative statements, from ramair's
models — PNG figures, a table of claims (CSV and JSON) and one HTML page linking them."""

from __future__ import annotations

import csv
import io
import json
import time
from dataclasses import dataclass
from pathlib import Path

from ramair.errors import InputError
from ramair.files import write_atomic
from ramair.report import html as H
from ramair.report.claims import judge_all
from ramair.report.figures import DIAGRAMS, FIGURES, Models

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


@dataclass(frozen=True)
class Reproduction:
    """What `reproduce` wrote: the page, the figures (number → file) and the claims."""

    index: Path
    figures: dict[int, Path]
    claims: list[dict]
    seconds: float

    @property
    def within(self) -> int:
        return sum(c["within"] for c in self.claims)

    def to_dict(self) -> dict:
        return {
            "index": str(self.index),
            "figures": {str(k): str(v) for k, v in self.figures.items()},
            "claims": self.claims,
            "claims_within": self.within,
            "claims_total": len(self.claims),
            "seconds": self.seconds,
        }


def _fmt(x: float) -> str:
    if x == 0:
        return "0"
    return f"{x:,.0f}" if abs(x) >= 1000 else f"{x:.4g}"


#: The dynamics model the claims are judged in, and the one flown beside it for §7.
MODEL, BESIDE = "6dof", "9dof"


def _claims_html(claims: list[dict]) -> str:
    rows, classes = [], []
    for c in claims:
        lo, hi = c["band"]
        other = c.get(f"ramair_{BESIDE}")
        if other is None:
            beside = ""
        else:
            beside = f"{_fmt(other)} ({'yes' if c[f'within_{BESIDE}'] else 'no'})"
        rows.append(
            (
                c["section"],
                c["quantity"],
                _fmt(c["reference"]),
                f"{_fmt(lo)} – {_fmt(hi)}",
                _fmt(c["ramair"]),
                _fmt(c["difference"]),
                c["unit"],
                "yes" if c["within"] else "no",
                beside,
            )
        )
        classes.append("hit" if c["within"] else "miss")
    headers = (
        "§",
        "quantity",
        "reference",
        "band",
        "ramair (6-DOF)",
        "difference",
        "unit",
        "within",
        "9-DOF (within)",
    )
    return H.table(headers, rows, text_columns=(0, 1, 6, 7, 8), row_classes=classes)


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
            "reference",
            "low",
            "high",
            "unit",
            "ramair",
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
                c["reference"],
                *c["band"],
                c["unit"],
                c["ramair"],
                c["difference"],
                c["within"],
                "" if c[f"ramair_{BESIDE}"] is None else c[f"ramair_{BESIDE}"],
                "" if c[f"within_{BESIDE}"] is None else c[f"within_{BESIDE}"],
            ]
        )
    write_atomic(out / "claims.csv", buf.getvalue())
    write_atomic(out / "claims.json", json.dumps(claims, indent=2))
    within = sum(c["within"] for c in claims)
    flown = [c for c in claims if c[f"within_{BESIDE}"] is not None]
    flown_6 = sum(c["within"] for c in flown)
    flown_9 = sum(c[f"within_{BESIDE}"] for c in flown)
    gallery = "".join(H.figure(files[n].name, f"Fig {n}: {caption}") for n, caption, _ in FIGURES)
    not_drawn = H.table(
        ("Fig", "what it is"), [(n, what) for n, what in sorted(DIAGRAMS.items())], (1,)
    )
    seconds = time.perf_counter() - t0
    parts = [
        '<p class="note">J. S. Lingard, <em>Ram-Air Parachute Design</em> (1995), redrawn '
        "from ramair's models. Only the reference's values in the table are typed in; every "
        "curve and every ramair value is computed by this run "
        f"({seconds:.0f} s). Rows in red fall outside their band: they are reported, not "
        'tuned. Data: <a href="claims.csv">claims.csv</a>, '
        '<a href="claims.json">claims.json</a>.</p>',
        f"<h2>Quantitative statements of §3–9</h2><p>{within} of {len(claims)} within their "
        f"band. The {len(flown)} flown in the dynamics (§7 and the flown turn of §8.2) are "
        f"judged in the rigid 6-DOF and, beside it, in the two-body 9-DOF (canopy and "
        f"payload joined at the riser confluence, the system files' [joint] defaults): "
        f"{flown_6} within with the 6-DOF, {flown_9} with the 9-DOF.</p>",
        _claims_html(claims),
        f"<h2>Figures</h2><p>{len(files)} figures computed.</p>",
        f'<div class="gallery">{gallery}</div>',
        "<h2>Figures not computed</h2>",
        not_drawn,
    ]
    index = out / "index.html"
    write_atomic(index, H.page("The reference, reproduced by ramair", parts))
    return Reproduction(index, files, claims, time.perf_counter() - t0)
