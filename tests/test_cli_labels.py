"""`ramair glide`, `system` and `reproduce` read as an engineer's: the stall said, the section
data's source named, human labels, whole numbers whole, the reference's § in order."""

from __future__ import annotations

import re

import numpy as np
import pytest

from ramair.aero.parachute import ParachuteAero
from ramair.aero.table import CanopyTable
from ramair.system import load_system
from tests.conftest import example, run_cli

STANDARD = example("standard-300m2")
STALL_WARNING = "ramair: warning: α 11.2° lies beyond the stall (α 7.2°)"


def words(text: str) -> str:
    """`text` with its runs of white space as one space (Rich wraps long lines)."""
    return " ".join(text.split())


def row(stdout: str, label: str) -> list[str]:
    """The cells of the table row that starts with `label`."""
    for line in stdout.splitlines():
        cells = [c.strip() for c in re.split(r"[│┃]", line) if c.strip()]
        if cells and cells[0] == label:
            return cells
    raise AssertionError(f"no row {label!r} in\n{stdout}")


def test_a_glide_beyond_the_stall_warns_and_says_so_in_its_table():
    result = run_cli("glide", STANDARD, "--cl", "0.9")  # α 11.2°, the stall at 7.2°
    assert result.exit_code == 0, result.output
    assert STALL_WARNING in result.stderr
    assert row(result.stdout, "stall angle") == ["stall angle", "7.21", "deg"]
    assert row(result.stdout, "stalled (glide beyond the stall)")[1] == "yes"


def test_a_glide_before_the_stall_neither_warns_nor_says_stalled():
    result = run_cli("glide", STANDARD)  # CL 0.5, α 3.1°
    assert result.exit_code == 0, result.output
    assert "stall" not in result.stderr
    assert row(result.stdout, "stalled (glide beyond the stall)")[1] == "no"


def test_the_glide_json_says_the_stall_as_trims_does():
    import json

    result = run_cli("glide", STANDARD, "--cl", "0.9", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["stalled"] is True and data["stall_alpha_deg"] == pytest.approx(7.21, abs=0.01)


def test_system_shows_labels_with_units_and_whole_numbers_whole():
    result = run_cli("system", STANDARD)
    assert result.exit_code == 0, result.output
    assert row(result.stdout, "mass (payload + canopy)") == [
        "mass (payload + canopy)",
        "5229",
        "kg",
    ]
    assert row(result.stdout, "lines n") == ["lines n", "270"]
    assert row(result.stdout, "span b") == ["span b", "27.386", "m"]
    assert not re.search(r"\b[a-z]+_[a-z_]+\b", result.stdout)  # no key such as wing_loading


@pytest.mark.parametrize(
    ("system", "source"),
    [
        (
            "standard-300m2",
            "section data: given in the system file (a0 6.89 /rad, αZL -7°, Cm0 -0.1)",
        ),
        (
            "mc4-370ft2",
            "section data: given in the system file (Cm0 -0.1); a0 6.89 /rad and αZL -7° are "
            "the §3.2 defaults",
        ),
        (
            "basic-300m2",
            "section data: given in the system file (a0 6.89 /rad, αZL -7°); no Cm0 (give "
            "canopy.cm0 for trim, brakes and the dynamics)",
        ),
        (
            "small-36m2-clarky-section",
            "section data: computed by the panel method (§3.2): Clark Y 18 %, open nose 0.14c, "
            "200 panels",
        ),
    ],
)
def test_system_says_where_the_section_data_came_from(system, source):
    result = run_cli("system", example(system))
    assert result.exit_code == 0, result.output
    assert source in words(result.stdout)


def test_system_names_a_measured_table_and_its_grid(tmp_path):
    standard = load_system(STANDARD)
    a, d = np.radians(np.arange(-10.0, 30.1, 2.0)), np.radians([0.0, 45.0, 90.0])
    c = ParachuteAero.from_system(standard).coefficients(a[:, None], d[None, :])
    CanopyTable(alpha=a, brake=d, CL=c.canopy.CL, CD=c.canopy.CD, Cm=c.canopy.Cm).write_csv(
        tmp_path / "wing.csv"
    )
    text = STANDARD.read_text().replace("cm0 = -0.10\n", 'table = "wing.csv"\n')
    (tmp_path / "sys.toml").write_text(text)
    result = run_cli("system", tmp_path / "sys.toml")
    assert result.exit_code == 0, result.output
    assert (
        "canopy data: measured, the table wing.csv named in the system file "
        f"({a.size} angles of attack × {d.size} brake deflections)"
    ) in words(result.stdout)
