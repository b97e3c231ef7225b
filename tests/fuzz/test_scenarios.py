"""Scenario files for `ramair simulate`: mutated short flights, and absurd lengths that
must be refused at once."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz import strategies as s
from tests.fuzz.contract import check, examples


def _simulate(doc_text: str | bytes, folder: Path, json_out: bool) -> list[str]:
    path = folder / "scenario.toml"
    if isinstance(doc_text, bytes):
        path.write_bytes(doc_text)
    else:
        path.write_text(doc_text, encoding="utf-8")
    args = ["simulate", str(path), "--out", str(folder / "out")]
    return [*args, "--json"] if json_out else args


@settings(max_examples=examples(6, 150))
@given(doc=s.scenario_docs(), json_out=st.booleans())
def test_mutated_scenario(doc, json_out):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        check(_simulate(s.dump_toml(doc), folder, json_out), folder)


@settings(max_examples=examples(6, 100))
@given(doc=s.huge_scenario_docs(), json_out=st.booleans())
def test_absurd_duration_or_step_is_refused(doc, json_out):
    """Over 1e11 steps (duration 1e12 s, dt 1e-12 s): refused with exit 2, not run."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        outcome = check(_simulate(s.dump_toml(doc), folder, json_out), folder)
        assert outcome.exit_code == 2, "an absurd run was not refused\n" + outcome.describe()


@settings(max_examples=examples(4, 60))
@given(data=st.data(), json_out=st.booleans())
def test_corrupted_scenario(data, json_out):
    valid = s.dump_toml(s.base_scenario("small-36m2", 1.0, 0.05)).encode()
    raw = data.draw(s.corrupted_bytes(valid), label="raw")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        check(_simulate(raw, folder, json_out), folder)


@settings(max_examples=examples(1, 10))
@given(json_out=st.booleans())
def test_scenario_with_a_bom_is_accepted(json_out):
    text = s.dump_toml(s.base_scenario("small-36m2", 1.0, 0.05))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        outcome = check(_simulate(b"\xef\xbb\xbf" + text.encode(), folder, json_out), folder)
        assert outcome.exit_code == 0, "a valid file with a BOM failed\n" + outcome.describe()
