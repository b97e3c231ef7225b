"""`ramair inflate`: tables, JSON keys, plot and CSV, and bad input."""

from __future__ import annotations

import json

import pytest

from tests.conftest import EXAMPLES, cli_json, run_cli
from tests.test_cli import ramair

ARS = EXAMPLES / "ars-334m2.toml"
ARS_REEFING = EXAMPLES / "inflation" / "ars-drop-test-10.toml"
MC4 = EXAMPLES / "mc4-370ft2.toml"


def test_inflate_json_has_the_documented_keys():
    data = cli_json("inflate", ARS, "--speed", "78", "--altitude", "3000", "--reefing", ARS_REEFING)
    assert {"peaks", "inflation_factor", "final_speed"} <= set(data)
    assert [set(p) >= {"force_N", "time_s", "stage"} for p in data["peaks"]] == [True] * 3
    assert [p["stage"] for p in data["peaks"]] == [1, 2, 3]
    assert data["peaks"][0]["force_N"] == pytest.approx(407_000, rel=0.01)


def test_inflate_table_plot_and_csv(tmp_path):
    png, csv_file = tmp_path / "open.png", tmp_path / "open.csv"
    result = run_cli(
        "inflate", MC4, "--speed", "72", "--altitude", "1000", "--method", "cf",
        "--plot", png, "--csv", csv_file,
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "inflation factor" in result.stdout and "peak force (kN)" in result.stdout
    assert png.stat().st_size > 10_000
    header = csv_file.read_text().splitlines()[0].split(",")
    assert header[:6] == ["t", "speed", "gamma_deg", "h", "x", "force_N"]


def test_free_inflation_peaks_higher_than_the_slider():
    args = ("inflate", MC4, "--speed", "72", "--altitude", "1000")
    slider = cli_json(*args)
    free = cli_json(*args, "--free")
    assert free["max_force_N"] > slider["max_force_N"]


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["--speed", "-10", "--altitude", "1000"], "speed = -10.0: must be > 0 m/s"),
        (["--speed", "70", "--altitude", "1000", "--method", "knacke"], "method = 'knacke'"),
        (["--speed", "70", "--altitude", "1000", "--angle-deg", "120"], "--angle-deg"),
        (["--speed", "70", "--altitude", "1000", "--reefing", "{shrink}"], "stages must grow"),
        (["--speed", "70", "--altitude", "1000", "--reefing", "{early}"], "after deployment"),
        (["--speed", "70", "--altitude", "20", "--reefing", "{slow}"], "reached the ground"),
    ],
)
def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, args, expected):
    """Bad input exits 2; an opening that cannot finish (the ground comes first) is an
    analysis without an answer and exits 1 — one line and no file either way."""
    files = {
        "shrink": "[[stages]]\narea_fraction = 0.5\n[[stages]]\narea_fraction = 0.3\n"
        "disreef_time = 2.0\n[[stages]]\narea_fraction = 1.0\ndisreef_time = 4.0\n",
        "early": "[[stages]]\narea_fraction = 0.3\n[[stages]]\narea_fraction = 1.0\n"
        "disreef_time = -1.0\n",
        "slow": "[[stages]]\narea_fraction = 0.3\n[[stages]]\narea_fraction = 1.0\n"
        "disreef_speed = 1.0\n",
    }
    for name, text in files.items():
        (tmp_path / f"{name}.toml").write_text(text)
    args = [a.format(**{k: tmp_path / f"{k}.toml" for k in files}) for a in args]
    png, csv_file = tmp_path / "o.png", tmp_path / "o.csv"
    result = ramair("inflate", ARS, *args, "--plot", png, "--csv", csv_file)
    assert result.returncode == (1 if expected == "reached the ground" else 2), result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], result.stderr
    assert "Traceback" not in result.stderr and result.stdout == ""
    assert not png.exists() and not csv_file.exists()


def test_inflate_json_is_plain_json():
    result = run_cli("inflate", MC4, "--speed", "72", "--altitude", "1000", "--json")
    data = json.loads(result.stdout)
    assert isinstance(data["inflation_factor"], float)
