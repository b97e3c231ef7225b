"""The claims as data (`ramair.report.claims`): every row's kind, reason and band, the bands
from the statements, the stall marked, and the reference's inconsistencies with ramair's
evidence. (The values themselves are judged in test_reproduce.)"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ramair.report.claims import CLAIMS, TOLERANCES, Claim, check, last_digit, load
from ramair.report.figures import Models
from ramair.report.reproduce import inconsistencies

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
BY_NAME = {c.quantity: c for c in CLAIMS}


@pytest.fixture(scope="module")
def models():
    return Models(EXAMPLES, "6dof")


def test_every_row_is_a_good_claim():
    """Kinds and types from their lists, a quantity that exists, a reason wherever one is
    owed (every input, fit and derived value; every band of its own; every prediction's
    band over ±15 %, or over ±1° on an angle under 5°), the parameter of every fit."""
    assert len(CLAIMS) >= 135
    assert math.isinf(BY_NAME["flare: w rises again to (> 4.0)"].band[1])  # one-sided
    assert len(BY_NAME) == len(CLAIMS)  # one row a statement
    for c in CLAIMS:
        assert check(c) == [], (c.quantity, check(c))
    assert [c.section for c in CLAIMS] == sorted(
        (c.section for c in CLAIMS), key=lambda s: tuple(map(int, s.split(".")))
    )


@pytest.mark.parametrize(
    ("quantity", "kind"),
    [
        ("300 m², CL 0.5: C_D airfoil", "input"),  # the profile drag 0.015
        ("300 m², CL 0.5: C_D roughness", "input"),  # 0.004
        ("300 m², CL 0.5: C_D inlet", "derived"),  # 0.5·h/c
        ("300 m², CL 0.5: C_D store", "input"),
        ("force-coefficient peak at constant speed / q·S0", "input"),  # C_F = 1.5 at t_i
        ("mass ratio m/(ρS^1.5), small system", "derived"),
        ("mass ratio, 300 m² at 5229 kg", "derived"),
        ("dimensionless time of the 1 s pull", "derived"),
        ("scaled pull time, 300 m²", "derived"),
        ("turn, 21° on the outer half: rate (eq 19)", "derived"),
        ("turn: radius", "derived"),
        ("eq (20) factor k in r = k·(V/b)·δ", "derived"),
        ("standard system, 400 m: L/D", "fitted"),  # h = 0.11c
        ("small system, 400 m: L/D", "fitted"),
        ("standard system trim: α", "fitted"),  # cm0 = −0.10
        ("standard system trim: θ", "fitted"),
        ("standard system, full brakes: L/D", "fitted"),  # the brakes' three parameters
        ("full brakes: resultant force coefficient C_T", "fitted"),
        ("dC_D/dδ at the design angle", "fitted"),
        ("flare: minimum w", "predicted"),
        ("ARS drop test 10, peak 1 (25.9 %)", "predicted"),
    ],
)
def test_the_kinds_the_issue_names(quantity, kind):
    c = BY_NAME[quantity]
    assert c.kind == kind
    if kind == "fitted":
        named = {"L/D": "inlet_height", "trim: α": "cm0", "trim: θ": "cm0"}
        for key, parameter in named.items():
            if key in quantity and "brakes" not in quantity:
                assert parameter in c.parameter


def test_bands_come_from_the_statement():
    """Half the last stated digit plus the type's tolerance: "3.8" s → ±(0.05 + 10 %);
    "5.6" deg → ±0.55°; an input to its digit; a derived value to 1 %."""
    assert last_digit("3.8") == pytest.approx(0.1)
    assert last_digit("0.50") == pytest.approx(0.01)
    assert last_digit("108") == 1.0 and last_digit("10") == 1.0
    assert last_digit("47000") == 1000.0 and last_digit("-25") == 1.0
    t = BY_NAME["5229 kg flare: time to minimum w"]
    assert t.band == pytest.approx((3.8 - 0.43, 3.8 + 0.43))
    theta = BY_NAME["flare: largest θ (forward of the vertical)"]
    assert theta.band == pytest.approx((5.05, 6.15))  # not [0°, 10°]
    release = BY_NAME["brake release: smallest θ"]
    assert release.band == pytest.approx((-26.0, -24.0))  # not [−90°, −15°]
    assert BY_NAME["300 m², CL 0.5: C_D airfoil"].band == pytest.approx((0.0145, 0.0155))
    rate = BY_NAME["turn, 21° on the outer half: rate (eq 19)"]
    assert rate.band == pytest.approx((9.5, 10.5))  # the digit's ±0.5 over 1 %; not ±25 %
    for name, tol in TOLERANCES.items():
        assert tol.reason and tol.size > 0, name


def test_a_trim_past_the_stall_is_marked(models):
    """R/b 1.0, μ 6°, full brakes: the trim (7.64°) lies beyond the 7.2° stall — computed,
    and marked so; the unbraked one is not."""
    stalled = BY_NAME["R/b 1.0, μ 6°, full brakes: trim α"].judge(models)
    assert stalled["mark"] == "stalled"
    assert stalled["ramair"] == pytest.approx(7.64, abs=0.01)
    assert BY_NAME["R/b 1.0, μ 6°, no brakes: trim α"].judge(models)["mark"] == ""


def test_a_claim_is_a_line_of_data(tmp_path, models):
    """A new claim is a row in a data file: loaded, banded and judged with no code."""
    (tmp_path / "s5.toml").write_text(
        "[[claim]]\n"
        'section = "5"\nquantity = "standard system, 400 m: V again"\nstated = "23.4"\n'
        'unit = "m/s"\ntype = "speed"\nkind = "predicted"\ncompute = "glide_at_cl_half"\n'
        'args = { system = "standard-300m2", field = "V" }\n',
        encoding="utf-8",
    )
    (claim,) = load(tmp_path)
    assert isinstance(claim, Claim) and check(claim) == []
    row = claim.judge(models)
    assert row["band"] == pytest.approx([23.4 - 0.05 - 1.17, 23.4 + 0.05 + 1.17])
    assert row["ramair"] == pytest.approx(
        BY_NAME["standard system, 400 m: V"].judge(models)["ramair"]
    )


def test_a_bad_row_is_named():
    bad = Claim("5", "x", "1.0", "", "speed", "guessed", "nothing")
    problems = check(bad)
    assert any("kind 'guessed'" in p for p in problems)
    assert any("compute 'nothing'" in p for p in problems)
    wide = Claim("7.2", "y", "2.0", "deg", "angle", "predicted", "trimmed", given_band=(0, 10))
    assert any("reason" in p for p in check(wide))


def test_the_reference_disagrees_with_itself(models):
    """The four places, with ramair's evidence computed: one system has one trim; static
    trim does not depend on the mass (the 1808 and 5229 kg trims the same to 10⁻⁹ rad);
    and one the issue suspected and ramair's evidence clears — Lanchester's period at the
    unbraked speeds is within 4 % of the 6.5 and 10.8 s quoted at full brakes, but
    ramair's own full-brake phugoids are within 10 % of them too."""
    from ramair.report.claims.compute import glide_of, lanchester_period, modes_of, trim_of

    found = inconsistencies(models)
    assert len(found) == 4 and all(f["evidence"] and f["verdict"] for f in found)
    assert [f["verdict"] == "inconsistent" for f in found] == [True, True, True, False]
    a, b = trim_of(models, "standard-300m2"), trim_of(models, "standard-300m2-1808kg")
    assert a.alpha == pytest.approx(b.alpha, abs=1e-9)
    assert a.theta == pytest.approx(b.theta, abs=1e-9)
    for name, quoted in (("small-36m2", 6.5), ("standard-300m2", 10.8)):
        assert lanchester_period(glide_of(models, name).V) == pytest.approx(quoted, rel=0.04)
        full = modes_of(models, name, 90.0).named("phugoid").period_s
        assert full == pytest.approx(quoted, rel=0.10)
