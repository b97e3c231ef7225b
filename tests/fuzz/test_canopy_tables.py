"""Measured canopy tables (CSV, canopy.table in a system file): broken grids and cells."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz import strategies as s
from tests.fuzz.contract import check, examples


@settings(max_examples=examples(25))
@given(table=s.canopy_table_csv(), data=st.data())
def test_canopy_table(table, data):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "t.csv").write_text(table, encoding="utf-8")
        system = folder / "system.toml"
        base = data.draw(st.sampled_from(["standard-300m2", "small-36m2"]), label="base")
        system.write_text(s.dump_toml(s.table_system_doc(base)), encoding="utf-8")
        check(data.draw(s.system_command(system, folder, s.TABLE_COMMANDS), label="args"), folder)


@settings(max_examples=examples(2, 20))
@given(data=st.data())
def test_canopy_table_with_a_bom_is_accepted(data):
    """A valid table whose first bytes are a UTF-8 BOM (as spreadsheets export it)."""
    rows = ["alpha_deg,brake_deg,CL,CD,Cm"]
    for a in range(-8, 31, 2):
        for d in (0, 45, 90):
            cl, cd, cm = s._coefficients(a, d)
            rows.append(f"{a},{d},{cl:.6g},{cd:.6g},{cm:.6g}")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "t.csv").write_bytes(b"\xef\xbb\xbf" + ("\n".join(rows) + "\n").encode())
        system = folder / "system.toml"
        system.write_text(s.dump_toml(s.table_system_doc()), encoding="utf-8")
        commands = [c for c in s.TABLE_COMMANDS if c[0] in ("glide", "trim")]
        outcome = check(data.draw(s.system_command(system, folder, commands)), folder)
        assert outcome.exit_code == 0, "a valid table with a BOM failed\n" + outcome.describe()
