"""Hypothesis strategies for ramair's inputs: system, scenario and reefing files, canopy
tables, airfoil `.dat` files and command-line option values.

Files start from the shipped examples and are mutated: a field replaced by a value of any
TOML type (non-finite, huge, tiny, negative, Rich markup, unicode, lists, tables), a field
deleted, an unknown key added; or the text itself cut short or corrupted.

Sizes are kept out of the band where the current code would allocate gigabytes or loop in
compiled code for minutes (which no in-process time limit can interrupt): counts are small
(a few points) or absurd (>= 1e12, which must be refused and cannot even be allocated).
The dangerous middle band is exercised only by the tests that run in a separate process.
"""

from __future__ import annotations

import copy
import math
import tomllib
from functools import cache
from pathlib import Path

import tomli_w
from hypothesis import strategies as st

from ramair.dynamics.scenario import TOP_KEYS as SCENARIO_TOP_KEYS
from tests.fuzz.contract import EXAMPLES, NONFINITE

# --- scalars -----------------------------------------------------------------------------
NAN, INF = float("nan"), float("inf")
SPECIAL_FLOATS = [
    0.0,
    -0.0,
    -1.0,
    1e-300,
    -1e-300,
    5e-324,
    1e-12,
    1e20,
    -1e20,
    1e308,
    -1e308,
    1.7976931348623157e308,
    NAN,
    INF,
    -INF,
]
HUGE_INTS = [2**31, 2**53 + 1, 2**63 - 1, -(2**63), 2**64, 10**12, -(10**12), 10**30]
MARKUP_TEXT = [
    "[bold]x[/]",
    "[/]",
    "[/bold]",
    "[red",
    "[link=http://x]y[/link]",
    ":smile:",
    ":parachute_emoji:",
    "\x1b[31mred",
    "é ü 中文 🪂",
    "",
    " ",
    "\t",
    "a\nb",
    "\u2028",
    "\x00",
    "%s %d {0} {}",
    "../../etc/passwd",
    "C:\\temp\\x",
    "'\"",
    "1.0",
    "-3",
    "true",
]

any_floats = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(SPECIAL_FLOATS),
)
any_ints = st.one_of(st.integers(-(10**6), 10**6), st.sampled_from(HUGE_INTS))


def _no_nonfinite_words(text: str) -> bool:
    # a name like "nan" shown in a table would look like a non-finite result
    return not NONFINITE.search(text)


texts = st.one_of(st.text(max_size=24), st.sampled_from(MARKUP_TEXT)).filter(_no_nonfinite_words)
scalars = st.one_of(any_floats, any_ints, st.booleans(), texts)
key_names = st.one_of(
    st.sampled_from(["wingspan", "Area", "area ", "unknown", "x", "[/]", "名前"]),
    st.text(min_size=1, max_size=10).filter(_no_nonfinite_words),
)
any_values = st.one_of(
    scalars,
    st.lists(scalars, max_size=4),
    st.dictionaries(key_names, scalars, max_size=3),
)

FACTORS = [-1.0, 0.0, 1e-9, 0.01, 0.3, 0.9, 1.1, 3.0, 10.0, 1e3, 1e9]


def near(original):
    """Values close to `original` (of its type), to get past validation into the analyses."""
    if isinstance(original, bool):
        return st.just(not original)
    if isinstance(original, int):
        return st.one_of(
            st.integers(-2 * abs(original) - 2, 2 * abs(original) + 2),
            st.sampled_from(FACTORS).map(lambda f: original * f),
        )
    if isinstance(original, float):
        return st.one_of(
            st.sampled_from(FACTORS).map(lambda f: original * f),
            st.floats(-3.0, 3.0).map(lambda d: original + d * (abs(original) + 0.1)),
        )
    if isinstance(original, str):
        return texts
    return any_values


def value_for(original):
    """A replacement for a field whose current value is `original` (None: absent)."""
    if original is None:
        return any_values
    return st.one_of(near(original), near(original), near(original), any_values)


# --- number text for options -----------------------------------------------------------
SPECIAL_NUMBER_TEXT = [
    "nan",
    "NaN",
    "-nan",
    "inf",
    "-inf",
    "Infinity",
    "-Infinity",
    "1e308",
    "-1e308",
    "1e309",
    "1e-300",
    "-1e-300",
    "5e-324",
    "-0",
    "0",
    "0.0",
    "1_000",
    "0x10",
    " 1",
    "1,5",
    "",
    "--",
    "-",
    "1e",
    "١٢",  # Arabic-Indic digits: float() takes them
    "½",
]
junk_text = st.one_of(
    st.text(max_size=12),
    st.sampled_from(["a:b:c", "1:2", "1:2:3:4", "x", "--json", "[/]", ":smile:", "🪂"]),
)


def float_text(low: float, high: float):
    """Option text for a float: mostly in [low, high], often special, sometimes junk."""
    plausible = st.floats(low, high).map(lambda x: f"{x:.6g}")
    wild = any_floats.map(repr)
    return st.one_of(
        plausible,
        plausible,
        plausible,
        wild,
        st.sampled_from(SPECIAL_NUMBER_TEXT),
        st.sampled_from(HUGE_INTS).map(str),
        junk_text,
    )


def int_text(low: int, high: int):
    """Option text for a whole number: in [low, high], absurdly large, invalid or junk.

    Never between `high` and 1e12: a count that large but allocatable is the dangerous band.
    """
    return st.one_of(
        st.integers(low, high).map(str),
        st.integers(low, high).map(str),
        st.integers(-5, low - 1).map(str) if low > -5 else st.just("-1"),
        st.sampled_from([10**12, 2**63 - 1, 2**63, 2**64, 10**30, -(10**12)]).map(str),
        st.sampled_from(["2.5", "1e3", "nan", "inf", "", "0x10", "1_0", "٣"]),
        junk_text,
    )


def count_text():
    """The count of a start:stop:count range."""
    return st.one_of(
        st.integers(-2, 5).map(str),
        st.sampled_from(["1e9", "2.5", "nan", "", "x", str(10**12), str(2**64), str(10**30)]),
    )


def values_text(low: float, high: float):
    """A sweep's values: a list 2,2.5,3 or a range start:stop:count, or junk."""
    number = float_text(low, high)
    return st.one_of(
        st.lists(number, min_size=1, max_size=4).map(",".join),
        st.tuples(number, number, count_text()).map(":".join),
        st.sampled_from(["1:2:1e9", "2,nan", "a:b:c", "1:2", ",", "2,,3", "1:1:1", ":::"]),
        junk_text,
    )


# --- TOML documents ----------------------------------------------------------------------
@cache
def _parsed(path: str) -> dict:
    return tomllib.loads(Path(path).read_text(encoding="utf-8"))


def example_doc(path: Path) -> dict:
    """A fresh copy of an example file's TOML as a dict."""
    return copy.deepcopy(_parsed(str(path)))


def dump_toml(doc: dict) -> str:
    return tomli_w.dumps(doc)


def _get(doc, path):
    for key in path:
        if not isinstance(doc, dict) or key not in doc:
            return None
        doc = doc[key]
    return doc


def _table_at(doc: dict, path: tuple, leaf_list: bool = False):
    """The table (or, for a path ending in an index, the list) at `path`, created or
    overwriting what is in the way as needed. Integer path items index arrays of tables."""
    for i, key in enumerate(path):
        want_list = isinstance(path[i + 1], int) if i + 1 < len(path) else leaf_list
        if isinstance(key, int):
            while len(doc) <= key:
                doc.append({})
            if not isinstance(doc[key], dict):
                doc[key] = {}
            doc = doc[key]
        else:
            if not isinstance(doc.get(key), list if want_list else dict):
                doc[key] = [] if want_list else {}
            doc = doc[key]
    return doc


def _leaf_paths(doc, prefix=()) -> list[tuple]:
    paths = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            paths.append((*prefix, k))
            paths.extend(_leaf_paths(v, (*prefix, k)))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            if isinstance(v, dict):
                paths.extend(_leaf_paths(v, (*prefix, i)))
    return paths


def _delete(doc, path):
    parent = doc
    for key in path[:-1]:
        parent = parent[key]
    del parent[path[-1]]


@st.composite
def mutated(
    draw,
    doc: dict,
    schema: dict[tuple, list[str]],
    max_mutations: int = 3,
    protected: frozenset = frozenset(),
) -> dict:
    """`doc` with 1..max_mutations mutations: replace a field (known to `schema`, a map of
    table path to its keys, or already present), delete one, add an unknown key, replace or
    drop a whole table. Fields in `protected` (paths) are never replaced."""
    for _ in range(draw(st.integers(1, max_mutations))):
        op = draw(st.sampled_from(["replace"] * 8 + ["delete", "unknown", "table"]))
        if op == "delete":
            paths = _leaf_paths(doc)
            if paths:
                _delete(doc, draw(st.sampled_from(paths)))
            continue
        table_path = draw(st.sampled_from(sorted(schema, key=str)))
        if op == "table":
            if table_path:  # replace or drop a whole table
                last = table_path[-1]
                parent = _table_at(doc, table_path[:-1], leaf_list=isinstance(last, int))
                replacement = draw(scalars | st.lists(scalars, max_size=3))
                if isinstance(parent, list):
                    if last < len(parent):
                        if draw(st.booleans()):
                            del parent[last]
                        else:
                            parent[last] = replacement
                elif draw(st.booleans()):
                    parent.pop(last, None)
                else:
                    parent[last] = replacement
            continue
        table = _table_at(doc, table_path)
        if op == "unknown":
            table[draw(key_names)] = draw(any_values)
            continue
        keys = sorted(set(schema[table_path]) | set(table))
        keys = [k for k in keys if (*table_path, k) not in protected]
        if keys:
            key = draw(st.sampled_from(keys))
            table[key] = draw(value_for(table.get(key)))
    return doc


# --- system files ------------------------------------------------------------------------
SYSTEM_EXAMPLES = [
    "small-36m2",
    "standard-300m2",
    "basic-36m2",
    "turn-300m2",
    "mc4-370ft2",
    "small-36m2-clarky-section",
]
SYSTEM_SCHEMA: dict[tuple, list[str]] = {
    (): ["name", "canopy", "lines", "payload", "rigging", "brakes", "joint"],
    ("canopy",): [
        "area",
        "aspect_ratio",
        "inlet_height",
        "lift_slope_2d",
        "alpha_zero_lift_deg",
        "mass",
        "cm0",
        "aerodynamic_centre",
        "stall_cl",
        "profile_drag",
        "section",
        "table",
    ],
    ("canopy", "profile_drag"): [
        "airfoil",
        "roughness",
        "inlet_factor",
        "stabiliser_area",
        "stabiliser_flapping",
        "stabiliser_steady_cd",
        "stabiliser_flap_factor",
    ],
    ("canopy", "section"): ["airfoil", "thickness", "inlet", "cut_angle_deg", "panels"],
    ("lines",): [
        "diameter",
        "count",
        "per_area",
        "length_ratio",
        "length",
        "cascade_factor",
        "drag_coefficient",
    ],
    ("payload",): ["mass", "drag_coefficient", "drag_area", "lift_coefficient"],
    ("rigging",): ["angle_deg"],
    ("brakes",): ["chord_fraction", "saturation_deg", "full_drag", "stall_shift", "max_deg"],
    ("joint",): [
        "payload_size",
        "riser_length",
        "riser_spread",
        "roll_stiffness",
        "pitch_stiffness",
        "yaw_stiffness",
        "roll_damping",
        "pitch_damping",
        "yaw_damping",
    ],
}


def system_path(name: str) -> Path:
    return EXAMPLES / f"{name}.toml"


@st.composite
def system_docs(draw, names=tuple(SYSTEM_EXAMPLES)) -> dict:
    """A mutated example system file, as a TOML dict."""
    doc = example_doc(system_path(draw(st.sampled_from(names))))
    doc = draw(mutated(doc, SYSTEM_SCHEMA, max_mutations=2))
    section = _get(doc, ("canopy", "section"))
    panels = section.get("panels") if isinstance(section, dict) else None
    if isinstance(panels, int | float) and not isinstance(panels, bool):
        if 300 < panels <= 2000:
            section["panels"] = 300  # valid but slow to solve; not what this test is about
    return doc


INSERTS = [b"\xff", b"\xfe", b"\x00", b"\x80", b"=", b"[", b"]", b"[[", b'"', b"\n", b"#"]
INSERTS += [b"\xef\xbb\xbf", b"\r", b"\\", b"nan", b"'''", b"=\n=", b"\xc3", b"\t"]


@st.composite
def corrupted_bytes(draw, valid: bytes) -> bytes:
    """`valid` cut short, with bytes inserted or replaced, or replaced by random bytes."""
    kind = draw(st.sampled_from(["truncate", "insert", "replace", "random"]))
    if kind == "random":
        return draw(st.binary(max_size=300))
    at = draw(st.integers(0, len(valid)))
    if kind == "truncate":
        return valid[:at]
    piece = draw(st.sampled_from(INSERTS) | st.binary(min_size=1, max_size=4))
    if kind == "insert":
        return valid[:at] + piece + valid[at:]
    return valid[:at] + piece + valid[at + len(piece) :]


# --- commands that read a system file -------------------------------------------------
#: (command, extra arguments, whether it takes --csv)
SYSTEM_COMMANDS = [
    ("system", [], False),
    ("glide", [], True),
    ("glide", ["--alpha-deg", "4"], True),
    ("polar", ["--alpha-step-deg", "2"], True),
    ("polar", ["--wing-alone", "--alpha-step-deg", "4"], True),
    ("breakdown", [], True),
    ("trim", [], True),
    ("trim", ["--brakes-deg", "60"], True),
    ("rig", [], True),
    ("brakes", ["--steps", "4"], True),
    ("turn", ["--asym-deg", "20"], False),
    ("sweep", ["--area", "20:60:2"], True),
    ("sweep", ["--wing-loading", "4,8"], True),
    ("sweep", ["--aspect-ratio", "2,3", "--length-ratio", "0.6"], True),
    ("modes", [], False),
    ("modes", ["--model", "9dof"], False),
    ("inflate", ["--speed", "40", "--altitude", "1000"], True),
]


@st.composite
def system_command(draw, system_file: Path, folder: Path, commands=tuple(SYSTEM_COMMANDS)):
    """Arguments of a command reading `system_file`, with --json and --csv half the time."""
    name, extra, takes_csv = draw(st.sampled_from(commands))
    args = [name, str(system_file), *extra]
    if draw(st.booleans()):
        args.append("--json")
    if takes_csv and draw(st.booleans()):
        args += ["--csv", str(folder / "out.csv")]
    return args


# --- scenario files ----------------------------------------------------------------------
SCENARIO_SCHEMA: dict[tuple, list[str]] = {
    (): sorted(SCENARIO_TOP_KEYS),
    ("initial",): ["brakes_deg", "heading_deg"],
    ("controls", 0): ["start", "duration", "to_deg", "side"],
    ("gusts", 0): ["kind", "start", "duration", "velocity", "rise"],
    ("wind",): ["altitude", "speed", "direction_from_deg"],
}
SCENARIO_TIMES = frozenset({("duration",), ("dt",), ("record_every",)})
SCENARIO_SYSTEMS = ["small-36m2", "standard-300m2", "turn-300m2"]


def base_scenario(system: str, duration: float, dt: float) -> dict:
    return {
        "name": "fuzz",
        "system": str(system_path(system)),
        "altitude": 400.0,
        "duration": duration,
        "dt": dt,
        "record_every": 1,
        "outputs": ["t", "x", "h", "u", "w", "theta_deg"],
        "initial": {"brakes_deg": 0.0, "heading_deg": 0.0},
        "controls": [
            {"start": 0.5, "duration": 0.5, "to_deg": 90.0, "side": "both"},
            {"start": 1.0, "duration": 0.2, "to_deg": 20.0, "side": "left"},
        ],
        "gusts": [{"kind": "step", "start": 0.5, "duration": 1.0, "velocity": [3.0, 0.0, 0.0]}],
        "wind": {
            "altitude": [0.0, 1000.0],
            "speed": [5.0, 8.0],
            "direction_from_deg": [270.0, 280.0],
        },
    }


GUST_VELOCITIES = st.one_of(
    st.lists(any_floats, min_size=3, max_size=3),
    st.lists(st.floats(-30, 30), min_size=0, max_size=5),
    st.lists(scalars, min_size=3, max_size=3),
    st.just([[1.0], [2.0], [3.0]]),
    scalars,
)
WIND_ARRAYS = st.one_of(
    st.lists(st.floats(-100, 5000), min_size=0, max_size=4),
    st.lists(any_floats, min_size=1, max_size=3),
    st.lists(scalars, min_size=1, max_size=3),
    st.just([[0.0, 1.0]]),
    scalars,
)
SHORT_DURATIONS = st.floats(0.05, 5.0)
DTS = st.one_of(st.floats(0.02, 0.5), st.just(0.02), st.just(10.0))
#: Scenario times that must be refused: over a hundred billion steps (or not finite).
HUGE_DURATIONS = st.sampled_from([1e12, 1e15, 1e300, 1.7976931348623157e308])
TINY_DTS = st.sampled_from([1e-12, 1e-15, 1e-300, 5e-324])
NOT_POSITIVE = st.sampled_from([0.0, -0.0, -1.0, -1e308, NAN, INF, -INF])


@st.composite
def scenario_docs(draw) -> dict:
    """A scenario of at most 5 s (at most 250 steps) with other fields mutated."""
    doc = base_scenario(draw(st.sampled_from(SCENARIO_SYSTEMS)), draw(SHORT_DURATIONS), 0.02)
    doc["dt"] = draw(DTS)
    doc["model"] = draw(st.sampled_from(["6dof", "9dof"]))
    if draw(st.booleans()):
        del doc["wind"]
    # duration, dt and record_every only as below: a product of two "near" values could
    # land in the band of steps the compiled integrator would take minutes over
    if draw(st.booleans()):
        doc = draw(mutated(doc, SCENARIO_SCHEMA, max_mutations=2, protected=SCENARIO_TIMES))
    # targeted mutations of the fields the brief names
    for _ in range(draw(st.integers(0, 2))):
        what = draw(
            st.sampled_from(["gust", "wind", "control", "duration", "dt", "record_every", "top"])
        )
        if what == "gust" and doc.get("gusts") and isinstance(doc["gusts"], list):
            gust = doc["gusts"][0]
            if isinstance(gust, dict):
                gust["velocity"] = draw(GUST_VELOCITIES)
        elif what == "wind":
            wind = _table_at(doc, ("wind",))
            wind[draw(st.sampled_from(SCENARIO_SCHEMA[("wind",)]))] = draw(WIND_ARRAYS)
        elif what == "control" and isinstance(doc.get("controls"), list) and doc["controls"]:
            control = doc["controls"][0]
            if isinstance(control, dict):
                key = draw(st.sampled_from(SCENARIO_SCHEMA[("controls", 0)]))
                control[key] = draw(value_for(control.get(key)))
        elif what in ("duration", "dt"):
            doc[what] = draw(NOT_POSITIVE | texts | st.booleans() | st.lists(scalars, max_size=2))
        elif what == "record_every":
            doc[what] = draw(any_ints | any_floats | texts | st.booleans())
        elif what == "top":
            key = draw(st.sampled_from(["name", "altitude", "outputs", "system", "model"]))
            doc[key] = draw(value_for(doc.get(key)))
    return doc


@st.composite
def huge_scenario_docs(draw) -> dict:
    """A valid scenario but for a duration / step that gives >= 1e11 steps."""
    system = draw(st.sampled_from(SCENARIO_SYSTEMS))
    kind = draw(st.sampled_from(["long", "fine", "both"]))
    duration = draw(HUGE_DURATIONS) if kind != "fine" else draw(st.floats(0.1, 5.0))
    dt = draw(TINY_DTS) if kind != "long" else draw(st.floats(0.02, 0.5))
    return base_scenario(system, duration, dt)


# --- reefing files -----------------------------------------------------------------------
REEFING_EXAMPLES = ["ars-drop-test-10", "mc4-slider"]
REEFING_SCHEMA: dict[tuple, list[str]] = {
    (): ["name", "steady_force_coefficient", "force_coefficient_table", "stages"],
    ("stages", 0): [
        "area_fraction",
        "slider",
        "tau0",
        "inflation_time",
        "disreef_time",
        "disreef_speed",
    ],
    ("stages", 1): [
        "area_fraction",
        "slider",
        "tau0",
        "inflation_time",
        "disreef_time",
        "disreef_speed",
    ],
}
# tau0 and inflation_time: not tiny and positive (a tiny inflation time makes the compiled
# kernel take billions of steps; that is for the isolated test).
SAFE_TIME = st.one_of(
    st.floats(0.5, 30.0),
    st.sampled_from([0.0, -1.0, NAN, INF, -INF, 1e308, -1e-300]),
    texts,
    st.booleans(),
    st.lists(scalars, max_size=2),
)
TINY_TIMES = st.sampled_from([1e-300, 5e-324, 1e-9, 1e-6, 1e-4])
#: Stage fields whose tiny positive values shrink a stage's inflation time to nothing.
STAGE_SIZES = ("area_fraction", "tau0", "inflation_time")


def _without_tiny_stages(doc: dict) -> dict:
    """Tiny positive area fractions and inflation times replaced: with them the compiled
    opening takes billions of steps (minutes, uninterruptible in-process); that case is
    test_large_sizes' (run in a child process)."""
    stages = doc.get("stages")
    for stage in stages if isinstance(stages, list) else []:
        for key in STAGE_SIZES if isinstance(stage, dict) else ():
            v = stage.get(key)
            if isinstance(v, int | float) and not isinstance(v, bool) and 0 < v < 0.02:
                stage[key] = 0.02
    return doc


def reefing_doc(name: str) -> dict:
    return example_doc(EXAMPLES / "inflation" / f"{name}.toml")


@st.composite
def force_table_csv(draw) -> str:
    """A tau,CF table: valid (tau from 0 rising, CF >= 0) or broken."""
    n = draw(st.integers(2, 8))
    tau = [0.0]
    for _ in range(n - 1):
        tau.append(tau[-1] + draw(st.floats(0.2, 3.0)))
    cf = [draw(st.floats(0.0, 2.0)) for _ in range(n - 1)] + [draw(st.floats(0.1, 2.0))]
    rows = [[f"{t:.6g}", f"{c:.6g}"] for t, c in zip(tau, cf, strict=True)]
    header = ["tau", "CF"]
    for _ in range(draw(st.integers(0, 2))):
        kind = draw(st.sampled_from(["cell", "drop", "dup", "swap", "header", "extra"]))
        if kind == "cell" and rows:
            i, j = draw(st.integers(0, len(rows) - 1)), draw(st.integers(0, 1))
            rows[i][j] = draw(
                st.sampled_from(["nan", "inf", "-inf", "", "x", "1e308", "-1", "1e-300", " "])
            )
        elif kind == "drop" and rows:
            del rows[draw(st.integers(0, len(rows) - 1))]
        elif kind == "dup" and rows:
            i = draw(st.integers(0, len(rows) - 1))
            rows.insert(i, list(rows[i]))
        elif kind == "swap" and len(rows) > 1:
            rows[0], rows[-1] = rows[-1], rows[0]
        elif kind == "header":
            header = draw(st.sampled_from([["CF", "tau"], ["tau"], ["t", "CF"], ["TAU", "cf"]]))
        elif kind == "extra":
            for r in rows:
                r.append("1")
    lines = [",".join(header), *(",".join(r) for r in rows)]
    return "\n".join(lines) + "\n"


@st.composite
def reefing_docs(draw) -> tuple[dict, str | None]:
    """A mutated reefing schedule, and the text of its force table if it names one."""
    doc = reefing_doc(draw(st.sampled_from(REEFING_EXAMPLES)))
    table = None
    if draw(st.booleans()):
        doc["force_coefficient_table"] = "cf.csv"
        table = draw(force_table_csv())
    for _ in range(draw(st.integers(1, 3))):
        stages = doc.get("stages")
        op = draw(st.sampled_from(["stage", "stage", "stage", "generic", "reorder", "add"]))
        if op == "generic" or not (isinstance(stages, list) and stages):
            doc = draw(mutated(doc, {(): REEFING_SCHEMA[()]}, max_mutations=1))
            continue
        if op == "reorder":
            stages.reverse()
            continue
        if op == "add":
            stages.append({"area_fraction": draw(st.floats(0.0, 1.2))})
            continue
        stage = draw(st.sampled_from(stages))
        if not isinstance(stage, dict):
            continue
        key = draw(st.sampled_from([*REEFING_SCHEMA[("stages", 0)], "unknown"]))
        if key in ("tau0", "inflation_time"):
            stage[key] = draw(SAFE_TIME)
        elif key in ("disreef_time", "disreef_speed"):
            stage[key] = draw(st.floats(0.0, 20.0) | value_for(stage.get(key)))
        elif key == "unknown" and draw(st.booleans()):
            stage.pop(draw(st.sampled_from(sorted(stage))), None) if stage else None
        else:
            stage[key] = draw(value_for(stage.get(key)))
    return _without_tiny_stages(doc), table


# --- canopy tables -------------------------------------------------------------------------
TABLE_COLUMNS = ["alpha_deg", "brake_deg", "CL", "CD", "Cm"]


def _coefficients(alpha: float, brake: float) -> tuple[float, float, float]:
    a = math.radians(alpha + 7.0)
    cl = 3.0 * a - 4.0 * max(0.0, a - math.radians(19.0)) + 0.004 * brake
    cd = 0.12 + 0.5 * a * a + 0.0008 * brake
    cm = -0.1 - 0.2 * a - 0.001 * brake
    return cl, cd, cm


@st.composite
def canopy_table_csv(draw) -> str:
    """A canopy table: a grid of alpha × brake rows, often valid, often broken."""
    alphas = draw(st.lists(st.integers(-12, 40), min_size=1, max_size=8, unique=True).map(sorted))
    brakes = draw(st.lists(st.integers(0, 120), min_size=1, max_size=3, unique=True).map(sorted))
    columns = list(TABLE_COLUMNS)
    if len(brakes) == 1 and draw(st.booleans()):
        columns.remove("brake_deg")
    rows = []
    for a in alphas:
        for d in brakes:
            cl, cd, cm = _coefficients(a, d)
            values = {"alpha_deg": a, "brake_deg": d, "CL": cl, "CD": cd, "Cm": cm}
            rows.append([f"{values[c]:.6g}" for c in columns])
    if draw(st.booleans()):
        order = draw(st.permutations(range(len(columns))))
        columns = [columns[i] for i in order]
        rows = [[r[i] for i in order] for r in rows]
    if draw(st.booleans()):
        rows = draw(st.permutations(rows))
    for _ in range(draw(st.integers(0, 3))):
        kind = draw(
            st.sampled_from(["cell", "cell", "drop_row", "dup_row", "drop_col", "extra", "blank"])
        )
        if kind == "cell" and rows:
            i, j = draw(st.integers(0, len(rows) - 1)), draw(st.integers(0, len(columns) - 1))
            rows[i][j] = draw(
                st.sampled_from(
                    ["nan", "inf", "-inf", "", "x", "1e308", "-1e308", "1e-300", "0", " 2 "]
                )
                | any_floats.map(repr)
            )
        elif kind == "drop_row" and rows:
            del rows[draw(st.integers(0, len(rows) - 1))]
        elif kind == "dup_row" and rows:
            rows.append(list(draw(st.sampled_from(rows))))
        elif kind == "drop_col" and len(columns) > 1:
            j = draw(st.integers(0, len(columns) - 1))
            del columns[j]
            rows = [r[:j] + r[j + 1 :] for r in rows]
        elif kind == "extra":
            columns.append("note")
            rows = [[*r, "x"] for r in rows]
        elif kind == "blank":
            rows.insert(draw(st.integers(0, len(rows))), [])
    lines = [",".join(columns), *(",".join(r) for r in rows)]
    return "\n".join(lines) + "\n"


def table_system_doc(base: str = "standard-300m2") -> dict:
    """An example system whose canopy comes from the table t.csv beside it."""
    doc = example_doc(system_path(base))
    doc["canopy"].pop("cm0", None)
    doc["canopy"]["table"] = "t.csv"
    return doc


TABLE_COMMANDS = [
    ("system", [], False),
    ("glide", [], True),
    ("glide", ["--alpha-deg", "4"], True),
    ("breakdown", [], True),
    ("trim", [], True),
    ("rig", [], True),
    ("brakes", ["--steps", "3"], True),
    ("turn", ["--asym-deg", "20"], False),
    ("modes", [], False),
]


# --- airfoil .dat files --------------------------------------------------------------------
def naca_points(thickness: float, camber: float, n: int) -> list[tuple[float, float]]:
    """Selig-ordered outline of a NACA-like section, n points a surface."""
    xs = [0.5 * (1 - math.cos(math.pi * i / (n - 1))) for i in range(n)]
    p = 0.4

    def yt(x):
        return (
            5
            * thickness
            * (0.2969 * math.sqrt(x) - 0.126 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
        )

    def yc(x):
        return (
            camber / p**2 * (2 * p * x - x * x)
            if x < p
            else camber / (1 - p) ** 2 * (1 - 2 * p + 2 * p * x - x * x)
        )

    upper = [(x, yc(x) + yt(x)) for x in xs]
    lower = [(x, yc(x) - yt(x)) for x in xs]
    return upper[::-1] + lower[1:]


@st.composite
def airfoil_dat(draw) -> str:
    """The text of a Selig .dat file, valid or broken in one or two ways."""
    t = draw(st.floats(0.03, 0.35))
    m = draw(st.floats(0.0, 0.08))
    n = draw(st.integers(4, 40))
    pts = naca_points(t, m, n)
    fmt = draw(st.sampled_from(["{:.6f} {:.6f}", "{:.5e}  {:.5e}", "{:.6f},{:.6f}", "{} {}"]))
    name = draw(st.one_of(st.just("FUZZ SECTION"), texts.map(lambda s: s.replace("\n", " "))))
    lines = [fmt.format(x, y) for x, y in pts]
    for _ in range(draw(st.integers(0, 2))):
        kind = draw(
            st.sampled_from(
                [
                    "reverse",
                    "nan",
                    "few",
                    "three",
                    "text",
                    "dup",
                    "same",
                    "lednicer",
                    "fortran",
                    "scale",
                    "empty",
                    "shuffle",
                ]
            )
        )
        if kind == "reverse":
            lines.reverse()
        elif kind == "nan" and lines:
            i = draw(st.integers(0, len(lines) - 1))
            lines[i] = draw(st.sampled_from(["nan 0.0", "0.5 inf", "1e999 0", "0.5 -1e999"]))
        elif kind == "few":
            lines = lines[: draw(st.integers(0, 5))]
        elif kind == "three" and lines:
            i = draw(st.integers(0, len(lines) - 1))
            lines[i] += " 0.0"
        elif kind == "text" and lines:
            lines.insert(draw(st.integers(0, len(lines))), draw(texts))
        elif kind == "dup" and lines:
            i = draw(st.integers(0, len(lines) - 1))
            lines[i:i] = [lines[i]] * draw(st.integers(1, 3))
        elif kind == "same":
            lines = ["0.5 0.0"] * draw(st.integers(5, 12))
        elif kind == "lednicer":
            up, lo = draw(st.integers(0, 60)), draw(st.integers(0, 60))
            lines.insert(0, f"{up}. {lo}.")
        elif kind == "fortran":
            lines = [line.replace("e", "D") for line in lines]
        elif kind == "scale":
            k = draw(st.sampled_from([0.0, -1.0, 1e-300, 1e300, 1e-12, 1000.0]))
            lines = [fmt.format(x * k, y * k) for x, y in pts]
        elif kind == "empty":
            lines = []
        elif kind == "shuffle" and len(lines) > 2:
            lines = draw(st.permutations(lines))
    text = "\n".join([name, *lines]) + "\n"
    return text
