"""Reefing schedules (TOML) and their tau,CF force tables for `ramair inflate`."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz import strategies as s
from tests.fuzz.contract import EXAMPLES, check, examples

SYSTEM = EXAMPLES / "mc4-370ft2.toml"


def _inflate(reefing: Path, folder: Path, data) -> list[str]:
    args = ["inflate", str(SYSTEM), "--speed", "72", "--altitude", "1000", "--reefing", reefing]
    if data.draw(st.booleans(), label="cf"):
        args += ["--method", "cf"]
    if data.draw(st.booleans(), label="json"):
        args.append("--json")
    if data.draw(st.booleans(), label="csv"):
        args += ["--csv", str(folder / "out.csv")]
    return [str(a) for a in args]


@settings(max_examples=examples(25))
@given(reefing=s.reefing_docs(), data=st.data())
def test_mutated_reefing(reefing, data):
    doc, table = reefing
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "reefing.toml"
        path.write_text(s.dump_toml(doc), encoding="utf-8")
        if table is not None:
            (folder / "cf.csv").write_text(table, encoding="utf-8")
        check(_inflate(path, folder, data), folder)


@settings(max_examples=examples(10, 200))
@given(name=st.sampled_from(s.REEFING_EXAMPLES), data=st.data())
def test_corrupted_reefing(name, data):
    valid = (EXAMPLES / "inflation" / f"{name}.toml").read_bytes()
    raw = data.draw(s.corrupted_bytes(valid), label="raw")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "reefing.toml"
        path.write_bytes(raw)
        check(_inflate(path, folder, data), folder)


@settings(max_examples=examples(3, 30))
@given(name=st.sampled_from(s.REEFING_EXAMPLES), table=st.booleans(), data=st.data())
def test_reefing_and_force_table_with_a_bom_are_accepted(name, table, data):
    """A BOM on the schedule, and on its force table if it has one, must be accepted."""
    bom = b"\xef\xbb\xbf"
    doc = s.reefing_doc(name)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if table:
            doc["force_coefficient_table"] = "cf.csv"
            (folder / "cf.csv").write_bytes(bom + b"tau,CF\n0,0\n2,1.2\n4,1.5\n4,1.0\n")
        path = folder / "reefing.toml"
        path.write_bytes(bom + s.dump_toml(doc).encode())
        outcome = check(_inflate(path, folder, data), folder)
        assert outcome.exit_code == 0, "valid files with a BOM failed\n" + outcome.describe()
