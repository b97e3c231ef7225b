"""Regression tests for each kind of bad input that once gave a traceback, a hang, a file left
behind or a nonsense number (issue 11), run through the command line.

The contract: exit 0 with a result; or one line `ramair: error: …` and exit 2 for bad input
(naming the option or field, the value as typed and what is allowed); or exit 1 for an
analysis without an answer. No traceback, no NaN printed, no file left by a failed run.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.conftest import EXAMPLES, example, run_cli

SMALL = example("small-36m2")
STANDARD = example("standard-300m2")
FLARE = EXAMPLES / "scenarios" / "flare-small.toml"
ARS_REEFING = EXAMPLES / "inflation" / "ars-drop-test-10.toml"
MC4 = example("mc4-370ft2")


def refused(result, *expected: str, status: int = 2) -> str:
    """Assert the one-line error contract and return the line."""
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert result.exit_code == status, (result.exit_code, result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert lines and lines[-1].startswith("ramair: error: "), result.stderr
    assert all(ln.startswith("ramair: warning: ") for ln in lines[:-1]), result.stderr
    assert "Traceback" not in result.stderr + result.stdout
    assert "internal error" not in lines[-1], lines[-1]
    for text in expected:
        assert text in lines[-1], lines[-1]
    return lines[-1]


def files_in(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def system_text(**replace: str) -> str:
    text = SMALL.read_text()
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


# --- operating-system and decoding errors -------------------------------------------------
@pytest.mark.parametrize("command", ["glide", "trim", "system", "modes"])
def test_a_folder_as_the_system_file(tmp_path, command):
    refused(run_cli(command, tmp_path), "is a folder")


def test_a_device_and_proc_files_are_refused_or_read(tmp_path):
    refused(run_cli("glide", "/dev/zero"), "not a regular file")
    refused(run_cli("glide", "/proc/self/status"), "not valid TOML")


@pytest.mark.parametrize(
    ("kind", "data", "expected"),
    [
        ("binary", bytes(range(256)) * 3, "binary file"),
        ("latin-1", "name = 'Ré'\n".encode("latin-1"), "not UTF-8 text"),
    ],
)
def test_binary_and_non_utf8_files_in_every_format(tmp_path, kind, data, expected):
    bad = tmp_path / "bad.toml"
    bad.write_bytes(data)
    refused(run_cli("glide", bad), expected)
    refused(run_cli("simulate", bad, "--out", tmp_path / "o"), expected)
    refused(
        run_cli("inflate", MC4, "--speed", "70", "--altitude", "1000", "--reefing", bad), expected
    )
    dat = tmp_path / "bad.dat"
    dat.write_bytes(data)
    refused(run_cli("section", dat), expected)
    table = tmp_path / "table.csv"
    table.write_bytes(data)
    sys_file = tmp_path / "sys.toml"
    sys_file.write_text(system_text(**{"[canopy]\n": '[canopy]\ntable = "table.csv"\n'}))
    refused(run_cli("glide", sys_file), expected, "canopy.table")


def test_a_byte_order_mark_is_accepted_everywhere(tmp_path):
    bom = b"\xef\xbb\xbf"
    sys_file = tmp_path / "sys.toml"
    sys_file.write_bytes(bom + SMALL.read_bytes())
    plain = json.loads(run_cli("glide", SMALL, "--json").stdout)
    assert json.loads(run_cli("glide", sys_file, "--json").stdout) == plain
    scenario = tmp_path / "flare.toml"
    scenario.write_bytes(
        bom
        + FLARE.read_text()
        .replace('system = "../small-36m2.toml"', f'system = "{SMALL}"')
        .replace("duration = 40.0", "duration = 2.0")
        .encode()
    )
    assert run_cli("simulate", scenario, "--out", tmp_path / "o", "--json").exit_code == 0
    reefing = tmp_path / "reef.toml"
    reefing.write_bytes(bom + ARS_REEFING.read_bytes())
    ars = example("ars-334m2")
    args = ("inflate", ars, "--speed", "78", "--altitude", "3000", "--json")
    assert run_cli(*args, "--reefing", reefing).exit_code == 0
    dat = tmp_path / "clarky.dat"
    src = Path(__file__).parents[1] / "src" / "ramair" / "aero" / "data" / "clarky.dat"
    dat.write_bytes(bom + src.read_bytes())
    assert run_cli("section", dat, "--json").exit_code == 0


def test_an_unwritable_output_is_refused_before_any_work(tmp_path):
    refused(run_cli("glide", SMALL, "--csv", "/proc/out.csv"), "--csv", "cannot be written")
    refused(run_cli("glide", SMALL, "--csv", tmp_path), "--csv", "is a folder")
    refused(run_cli("glide", SMALL, "--csv", tmp_path / "no" / "x.csv"), "folder does not exist")
    refused(run_cli("trim", SMALL, "--plot", tmp_path / "cm.xyz"), "--plot", ".png")
    assert files_in(tmp_path) == set()


# --- wrong types in files -------------------------------------------------------------------
WIND = "duration = 2.0\n[wind]\n"


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        ("duration = [40.0]", "duration"),
        ("duration = 2.0\ninitial = 3", "initial"),
        ("duration = 2.0\ncontrols = 3", "controls"),
        ("duration = 2.0\ngusts = [1, 2]", "gusts"),
        ("duration = 2.0\noutputs = [1, 2]", "outputs"),
        ("duration = 2.0\nname = 5", "name"),
        ("duration = 2.0\nwind = 5", "wind"),
        ("duration = 2.0\n[[controls]]\nstart = 1.0\nto_deg = 90.0\nside = 5", "side"),
        ('duration = 2.0\n[[controls]]\nstart = 1.0\nto_deg = "90"', "to_deg"),
        (
            WIND + "altitude = 5\nspeed = [1.0, 2.0]\ndirection_from_deg = [0.0, 0.0]",
            "wind.altitude",
        ),
        (
            WIND + 'altitude = [0.0, 1e3]\nspeed = ["x", 2.0]\ndirection_from_deg = [0, 0]',
            "wind.speed",
        ),
        (WIND + "altitude = [0.0, 1e3]\nspeed = [nan, 2.0]\ndirection_from_deg = [0, 0]", "finite"),
        (WIND + "altitude = [0.0, 1000.0]\nspeed = [1.0, 2.0]", "direction_from_deg"),
        ("duration = 1.0\ndt = 2.0", "dt"),  # no step at all
        ("duration = 1.0\nrecord_every = 1000", "record_every"),  # nothing recorded
    ],
)
def test_scenario_values_of_the_wrong_type(tmp_path, extra, expected):
    path = tmp_path / "bad.toml"
    path.write_text(f'system = "{SMALL}"\n{extra}\n')
    refused(run_cli("simulate", path, "--out", tmp_path / "o"), expected)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    ("gust", "expected"),
    [
        ("velocity = 7.5", "velocity"),
        ('velocity = ["a", 0.0, 0.0]', "velocity"),
        ("velocity = [7.5, 0.0]", "velocity"),
        ("velocity = [nan, 0.0, 0.0]", "finite"),
        ("velocity = [inf, 0.0, 0.0]", "finite"),
        ("velocity = [7.5, 0.0, 0.0]\nstart = nan", "gusts[0].start"),
    ],
)
def test_gusts_with_bad_vectors_or_non_finite_values(tmp_path, gust, expected):
    text = f'system = "{SMALL}"\nduration = 2.0\n[[gusts]]\nstart = 0.5\nduration = 1.0\n{gust}\n'
    if "start = nan" in gust:
        text = text.replace("start = 0.5\n", "", 1)
    path = tmp_path / "gust.toml"
    path.write_text(text)
    refused(run_cli("simulate", path, "--out", tmp_path / "o"), expected)


@pytest.mark.parametrize(
    ("stage", "expected"),
    [
        ("area_fraction = nan", "finite"),
        ("area_fraction = [1.0]", "number"),
        ('area_fraction = 1.0\nslider = "yes"', "true or false"),
    ],
)
def test_reefing_values_of_the_wrong_type(tmp_path, stage, expected):
    path = tmp_path / "reef.toml"
    path.write_text(f"[[stages]]\n{stage}\n")
    refused(
        run_cli("inflate", MC4, "--speed", "70", "--altitude", "1000", "--reefing", path), expected
    )
    path.write_text("force_coefficient_table = 5\n[[stages]]\narea_fraction = 1.0\n")
    refused(
        run_cli("inflate", MC4, "--speed", "70", "--altitude", "1000", "--reefing", path),
        "force_coefficient_table",
    )


# --- canopy tables ------------------------------------------------------------------------
def _table_rows() -> list[tuple[float, ...]]:
    return [(a, d, 0.05 * (a + 7) + 0.002 * d, 0.1 + 0.002 * a**2 + 0.001 * d, -0.1)
            for a in (-4.0, 0.0, 4.0, 8.0, 12.0) for d in (0.0, 45.0, 90.0)]  # fmt: skip


def _write_table(folder: Path, rows) -> Path:
    lines = ["alpha_deg,brake_deg,CL,CD,Cm", *(",".join(str(v) for v in r) for r in rows)]
    (folder / "wing.csv").write_text("\n".join(lines) + "\n")
    path = folder / "sys.toml"
    path.write_text(system_text(**{"[canopy]\n": '[canopy]\ntable = "wing.csv"\n'}))
    return path


def test_canopy_table_rows_in_any_order_give_the_same_answer(tmp_path):
    rows = _table_rows()
    ordered = json.loads(run_cli("trim", _write_table(tmp_path, rows), "--json").stdout)
    rng = np.random.default_rng(3)
    shuffled = [rows[i] for i in rng.permutation(len(rows))]
    again = json.loads(run_cli("trim", _write_table(tmp_path, shuffled), "--json").stdout)
    assert again["alpha_deg"] == pytest.approx(ordered["alpha_deg"], abs=1e-12)


@pytest.mark.parametrize("bad", ["nan", "inf", "-inf"])
def test_non_finite_table_cells_are_refused_naming_the_line(tmp_path, bad):
    rows = _table_rows()
    rows[4] = (*rows[4][:3], bad, rows[4][4])
    refused(run_cli("trim", _write_table(tmp_path, rows)), "canopy.table", "line 6", "finite")


def test_a_table_at_one_deflection_gives_no_turn_rather_than_an_infinite_radius(tmp_path):
    rows = [r for r in _table_rows() if r[1] == 0.0]
    path = _write_table(tmp_path, [(r[0], *r[2:]) for r in rows])
    (tmp_path / "wing.csv").write_text(
        "alpha_deg,CL,CD,Cm\n" + "\n".join(f"{r[0]},{r[2]},{r[3]},{r[4]}" for r in rows) + "\n"
    )
    refused(run_cli("turn", path, "--asym-deg", "20"), "no turn", status=1)


# --- airfoil files --------------------------------------------------------------------------
def _clarky_points() -> np.ndarray:
    from ramair.aero.airfoils import builtin

    a = builtin("clarky")
    return np.column_stack([a.x, a.y])


def test_a_dat_file_listed_backwards_is_reordered(tmp_path):
    pts = _clarky_points()
    forward, backward = tmp_path / "f.dat", tmp_path / "b.dat"
    forward.write_text("clark y\n" + "\n".join(f"{x:.6f} {y:.6f}" for x, y in pts) + "\n")
    backward.write_text("clark y\n" + "\n".join(f"{x:.6f} {y:.6f}" for x, y in pts[::-1]) + "\n")
    f = json.loads(run_cli("section", forward, "--json").stdout)
    b = json.loads(run_cli("section", backward, "--json").stdout)
    assert b["thickness"] == pytest.approx(f["thickness"], rel=1e-9) and b["thickness"] > 0.1
    assert b["a0"] == pytest.approx(f["a0"], rel=1e-9)


def test_nan_coordinates_and_flat_outlines_are_refused(tmp_path):
    pts = _clarky_points()
    path = tmp_path / "nan.dat"
    rows = [f"{x:.6f} {y:.6f}" for x, y in pts]
    rows[10] = "nan 0.05"
    path.write_text("x\n" + "\n".join(rows) + "\n")
    refused(run_cli("section", path), "line 12")
    flat = tmp_path / "flat.dat"
    flat.write_text("flat\n" + "\n".join(f"{x} 0.0" for x in np.linspace(1, 0, 6)) + "\n")
    refused(run_cli("section", flat), "no area")


# --- zero masses ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    "args",
    [
        ["modes"],
        ["inflate", "--speed", "50", "--altitude", "1000"],
        ["glide"],
        ["trim"],
    ],
)
def test_zero_mass_is_refused_before_any_division(tmp_path, args):
    path = tmp_path / "m0.toml"
    path.write_text(system_text(**{"mass = 217.0": "mass = 0.0"}))
    refused(run_cli(args[0], path, *args[1:]), "payload.mass")


# --- unbounded sizes, refused before allocating --------------------------------------------
@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["brakes", STANDARD, "--steps", "100000000"], "--steps"),
        (["polar", STANDARD, "--alpha-step-deg", "1e-7"], "--alpha-step-deg"),
        (["sweep", STANDARD, "--area", "10:1000:10000000"], "--area"),
        (
            ["sweep", STANDARD, "--aspect-ratio", "2:4:1000", "--length-ratio", "0.5:1:1000"],
            "points",
        ),
        (
            ["inflate", MC4, "--speed", "70", "--altitude", "1000", "--steps", "1000000000"],
            "--steps",
        ),
        (["section", "clarky", "--panels", "1000000"], "--panels"),
    ],
)
def test_sizes_have_upper_limits(args, expected):
    refused(run_cli(*args), expected)


@pytest.mark.parametrize(
    ("replace", "expected"),
    [
        ({"duration = 40.0": "duration = 1e7"}, "duration"),
        ({"dt = 0.02": "dt = 1e-9"}, "dt"),
        ({"duration = 40.0": "duration = 3000.0", "dt = 0.02": "dt = 0.001"}, "steps"),
        ({"duration = 40.0": "duration = 5000.0"}, "rows"),
    ],
)
def test_scenario_durations_and_steps_have_limits(tmp_path, replace, expected):
    text = FLARE.read_text().replace('system = "../small-36m2.toml"', f'system = "{SMALL}"')
    for old, new in replace.items():
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / "big.toml"
    path.write_text(text)
    refused(run_cli("simulate", path, "--out", tmp_path / "o"), expected)
    assert not (tmp_path / "o").exists()


def test_a_time_step_too_large_to_be_stable_is_refused_up_front(tmp_path):
    from ramair.dynamics.model import DynamicsModel
    from ramair.dynamics.modes import stable_time_step
    from ramair.system import load_system

    limit = stable_time_step(DynamicsModel.from_system(load_system(SMALL), 400.0), 0.0, 400.0)
    assert 0.05 < limit < 2.0
    text = FLARE.read_text().replace('system = "../small-36m2.toml"', f'system = "{SMALL}"')
    path = tmp_path / "coarse.toml"
    path.write_text(text.replace("dt = 0.02", f"dt = {1.2 * limit:.4f}"))
    refused(run_cli("simulate", path, "--out", tmp_path / "o"), "dt", "fastest mode")
    assert not (tmp_path / "o").exists()
    # just inside the limit the run is stable and ends where it started, trimmed
    path.write_text(
        text.replace("dt = 0.02", f"dt = {0.9 * limit:.4f}").replace(
            "duration = 40.0", "duration = 60.0"
        )
    )
    result = run_cli("simulate", path, "--out", tmp_path / "o", "--json")
    assert result.exit_code == 0, result.stderr


# --- outputs: checked first, all or nothing -----------------------------------------------
def test_out_naming_an_existing_file_is_refused(tmp_path):
    target = tmp_path / "taken"
    target.write_text("x")
    refused(run_cli("simulate", FLARE, "--out", target), "--out", "is a file")
    refused(run_cli("reproduce", "--out", target), "--out", "is a file")


def test_out_creates_missing_folders(tmp_path):
    text = FLARE.read_text().replace('system = "../small-36m2.toml"', f'system = "{SMALL}"')
    path = tmp_path / "short.toml"
    path.write_text(text.replace("duration = 40.0", "duration = 3.0"))
    out = tmp_path / "a" / "b"
    assert run_cli("simulate", path, "--out", out).exit_code == 0
    assert files_in(out) == {"short.csv", "short.png"}


def _diverging_scenario(tmp_path: Path) -> Path:
    # A tail gust of 60 m/s collapses the canopy's airspeed: the run tumbles or diverges.
    path = tmp_path / "tumble.toml"
    path.write_text(
        f'system = "{SMALL}"\nduration = 20.0\ndt = 0.02\n[[gusts]]\nstart = 1.0\n'
        "duration = 10.0\nvelocity = [0.0, 0.0, -60.0]\n"
    )
    return path


def test_a_diverging_simulation_writes_nothing_unless_kept(tmp_path):
    path = _diverging_scenario(tmp_path)
    out = tmp_path / "o"
    line = refused(run_cli("simulate", path, "--out", out), "stopped", status=1)
    assert "nothing written" in line
    assert not out.exists()
    line = refused(run_cli("simulate", path, "--out", out, "--keep-partial"), status=1)
    assert "partial" in line
    assert files_in(out) == {"tumble.partial.csv", "tumble.partial.png"}


# --- ranges of options ----------------------------------------------------------------------
@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["trim", STANDARD, "--rigging-deg", "80"], "--rigging-deg = 80.0"),
        (["glide", STANDARD, "--alpha-deg", "89"], "--alpha-deg"),
        (["trim", STANDARD, "--headwind", "1000"], "--headwind"),
        (["inflate", MC4, "--speed", "5000", "--altitude", "1000"], "--speed"),
        (["turn", STANDARD, "--asym-deg", "1000"], "--asym-deg"),
        (["polar", STANDARD, "--alpha-min-deg", "-400"], "--alpha-min-deg"),
        (["sweep", STANDARD, "--area", "10,1e30"], "--area"),
        (["sweep", STANDARD, "--aspect-ratio", "1e-6", "--length-ratio", "0.6"], "--aspect-ratio"),
        (["sweep", STANDARD, "--area", "100", "--inlet", "5"], "--inlet"),
        (["glide", STANDARD, "--altitude", "nan"], "--altitude"),
    ],
)
def test_options_have_the_limits_of_the_fields_they_mirror(args, expected):
    refused(run_cli(*args), expected)


def test_altitude_outside_the_flight_envelope_is_refused():
    refused(run_cli("glide", STANDARD, "--altitude", "1e6"), "--altitude", "30000")
    refused(run_cli("modes", STANDARD, "--altitude", "-1e6"), "--altitude", "-1000")


def test_a_head_wind_above_the_airspeed_is_no_penetration_not_a_179_degree_glide():
    result = run_cli("trim", STANDARD, "--headwind", "30", "--json")
    assert result.exit_code == 0
    data = json.loads(result.stdout)
    assert data["penetrates"] is False and data["ground_gamma_deg"] is None
    assert data["ground_speed"] == pytest.approx(data["u"] - 30.0)
    assert "no penetration" in result.stderr
    table = run_cli("trim", STANDARD, "--headwind", "30")
    assert "179" not in table.stdout and "drifting back" in table.stdout
    into = json.loads(run_cli("trim", STANDARD, "--headwind", "10", "--json").stdout)
    assert into["ground_gamma_deg"] == pytest.approx(
        math.degrees(math.atan2(into["w"], into["u"] - 10.0)), abs=1e-9
    )


@pytest.mark.parametrize(
    ("old", "new", "expected"),
    [
        ("area = 36.0", "area = 1e30", "canopy.area"),
        ("aspect_ratio = 2.5", "aspect_ratio = 1e-6", "canopy.aspect_ratio"),
        ("lift_slope_2d = 6.89", "lift_slope_2d = 1e9", "canopy.lift_slope_2d"),
        ("mass = 217.0", "mass = 1e9", "payload.mass"),
    ],
)
def test_values_far_outside_the_validated_envelope_are_refused(tmp_path, old, new, expected):
    path = tmp_path / "far.toml"
    path.write_text(system_text(**{old: new}))
    line = refused(run_cli("glide", path), expected)
    assert "at most" in line or "between" in line


def test_unusual_values_warn_on_stderr_and_still_answer(tmp_path):
    path = tmp_path / "odd.toml"
    path.write_text(system_text(**{"aspect_ratio = 2.5": "aspect_ratio = 6.0"}))
    result = run_cli("glide", path)
    assert result.exit_code == 0
    assert "ramair: warning: canopy.aspect_ratio = 6 is outside 1.5–4.5" in result.stderr


# --- text printed literally -----------------------------------------------------------------
def test_markup_and_emoji_codes_in_names_are_printed_as_written(tmp_path):
    path = tmp_path / "marked.toml"
    name = "[bold red]Test[/] :smile: [link=x]y[/link]"
    path.write_text(
        system_text(**{'name = "Small system, 36 m² (reference §7.2)"': f'name = "{name}"'})
    )
    result = run_cli("glide", path)
    assert result.exit_code == 0
    assert "[bold red]Test[/]" in result.stdout and ":smile:" in result.stdout
    assert "😄" not in result.stdout


def test_option_values_are_echoed_without_emoji_or_float_noise():
    line = refused(run_cli("sweep", STANDARD, "--aspect-ratio", "2:smile:3"))
    assert ":smile:" in line and "😄" not in line
    line = refused(run_cli("trim", STANDARD, "--rigging-deg", "45.00001"))
    assert "--rigging-deg = 45.00001:" in line


def test_errors_from_a_file_echo_degrees_without_conversion_noise(tmp_path):
    path = tmp_path / "rig.toml"
    path.write_text(system_text(**{"angle_deg = 3.5": "angle_deg = 1000.0"}))
    line = refused(run_cli("glide", path), "rigging.angle_deg = 1000.0:")
    assert "1000.0000" not in line


def test_errors_name_the_option_not_the_internal_field():
    refused(run_cli("glide", STANDARD, "--altitude", "-2000"), "--altitude")
    refused(run_cli("trim", STANDARD, "--brakes-deg", "-5"), "--brakes-deg")
    refused(run_cli("section", "clarky", "--thickness", "0.9"), "--thickness")
    refused(
        run_cli("sweep", STANDARD, "--aspect-ratio", "20", "--length-ratio", "0.6"),
        "--aspect-ratio",
    )


# --- first five minutes ---------------------------------------------------------------------
def test_version_comes_from_the_package_metadata():
    from importlib.metadata import version

    import ramair

    result = run_cli("--version")
    assert result.exit_code == 0 and result.stdout.strip() == f"ramair {version('ramair')}"
    assert ramair.__version__ == version("ramair")


def test_help_reads_cleanly():
    from ramair.cli import app

    names = [c.name for c in app.registered_commands]
    for name in [None, *names]:
        result = run_cli(*([name] if name else []), "--help")
        assert result.exit_code == 0
        text = result.stdout
        assert "<bool>" not in text and "[/" not in text, (name, text)
        assert not re.search(r" \.(\s|$)", text), (name, text)
        assert "0.9009009" not in text
        assert "Traceback" not in text


def test_the_console_script_keeps_the_contract_without_a_traceback(tmp_path):
    env = {**os.environ, "COLUMNS": "100"}
    env.pop("RAMAIR_DEBUG", None)
    bad = tmp_path / "garbage.toml"
    bad.write_bytes(os.urandom(600))
    for args in (["glide", tmp_path], ["glide", bad], ["glide", STANDARD, "--csv", tmp_path]):
        result = subprocess.run(
            [sys.executable, "-m", "ramair", *map(str, args)],
            capture_output=True,
            text=True,
            env=env,
            timeout=120,
        )
        assert result.returncode == 2, result.stderr
        assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr


def test_import_ramair_loads_no_numerics_until_used():
    code = (
        "import sys, ramair, ramair.cli; "
        "print(any(m in sys.modules for m in ('numpy', 'scipy', 'numba', 'matplotlib')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "False", out.stderr


# --- outputs that are devices, links or inputs ----------------------------------------------
def test_an_output_never_replaces_a_device_and_follows_a_link(tmp_path):
    refused(run_cli("glide", SMALL, "--csv", "/dev/null"), "--csv", "not a regular file")
    assert Path("/dev/null").is_char_device()
    target = tmp_path / "target.csv"
    target.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    assert run_cli("glide", SMALL, "--csv", link).exit_code == 0
    assert link.is_symlink() and target.read_text().startswith("alpha_deg")


def test_an_output_that_is_an_input_is_refused(tmp_path):
    copy = tmp_path / "sys.toml"
    copy.write_text(SMALL.read_text())
    refused(run_cli("glide", copy, "--csv", copy), "--csv", "input of this run")
    refused(run_cli("report", copy, "-o", copy), "-o", "input of this run")
    assert copy.read_text() == SMALL.read_text()
    refused(
        run_cli("trim", copy, "--csv", tmp_path / "a.png", "--plot", tmp_path / "a.png"),
        "another output",
    )


# --- analyses without an answer -------------------------------------------------------------
def test_a_moment_balance_without_lift_is_no_trim(tmp_path):
    path = tmp_path / "negative.toml"
    path.write_text(system_text(**{"angle_deg = 3.5": "angle_deg = 44.9"}))
    line = refused(run_cli("trim", path), status=1)
    assert "trim" in line
    result = run_cli("brakes", path, "--steps", "3", "--json")
    assert result.exit_code == 0
    for row in json.loads(result.stdout)["rows"]:
        assert row.get("trimmed", True) is False or row["CL"] > 0


def test_rig_with_a_nan_deflection_is_refused():
    refused(run_cli("rig", STANDARD, "--brakes-deg", "nan"), "--brakes-deg")


def test_a_canopy_table_is_used_by_polar_and_checked_by_every_command(tmp_path):
    path = _write_table(tmp_path, _table_rows())
    analytic = json.loads(run_cli("polar", SMALL, "--json").stdout)
    tabled = json.loads(run_cli("polar", path, "--json").stdout)
    assert tabled["CL"] != pytest.approx(analytic["CL"])
    sweep = run_cli("sweep", path, "--area", "20,40")
    assert sweep.exit_code == 0 and "not the measured canopy table" in sweep.stderr
    rows = _table_rows()
    rows[2] = (*rows[2][:3], -0.05, rows[2][4])
    bad = _write_table(tmp_path, rows)
    for command in (["system"], ["polar"], ["inflate", "--speed", "40", "--altitude", "1000"]):
        refused(run_cli(command[0], bad, *command[1:]), "canopy.table", "CD")


def test_crossed_airfoil_surfaces_are_refused(tmp_path):
    pts = _clarky_points()
    n = len(pts) // 2
    twisted = pts.copy()
    twisted[:n, 1] = -pts[:n, 1]  # the upper surface folded below the lower
    path = tmp_path / "twisted.dat"
    path.write_text("twisted\n" + "\n".join(f"{x:.6f} {y:.6f}" for x, y in twisted) + "\n")
    refused(run_cli("section", path))


@pytest.mark.parametrize(
    ("reefing", "expected"),
    [
        ("[[stages]]\narea_fraction = 1.0\ntau0 = 1e-9", "tau0"),
        ("[[stages]]\narea_fraction = 1.0\ninflation_time = 1e-9", "inflation_time"),
        ("[[stages]]\narea_fraction = 1e-300\n[[stages]]\narea_fraction = 1.0\ndisreef_time = 2.0",
         "area_fraction"),
        ("[[stages]]\narea_fraction = 0.3\n[[stages]]\narea_fraction = 1.0\ndisreef_time = 1e9",
         "disreef_time"),
    ],
)  # fmt: skip
def test_reefing_times_and_areas_have_an_envelope(tmp_path, reefing, expected):
    path = tmp_path / "r.toml"
    path.write_text(reefing + "\n")
    refused(
        run_cli("inflate", MC4, "--speed", "70", "--altitude", "1000", "--reefing", path), expected
    )


def test_a_force_signature_of_tiny_tau_is_refused(tmp_path):
    (tmp_path / "cf.csv").write_text("tau,CF\n0,0\n1e-30,1.5\n1e-30,1.0\n")
    path = tmp_path / "r.toml"
    path.write_text('force_coefficient_table = "cf.csv"\n[[stages]]\narea_fraction = 1.0\n')
    refused(
        run_cli("inflate", MC4, "--speed", "70", "--altitude", "1000", "--reefing", path), "tau"
    )


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (["sweep", STANDARD, "--wing-loading", "1e30"], "--wing-loading"),
        (["sweep", STANDARD, "--wing-loading", "5", "--ld", "1e-9"], "--ld"),
        (["sweep", STANDARD, "--area", "1e-30"], "--area"),
        (["sweep", STANDARD, "--area", "10,100", "--lines-per-area", "1e30"], "--lines-per-area"),
    ],
)
def test_sweeps_keep_to_the_envelope(args, expected):
    refused(run_cli(*args), expected)


def test_floating_point_warnings_do_not_leak_and_others_take_one_line(capsys):
    import warnings

    import typer

    from ramair.cli.common import reported

    with pytest.raises(typer.Exit) as stop, reported():
        warnings.warn("a library says something", UserWarning, stacklevel=1)
        np.log(np.zeros(1))  # RuntimeWarning: divide by zero — not shown
        raise ValueError("boom")
    assert stop.value.exit_code == 3
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines[0] == "ramair: warning: UserWarning: a library says something"
    assert lines[-1].startswith("ramair: error: internal error") and "boom" in lines[-1]
    assert len(lines) == 2 and "divide by zero" not in " ".join(lines)


def test_huge_airfoil_coordinates_and_table_values_are_refused(tmp_path):
    pts = _clarky_points()
    path = tmp_path / "huge.dat"
    path.write_text("huge\n" + "\n".join(f"{x * 1e300:.6e} {y * 1e300:.6e}" for x, y in pts))
    refused(run_cli("section", path), "finite numbers within")
    rows = _table_rows()
    rows[0] = (*rows[0][:2], 1e300, *rows[0][3:])
    refused(run_cli("modes", _write_table(tmp_path, rows)), "canopy.table", "line 2", "±10")


# --- found in review ------------------------------------------------------------------------
def test_a_non_finite_step_is_refused_and_no_csv_of_nan_is_left(tmp_path):
    out = tmp_path / "p.csv"
    refused(run_cli("polar", SMALL, "--alpha-step-deg", "inf", "--csv", out), "--alpha-step-deg")
    assert not out.exists()


def test_outputs_never_overwrite_the_files_a_system_or_scenario_names(tmp_path):
    path = _write_table(tmp_path, _table_rows())
    table = tmp_path / "wing.csv"
    before = table.read_text()
    refused(run_cli("glide", path, "--csv", table), "--csv", "input of this run")
    assert table.read_text() == before
    scenario = tmp_path / "run.csv"  # a scenario whose CSV would land on itself
    scenario.write_text(f'system = "{path}"\nduration = 1.0\n')
    refused(run_cli("simulate", scenario, "--out", tmp_path), "--out", "input of this run")
    assert scenario.read_text().startswith("system =")
    (tmp_path / "o" / "flare.csv").mkdir(parents=True)
    flare = tmp_path / "flare.toml"
    flare.write_text(f'system = "{SMALL}"\nduration = 1.0\n')
    refused(run_cli("simulate", flare, "--out", tmp_path / "o"), "--out", "not a file")


def test_a_broken_link_as_the_output_folder_is_refused_up_front(tmp_path):
    link = tmp_path / "dl"
    link.symlink_to(tmp_path / "nowhere")
    refused(run_cli("simulate", FLARE, "--out", link), "--out", "broken")
    refused(run_cli("reproduce", "--out", link), "--out", "broken")


def test_the_report_keeps_the_limits_of_inflate(tmp_path):
    out = tmp_path / "r.html"
    args = ("report", SMALL, "-o", out, "--deploy-altitude", "1000")
    refused(run_cli(*args, "--deploy-speed", "1e6"), "--deploy-speed", "250")
    refused(run_cli("report", SMALL, "-o", out, "--reefing", ARS_REEFING), "--reefing")
    assert not out.exists()


@pytest.mark.parametrize(
    ("extra", "option"),
    [
        (["--area", "20,40", "--ld", "3"], "--ld"),
        (["--area", "20,40", "--altitude", "400"], "--altitude"),
        (["--wing-loading", "5", "--inlet", "0.1"], "--inlet"),
        (["--aspect-ratio", "2,3", "--length-ratio", "0.6", "--lines-per-area", "1"], "--lines"),
    ],
)
def test_sweep_options_of_another_kind_are_refused_not_ignored(extra, option):
    refused(run_cli("sweep", STANDARD, *extra), option, "applies only")


def test_the_ends_of_an_allowed_range_are_allowed():
    assert run_cli("trim", STANDARD, "--rigging-deg", "45", "--json").exit_code in (0, 1)
    assert run_cli("section", "clarky", "--thickness", "0.6", "--json").exit_code == 0


def test_a_glide_beyond_the_stall_warns():
    result = run_cli("glide", STANDARD, "--alpha-deg", "30")
    assert result.exit_code == 0 and "beyond the stall" in result.stderr


def test_a_brake_sweep_into_a_strong_wind_warns_once():
    result = run_cli("brakes", STANDARD, "--headwind", "100")
    assert result.exit_code == 0
    lines = [ln for ln in result.stderr.splitlines() if "no penetration" in ln]
    assert lines == [
        "ramair: warning: no penetration into the 100 m/s head wind at brakes 0° to 90°: "
        "the system drifts back"
    ]


def test_a_scenario_column_named_twice_is_refused(tmp_path):
    path = tmp_path / "twice.toml"
    path.write_text(f'system = "{SMALL}"\nduration = 1.0\noutputs = ["t", "t"]\n')
    refused(run_cli("simulate", path, "--out", tmp_path / "o"), "outputs", "twice")


def test_typer_exits_pass_through_the_contract_untouched():
    import typer

    from ramair.cli.common import reported

    with pytest.raises(typer.Exit) as stop, reported():
        raise typer.Exit(0)
    assert stop.value.exit_code == 0
