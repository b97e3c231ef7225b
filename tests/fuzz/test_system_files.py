"""System files (TOML) mutated field by field or byte by byte, read by every command."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from tests.fuzz import strategies as s
from tests.fuzz.contract import check, examples


@settings(max_examples=examples(30))
@given(doc=s.system_docs(), data=st.data())
def test_mutated_system_file(doc, data):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "system.toml"
        path.write_text(s.dump_toml(doc), encoding="utf-8")
        check(data.draw(s.system_command(path, folder), label="args"), folder)


@settings(max_examples=examples(20))
@given(name=st.sampled_from(s.SYSTEM_EXAMPLES), data=st.data())
def test_corrupted_system_file(name, data):
    valid = s.system_path(name).read_bytes()
    raw = data.draw(s.corrupted_bytes(valid), label="raw")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "system.toml"
        path.write_bytes(raw)
        check(data.draw(s.system_command(path, folder), label="args"), folder)


@settings(max_examples=examples(8, 60))
@given(name=st.sampled_from(s.SYSTEM_EXAMPLES), data=st.data())
def test_system_file_with_a_bom_is_accepted(name, data):
    """A UTF-8 byte-order mark (as Windows editors write) must not stop a valid file."""
    valid = s.system_path(name).read_bytes()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        path = folder / "system.toml"
        path.write_bytes(b"\xef\xbb\xbf" + valid)
        commands = [c for c in s.SYSTEM_COMMANDS if c[0] in ("system", "glide", "breakdown")]
        outcome = check(data.draw(s.system_command(path, folder, commands), label="args"), folder)
        assert outcome.exit_code == 0, "a valid file with a BOM failed\n" + outcome.describe()
