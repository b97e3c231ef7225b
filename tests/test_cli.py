"""The command line: tables, JSON, CSV, and bad input that exits 2 with one clear line."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

from tests.conftest import cli_json, example, run_cli


def ramair(*args, cwd=None) -> subprocess.CompletedProcess:
    """Run the real command in a fresh interpreter, as a user would."""
    return subprocess.run(
        [sys.executable, "-m", "ramair", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
    )


def test_help_explains_the_commands():
    result = run_cli("--help")
    assert result.exit_code == 0
    for command in ("polar", "glide", "breakdown", "sweep", "system", "simulate", "inflate"):
        assert command in result.stdout


def test_breakdown_table_reads_well():
    result = run_cli("breakdown", example("basic-300m2"), "--cl", "0.5")
    assert result.exit_code == 0
    for text in ("inlet", "0.0700", "lines", "total", "L/D 2.746"):
        assert text in result.stdout


def test_polar_json_and_csv(tmp_path):
    path = tmp_path / "polar.csv"
    data = cli_json(
        "polar",
        example("standard-300m2"),
        "--alpha-min-deg",
        "0",
        "--alpha-max-deg",
        "10",
        "--alpha-step-deg",
        "2",
        "--csv",
        path,
    )
    assert data["alpha_deg"] == pytest.approx([0, 2, 4, 6, 8, 10])
    assert set(data) >= {"CL", "CD", "L_D", "drag_parts"}
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == 6
    assert float(rows[3]["CL"]) == pytest.approx(data["CL"][3], rel=1e-12)
    assert "CD_lines" in rows[0]


def test_wing_alone_polar_has_no_lines():
    data = cli_json("polar", example("basic-300m2"), "--wing-alone")
    assert "lines" not in data["drag_parts"]


def test_glide_by_alpha_and_default_cl():
    by_default = cli_json("glide", example("small-36m2"))
    assert by_default["CL"] == pytest.approx(0.5)
    by_alpha = cli_json("glide", example("small-36m2"), "--alpha-deg", str(by_default["alpha_deg"]))
    assert by_alpha["V"] == pytest.approx(by_default["V"], rel=1e-9)


def test_wing_loading_sweep_json():
    data = cli_json("sweep", example("standard-300m2"), "--wing-loading", "5,10,20", "--ld", "3")
    assert len(data["V"]) == 3 and data["V"][0][0] < data["V"][2][0]


def test_system_command_shows_derived_geometry():
    data = cli_json("system", example("small-36m2"))
    assert data["derived"]["wing_loading"] == pytest.approx(6.03, abs=0.01)
    assert data["system"]["rigging"]["angle_deg"] == pytest.approx(3.5)


BAD_FILES = {
    "negative area": (
        "area = 300.0",
        "area = -300.0",
        "canopy.area = -300.0: must be a number > 0",
    ),
    "missing field": ("area = 300.0", "", "canopy.area: required field is missing"),
    "unknown key": ("area = 300.0", "area = 300.0\nwingspan = 27.0", "canopy.wingspan"),
    "text for number": ("area = 300.0", 'area = "three hundred"', "canopy.area"),
}


@pytest.mark.parametrize("case", list(BAD_FILES))
@pytest.mark.parametrize("command", [["breakdown"], ["glide"], ["polar"], ["system"]])
def test_bad_system_file_exits_2_with_one_line(tmp_path, case, command):
    old, new, expected = BAD_FILES[case]
    text = example("standard-300m2").read_text()
    assert old in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(old, new, 1))
    out_csv = tmp_path / "out.csv"
    extra = ["--csv", out_csv] if command != ["system"] else []
    result = ramair(*command, bad, *extra)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert expected in lines[0]
    assert "Traceback" not in result.stderr
    assert result.stdout == ""
    assert not out_csv.exists()


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["glide", "{f}", "--cl", "-1"], "--cl"),
        (["glide", "{f}", "--cl", "0.5", "--alpha-deg", "3"], "not both"),
        (["glide", "{f}", "--cl", "9"], "not reached"),
        (["sweep", "{f}"], "choose one"),
        (["sweep", "{f}", "--aspect-ratio", "2:4"], "start:stop:count"),
        (["sweep", "{f}", "--aspect-ratio", "2,3"], "--length-ratio"),
        (["sweep", "{f}", "--area", "100", "--wing-loading", "10"], "choose one"),
        (["breakdown", "missing.toml"], "no such file"),
        (["polar", "{f}", "--alpha-step-deg", "0"], "--alpha-step-deg"),
    ],
)
def test_bad_options_exit_2(args, expected):
    """Bad input exits 2; a lift coefficient the model cannot reach is an analysis without
    an answer and exits 1 — one line either way."""
    args = [a.replace("{f}", str(example("standard-300m2"))) for a in args]
    result = ramair(*args)
    assert result.returncode == (1 if expected == "not reached" else 2)
    assert expected in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert "Traceback" not in result.stderr


def test_csv_is_not_written_when_the_analysis_fails(tmp_path):
    path = tmp_path / "glide.csv"
    result = ramair("glide", example("standard-300m2"), "--cl", "9", "--csv", path)
    assert result.returncode == 1 and not path.exists()  # an analysis without an answer
    assert list(tmp_path.iterdir()) == []


def test_console_script_json_is_valid():
    result = ramair("breakdown", example("basic-36m2"), "--json")
    assert result.returncode == 0
    assert json.loads(result.stdout)["contributions"]["lines"] == pytest.approx(0.019, abs=0.001)


def test_section_command_plot_and_csv(tmp_path):
    png, table = tmp_path / "section.png", tmp_path / "section.csv"
    result = run_cli("section", "naca4412", "--plot", png, "--csv", table)
    assert result.exit_code == 0, result.output
    assert "zero-lift angle" in result.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    rows = list(csv.DictReader(table.open()))
    assert {"alpha_deg", "CL", "Cm"} <= set(rows[0])


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["section", "clark-z"], "airfoil = 'clark-z': unknown section"),
        (["section", "clarky", "--inlet", "0.3"], "inlet = 0.3: larger than the section"),
        (["section", "{bad}"], "line 3: expected two numbers"),
        (["section", "clarky", "--panels", "5"], "panels"),
    ],
)
def test_section_bad_input_exits_2(tmp_path, args, expected):
    bad = tmp_path / "bad.dat"
    bad.write_text("name\n1.0 0.0\n0.5 x\n")
    png = tmp_path / "never.png"
    args = [a.replace("{bad}", str(bad)) for a in args]
    result = ramair(*args, "--plot", png)
    assert result.returncode == 2
    assert expected in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert "Traceback" not in result.stderr
    assert not png.exists()


def test_trim_rig_brakes_commands(tmp_path):
    f = example("standard-300m2")
    png = tmp_path / "cm.png"
    result = run_cli("trim", f, "--plot", png)
    assert result.exit_code == 0 and "payload angle" in result.stdout
    assert png.stat().st_size > 10_000
    data = cli_json("brakes", f, "--steps", "4", "--headwind", "10")
    assert [round(r["brakes_deg"]) for r in data["rows"]] == [0, 30, 60, 90]
    assert all("ground_gamma_deg" in r for r in data["rows"])
    out_csv, out_png = tmp_path / "b.csv", tmp_path / "b.png"
    assert run_cli("brakes", f, "--steps", "3", "--csv", out_csv, "--plot", out_png).exit_code == 0
    assert len(list(csv.DictReader(out_csv.open()))) == 3 and out_png.stat().st_size > 10_000


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["trim", "{basic}"], "canopy.cm0: trim needs the canopy's pitching moment"),
        (["trim", "{std}", "--brakes-deg", "100"], "--brakes-deg = 100.0"),
        (["brakes", "{std}", "--steps", "1"], "--steps"),
        (["rig", "{std}", "--cl", "3"], "not reached"),
    ],
)
def test_trim_bad_input_exits_2(args, expected):
    args = [
        a.replace("{basic}", str(example("basic-300m2"))).replace(
            "{std}", str(example("standard-300m2"))
        )
        for a in args
    ]
    result = ramair(*args)
    assert result.returncode == (1 if expected == "not reached" else 2), result.stderr
    assert expected in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr


def test_stalled_trim_warns_on_stderr_and_still_answers():
    result = ramair("trim", example("standard-300m2"), "--rigging-deg", "0")
    assert result.returncode == 0
    assert "warning: trim at α" in result.stderr and "beyond the stall" in result.stderr
    assert "yes" in result.stdout


def test_simulate_modes_turn_commands(tmp_path):
    scen = example("scenarios/flare-small")
    result = run_cli("simulate", scen, "--out", tmp_path)
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((tmp_path / "flare-small.csv").open()))
    for col in (
        "t",
        "x",
        "y",
        "h",
        "u",
        "w",
        "alpha_deg",
        "theta_deg",
        "gamma_deg",
        "brake_left_deg",
        "brake_right_deg",
        "psi_deg",
        "phi_deg",
        "r_deg_s",
    ):
        assert col in rows[0]
    assert (tmp_path / "flare-small.png").stat().st_size > 10_000
    data = cli_json("modes", example("small-36m2"), "--brakes-deg", "90")
    assert {m["name"] for m in data["modes"]} >= {"phugoid", "dutch roll"}
    assert all({"name", "period_s", "damping_ratio", "eigenvalue"} <= set(m) for m in data["modes"])


def test_bad_scenario_exits_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('system = "nowhere.toml"\nduration = 10\n')
    result = ramair("simulate", bad, "--out", tmp_path / "out")
    assert result.returncode == 2 and "no such file" in result.stderr
    assert not (tmp_path / "out").exists()
    bad.write_text(f'system = "{example("small-36m2")}"\nduration = -1\n')
    result = ramair("simulate", bad)
    assert result.returncode == 2 and "duration" in result.stderr


def test_scenario_outputs_choose_the_columns(tmp_path):
    scen = tmp_path / "s.toml"
    scen.write_text(
        f'system = "{example("small-36m2")}"\nduration = 5.0\noutputs = ["t", "h", "w"]\n'
    )
    assert run_cli("simulate", scen, "--out", tmp_path).exit_code == 0
    rows = list(csv.DictReader((tmp_path / "s.csv").open()))
    assert list(rows[0]) == ["t", "h", "w"]
    scen.write_text(f'system = "{example("small-36m2")}"\nduration = 5.0\noutputs = ["zz"]\n')
    result = ramair("simulate", scen, "--out", tmp_path / "o")
    assert result.returncode == 2 and "outputs = 'zz'" in result.stderr


def test_a_subnormal_polar_step_is_refused_not_crashed():
    """--alpha-step-deg 5e-324 over a span of 0 to 30°: the count of angles overflows a
    float; the command refuses it with exit 2 (found by the options fuzz)."""
    result = run_cli(
        "polar", example("small-36m2"), "--alpha-max-deg", "0", "--alpha-step-deg", "5e-324"
    )
    assert result.exit_code == 2
    assert "--alpha-step-deg" in result.stderr and "too many angles" in result.stderr


def test_warm_up_compiles_every_part_and_says_what_each_took(tmp_path):
    """`ramair warm-up`: every part of the warm-up, with its time; a folder that is not
    ramair's examples is one line and exit 2."""
    from ramair.warmup import PARTS

    data = cli_json("warm-up")
    assert [p["part"] for p in data["parts"]] == [name for name, _ in PARTS]
    assert all(p["seconds"] >= 0.0 for p in data["parts"])
    assert data["seconds"] == pytest.approx(sum(p["seconds"] for p in data["parts"]))
    bad = run_cli("warm-up", "--examples", tmp_path)
    assert bad.exit_code == 2
    assert "--examples" in bad.output and len(bad.output.strip().splitlines()) == 1
