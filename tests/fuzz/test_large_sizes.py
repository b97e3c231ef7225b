"""Sizes in the band that is allocatable but huge: millions to billions of steps, points or
panels, and inflation times so short the opening takes billions of steps.

Such a run must be refused (exit 2) or finish within the time limit; it may not run for
minutes or exhaust memory. Each runs in a fresh interpreter (contract.run_isolated) under a
memory limit, since compiled loops cannot be interrupted in-process.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import Phase, given, note, settings
from hypothesis import strategies as st

from tests.fuzz import strategies as s
from tests.fuzz.contract import EXAMPLES, check, examples

SMALL = str(EXAMPLES / "small-36m2.toml")
MC4 = str(EXAMPLES / "mc4-370ft2.toml")
ARS = str(EXAMPLES / "ars-334m2.toml")
MILLIONS = st.sampled_from([10**6, 10**7, 10**8, 10**9, 10**10, 10**11])


@st.composite
def big_runs(draw, folder: Path) -> list[str]:
    kind = draw(
        st.sampled_from(
            [
                "simulate",
                "inflate-tiny-time",
                "inflate-tiny-area",
                "inflate-fast",
                "brakes",
                "polar",
                "sweep",
                "inflate-steps",
                "section",
            ]
        )
    )
    if kind == "simulate":
        steps = draw(MILLIONS)
        dt = draw(st.sampled_from([0.02, 1e-3, 1e-5]))
        doc = s.base_scenario("small-36m2", steps * dt, dt)
        doc["record_every"] = draw(st.sampled_from([1, 1000, 10**6]))
        path = folder / "scenario.toml"
        path.write_text(s.dump_toml(doc), encoding="utf-8")
        note(f"scenario: duration {doc['duration']:g} s, dt {dt:g} s, every {doc['record_every']}")
        return ["simulate", str(path), "--out", str(folder / "out")]
    if kind == "inflate-tiny-time":
        doc = s.reefing_doc("ars-drop-test-10")
        key = draw(st.sampled_from(["tau0", "inflation_time"]))
        stage = draw(st.integers(0, 2))
        doc["stages"][stage][key] = draw(s.TINY_TIMES)
        note(f"stages[{stage + 1}].{key} = {doc['stages'][stage][key]!r}")
        path = folder / "reefing.toml"
        path.write_text(s.dump_toml(doc), encoding="utf-8")
        speed = "78"
        return ["inflate", ARS, "--speed", speed, "--altitude", "3000", "--reefing", str(path)]
    if kind == "inflate-tiny-area":
        doc = s.reefing_doc("ars-drop-test-10")
        stage = draw(st.integers(0, 1))
        doc["stages"][stage]["area_fraction"] = draw(st.sampled_from([1e-12, 1e-300, 1e-6, 1e-4]))
        note(f"stages[{stage + 1}].area_fraction = {doc['stages'][stage]['area_fraction']!r}")
        path = folder / "reefing.toml"
        path.write_text(s.dump_toml(doc), encoding="utf-8")
        return ["inflate", ARS, "--speed", "78", "--altitude", "3000", "--reefing", str(path)]
    if kind == "inflate-fast":
        speed = draw(st.sampled_from(["1e4", "1e6", "1e9", "1e12", "1e300"]))
        reefing = str(EXAMPLES / "inflation" / "ars-drop-test-10.toml")
        return ["inflate", ARS, "--speed", speed, "--altitude", "3000", "--reefing", reefing]
    if kind == "brakes":
        return ["brakes", SMALL, "--steps", str(draw(MILLIONS))]
    if kind == "polar":
        step = draw(st.sampled_from(["1e-4", "1e-6", "1e-8"]))
        return ["polar", SMALL, "--alpha-step-deg", step]
    if kind == "sweep":
        option = draw(st.sampled_from(["--area", "--wing-loading"]))
        return ["sweep", SMALL, option, f"10:100:{draw(MILLIONS)}"]
    if kind == "inflate-steps":
        return [
            "inflate",
            MC4,
            "--speed",
            "72",
            "--altitude",
            "1000",
            "--steps",
            str(draw(MILLIONS)),
        ]
    return ["section", "clarky", "--panels", str(draw(MILLIONS))]


# No shrinking: each example costs a fresh interpreter, and a slow run is slow as found.
@settings(max_examples=examples(3, 60), phases=[Phase.explicit, Phase.generate])
@given(data=st.data(), json_out=st.booleans())
def test_huge_but_allocatable_sizes(data, json_out):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        args = data.draw(big_runs(folder), label="args")
        check([*args, *(["--json"] if json_out else [])], folder, isolated=True)
