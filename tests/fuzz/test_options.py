"""Option values of every analysis command: numbers in and out of range, non-finite, huge,
and text that is not a number at all."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tests.fuzz import strategies as s
from tests.fuzz.contract import EXAMPLES, check, examples

SMALL = EXAMPLES / "small-36m2.toml"
STANDARD = EXAMPLES / "standard-300m2.toml"
MC4 = EXAMPLES / "mc4-370ft2.toml"

CL = s.float_text(0.05, 1.5)
ALTITUDE = s.float_text(0.0, 20000.0)
BRAKES = s.float_text(0.0, 120.0)
HEADWIND = s.float_text(-30.0, 30.0)

#: command → (systems, {option: strategy}, options always given, takes --csv, takes --plot)
COMMANDS = {
    "glide": (
        [SMALL, STANDARD],
        {"--cl": CL, "--alpha-deg": s.float_text(-10.0, 40.0), "--altitude": ALTITUDE},
        (),
        True,
        False,
    ),
    "polar": (
        [SMALL, STANDARD],
        {
            "--alpha-min-deg": s.float_text(-30.0, 30.0),
            "--alpha-max-deg": s.float_text(-30.0, 60.0),
            "--alpha-step-deg": s.float_text(0.5, 10.0),
            "--wing-alone": st.just(None),
        },
        (),
        True,
        False,
    ),
    "breakdown": ([SMALL, STANDARD], {"--cl": CL}, (), True, False),
    "trim": (
        [SMALL, STANDARD],
        {
            "--brakes-deg": BRAKES,
            "--headwind": HEADWIND,
            "--altitude": ALTITUDE,
            "--rigging-deg": s.float_text(-45.0, 45.0),
        },
        (),
        True,
        True,
    ),
    "rig": (
        [SMALL, STANDARD],
        {"--cl": CL, "--brakes-deg": BRAKES, "--altitude": ALTITUDE},
        (),
        True,
        False,
    ),
    "brakes": (
        [SMALL],
        {"--steps": s.int_text(2, 6), "--headwind": HEADWIND, "--altitude": ALTITUDE},
        ("--steps",),
        True,
        True,
    ),
    "turn": (
        [SMALL, STANDARD],
        {
            "--asym-deg": s.float_text(-90.0, 90.0),
            "--altitude": ALTITUDE,
            "--model": st.sampled_from(["eq19", "6dof", "eq19", "9dof", "", "lifting-line"]),
        },
        ("--asym-deg",),
        False,
        False,
    ),
    "modes": (
        [SMALL],
        {
            "--brakes-deg": BRAKES,
            "--altitude": ALTITUDE,
            "--model": st.sampled_from(["6dof", "9dof", "", "rigid"]),
        },
        (),
        False,
        False,
    ),
    "inflate": (
        [MC4],
        {
            "--speed": s.float_text(5.0, 150.0),
            "--altitude": s.float_text(1.0, 20000.0),
            "--ground": s.float_text(-1500.0, 7000.0),
            "--angle-deg": s.float_text(-90.0, 90.0),
            "--steps": s.int_text(8, 300),
            "--method": st.one_of(st.sampled_from(["cf", "added-mass"]), s.junk_text),
            "--free": st.just(None),
        },
        ("--speed", "--altitude"),
        True,
        True,
    ),
}
SECTION_NAMES = ["clarky", "ls417", "naca4412", "naca0012", "NACA 2412", "clark-y", "naca12"]
SECTION_OPTIONS = {
    "--thickness": s.float_text(0.01, 0.6),
    "--inlet": s.float_text(0.0, 0.5),
    "--cut-angle-deg": s.float_text(-70.0, 70.0),
    "--panels": s.int_text(20, 100),
}
SWEEP_MODES = {
    "grid": {
        "--aspect-ratio": s.values_text(0.5, 6.0),
        "--length-ratio": s.values_text(0.2, 2.0),
    },
    "area": {
        "--area": s.values_text(1.0, 1000.0),
        "--inlet": s.float_text(0.0, 0.5),
        "--lines-per-area": s.float_text(0.1, 3.0),
    },
    "wing-loading": {
        "--wing-loading": s.values_text(1.0, 30.0),
        "--ld": s.values_text(0.5, 6.0),
        "--altitude": ALTITUDE,
    },
}


def _number(text: str, default: float) -> float:
    try:
        return float(text)
    except ValueError:
        return default


def _polar_points(options: dict) -> float:
    """How many angles a polar would compute (math.inf if not finite)."""
    lo = _number(options.get("--alpha-min-deg", "-6"), -6.0)
    hi = _number(options.get("--alpha-max-deg", "20"), 20.0)
    step = _number(options.get("--alpha-step-deg", "1"), 1.0)
    with_nan = not all(math.isfinite(v) for v in (lo, hi, step))
    if with_nan or step <= 0 or hi < lo:
        return 0.0
    try:
        return (hi - lo) / step
    except OverflowError:
        return math.inf


def _outputs(data, folder: Path, takes_csv: bool, takes_plot: bool) -> list[str]:
    args = []
    if data.draw(st.booleans(), label="json"):
        args.append("--json")
    if takes_csv and data.draw(st.integers(0, 2), label="csv") == 0:
        where = data.draw(st.sampled_from(["out.csv", "missing/out.csv"]), label="csv path")
        args += ["--csv", str(folder / where)]
    if takes_plot and data.draw(st.integers(0, 7), label="plot") == 0:
        args += ["--plot", str(folder / "out.png")]
    return args


def _options(data, spec: dict, always=()) -> dict:
    names = data.draw(st.sets(st.sampled_from(sorted(spec)), max_size=3), label="options")
    return {name: data.draw(spec[name], label=name) for name in sorted({*names, *always})}


def _flatten(options: dict) -> list[str]:
    args = []
    for name, value in options.items():
        args += [name] if value is None else [name, value]
    return args


@pytest.mark.parametrize("command", sorted(COMMANDS))
@settings(max_examples=examples(12))
@given(data=st.data())
def test_command_options(command, data):
    systems, spec, always, takes_csv, takes_plot = COMMANDS[command]
    options = _options(data, spec, always)
    if command == "polar":
        # a few thousand angles or an unallocatable number: not the band in between
        n = _polar_points(options)
        assume(n <= 2000 or n >= 1e12)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        system = data.draw(st.sampled_from(systems), label="system")
        args = [command, str(system), *_flatten(options)]
        check([*args, *_outputs(data, folder, takes_csv, takes_plot)], folder)


@settings(max_examples=examples(15))
@given(data=st.data())
def test_sweep_options(data):
    mode = data.draw(st.sampled_from(sorted(SWEEP_MODES)), label="mode")
    options = _options(data, SWEEP_MODES[mode], always=list(SWEEP_MODES[mode])[:1])
    if data.draw(st.integers(0, 3), label="mixed") == 0:  # options of another mode, --cl
        other = {k: v for m, o in SWEEP_MODES.items() for k, v in o.items() if m != mode}
        options |= _options(data, {**other, "--cl": CL})
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        args = ["sweep", str(SMALL), *_flatten(options)]
        check([*args, *_outputs(data, folder, True, False)], folder)


@settings(max_examples=examples(12))
@given(data=st.data())
def test_section_options(data):
    name = data.draw(st.sampled_from(SECTION_NAMES) | s.junk_text, label="name")
    options = _options(data, SECTION_OPTIONS)
    options.setdefault("--panels", "60")  # the default 200 is slower than needed here
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        args = ["section", name, *_flatten(options)]
        check([*args, *_outputs(data, folder, True, True)], folder)


@settings(max_examples=examples(2, 40))
@given(data=st.data())
def test_report_options(data):
    """`report` is slow (seconds a run), so few examples: mostly bad deployment and head-wind
    values."""
    spec = {
        "--altitude": s.float_text(0.0, 5000.0),
        "--deploy-speed": s.float_text(5.0, 100.0),
        "--deploy-altitude": s.float_text(1.0, 5000.0),
        "--deploy-angle-deg": s.float_text(-90.0, 90.0),
        "--headwind": HEADWIND,
        "--reefing": st.sampled_from(
            [str(EXAMPLES / "inflation" / "mc4-slider.toml"), "missing.toml", ""]
        ),
        "--mission": st.sampled_from(
            [
                str(EXAMPLES / "missions" / "standard-25000ft.toml"),
                str(EXAMPLES / "missions" / "standard-35000ft-20km.toml"),
                str(EXAMPLES / "inflation" / "mc4-slider.toml"),  # not a mission
                "missing.toml",
                "",
            ]
        ),
    }
    options = _options(data, spec, always=["--deploy-speed"])
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        where = data.draw(st.sampled_from(["report.html", "missing/report.html"]), label="-o")
        check(["report", str(SMALL), *_flatten(options), "-o", str(folder / where)], folder)


@settings(max_examples=examples(6, 30))
@given(data=st.data())
def test_warm_up_options(data):
    """`warm-up --examples`: folders that are not ramair's examples (missing, empty, a file,
    junk text) end in one line and exit 2."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "a-file.toml").write_text("x = 1\n")
        where = data.draw(
            st.sampled_from([str(folder), str(folder / "missing"), str(folder / "a-file.toml")])
            | s.junk_text,
            label="examples",
        )
        args = ["warm-up", "--examples", where]
        if data.draw(st.booleans(), label="json"):
            args.append("--json")
        check(args, folder)
