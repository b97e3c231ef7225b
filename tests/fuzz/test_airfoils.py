"""Airfoil .dat files: `ramair section FILE.dat`, and a system file naming one."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz import strategies as s
from tests.fuzz.contract import check, examples


@settings(max_examples=examples(25))
@given(dat=s.airfoil_dat(), data=st.data())
def test_section_of_a_dat_file(dat, data):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "foil.dat"
        path.write_text(dat, encoding="utf-8")
        args = ["section", str(path), "--panels", str(data.draw(st.integers(20, 80)))]
        if data.draw(st.booleans(), label="inlet"):
            args += ["--inlet", data.draw(st.sampled_from(["0.05", "0.14", "0.3"]))]
        if data.draw(st.booleans(), label="thickness"):
            args += ["--thickness", data.draw(st.sampled_from(["0.12", "0.18", "0.5"]))]
        if data.draw(st.booleans(), label="json"):
            args.append("--json")
        if data.draw(st.booleans(), label="csv"):
            args += ["--csv", str(folder / "out.csv")]
        check(args, folder)


@settings(max_examples=examples(10, 200))
@given(dat=s.airfoil_dat(), data=st.data())
def test_system_naming_a_dat_file(dat, data):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "foil.dat").write_text(dat, encoding="utf-8")
        doc = s.example_doc(s.system_path("small-36m2-clarky-section"))
        doc["canopy"]["section"] = {"airfoil": "foil.dat", "thickness": 0.18, "panels": 60}
        if data.draw(st.booleans(), label="inlet"):
            doc["canopy"]["section"]["inlet"] = 0.14
        system = folder / "system.toml"
        system.write_text(s.dump_toml(doc), encoding="utf-8")
        commands = [c for c in s.SYSTEM_COMMANDS if c[0] in ("system", "glide", "trim")]
        check(data.draw(s.system_command(system, folder, commands), label="args"), folder)


@settings(max_examples=examples(2, 20))
@given(json_out=st.booleans())
def test_dat_file_with_a_bom_is_accepted(json_out):
    lines = ["BOM SECTION", *(f"{x:.6f} {y:.6f}" for x, y in s.naca_points(0.12, 0.04, 30))]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "foil.dat"
        path.write_bytes(b"\xef\xbb\xbf" + ("\n".join(lines) + "\n").encode())
        args = ["section", str(path), "--panels", "60", *(["--json"] if json_out else [])]
        outcome = check(args, folder)
        assert outcome.exit_code == 0, "a valid .dat file with a BOM failed\n" + outcome.describe()
