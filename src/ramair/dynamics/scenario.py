"""Scenario files (TOML): a system, where it starts, what the pilot and the air do, and for
how long. Example (examples/scenarios/flare-small.toml):

    system = "../small-36m2.toml"     # relative to the scenario file
    altitude = 400.0                  # m MSL, the canopy's at the start (ISA)
    ground_elevation_m = 0.0          # m MSL: the run stops when the payload reaches it
    apparent_masses = "barrows"       # or "lissaman-brown"
    model = "6dof"                    # or "9dof": canopy and payload as two bodies
    duration = 40.0                   # s
    dt = 0.02                         # s
    record_every = 5                  # steps between recorded rows
    outputs = ["t", "x", "h", "u", "w", "theta_deg"]   # CSV columns (default: all the model's)
    [initial]
    brakes_deg = 0.0                  # start trimmed at this symmetric deflection
    heading_deg = 0.0
    [[controls]]                      # ramps: move a side (left/right/both) to to_deg
    start = 3.0
    duration = 1.0
    to_deg = 90.0
    side = "both"
    [[gusts]]                         # step or 1-cosine, air velocity north/east/down m/s
    kind = "step"
    start = 3.0
    duration = 22.0
    velocity = [7.5, 0.0, 0.0]
    [wind]                            # steady profile, meteorological (blowing from)
    altitude = [0.0, 1000.0]
    speed = [5.0, 8.0]
    direction_from_deg = [270.0, 280.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ramair.dynamics.history import COLUMNS, TWO_BODY_COLUMNS
from ramair.dynamics.inputs import ControlSchedule, Ramp
from ramair.environment.wind import Gust, WindProfile, from_meteorological
from ramair.errors import InputError, check_keys
from ramair.files import load_toml
from ramair.system import System, load_system

TOP_KEYS = {
    "name",
    "system",
    "altitude",
    "duration",
    "dt",
    "record_every",
    "initial",
    "controls",
    "gusts",
    "wind",
    "outputs",
    "ground_elevation_m",
    "apparent_masses",
    "model",
}


@dataclass(frozen=True)
class Scenario:
    name: str
    system: System
    altitude: float
    duration: float
    dt: float
    record_every: int
    initial_brakes: float
    heading: float
    controls: ControlSchedule
    gusts: tuple[Gust, ...]
    wind: WindProfile
    outputs: tuple[str, ...] = ()  # empty: every column of the model (`columns`)
    source: str = ""
    system_file: str = ""
    ground: float = 0.0  # m MSL: the run stops when the payload reaches it
    apparent_masses: str = "barrows"  # or "lissaman-brown" (ramair.dynamics.model)
    model: str = "6dof"  # or "9dof" (ramair.dynamics.protocol.MODELS)

    @property
    def columns(self) -> tuple[str, ...]:
        """The CSV columns: the file's outputs, or every column of the scenario's model."""
        return self.outputs or model_columns(self.model)

    def with_model(self, model: str, field: str = "model") -> Scenario:
        """The scenario flown in `model` instead (MODELS); `field` names where it was asked."""
        from ramair.dynamics.protocol import MODELS

        if model not in MODELS:
            raise InputError(field, model, f"must be one of {', '.join(MODELS)}")
        foreign = [c for c in self.outputs if c not in model_columns(model)]
        if foreign:
            raise InputError(
                field,
                model,
                f"the scenario's outputs name columns of the 9-DOF only ({', '.join(foreign)})",
            )
        return replace(self, model=model)

    @property
    def files(self) -> tuple[Path, ...]:
        """The files the scenario was read from: itself, its system and what that names."""
        found = [self.source, self.system_file, self.system.canopy.table or ""]
        section = self.system.canopy.section
        if section is not None and section.airfoil.lower().endswith(".dat"):
            found.append(section.airfoil)
        return tuple(Path(f) for f in found if f)


#: Limits that keep the largest allowed run to seconds: integration steps per run, rows
#: recorded, the simulated time (s) and the smallest time step (s).
MAX_STEPS = 2_000_000
MAX_RECORDED_ROWS = 200_000
MAX_DURATION = 7_200.0
MIN_DT = 1e-4
#: Speeds a gust or a wind may have, m/s.
MAX_AIR_SPEED = 100.0


def _num(
    table: dict,
    key: str,
    where: str,
    default=None,
    positive=False,
    low: float = -math.inf,
    high: float = math.inf,
    unit: str = "",
) -> float:
    """A finite number from a file table, within [low, high], named as the file names it."""
    if key not in table:
        if default is None:
            raise InputError(f"{where}{key}", None, "required field is missing")
        return default
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise InputError(f"{where}{key}", v, "must be a finite number")
    if positive and not v > 0:
        raise InputError(f"{where}{key}", v, "must be a number > 0")
    if not low <= v <= high:
        raise InputError(f"{where}{key}", v, f"must be between {low:g} and {high:g}{unit}")
    return float(v)


def _table(data: dict, key: str, where: str = "") -> dict:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise InputError(f"{where}{key}", value, f"must be a table ([{key}])")
    return value


def _tables(data: dict, key: str) -> list[dict]:
    value = data.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, dict) for v in value):
        raise InputError(key, value, f"must be a list of tables ([[{key}]])")
    return value


def _numbers(value, field: str, allowed: str, low: float, high: float) -> np.ndarray:
    """A list of finite numbers within [low, high] from a file."""
    if not isinstance(value, list) or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value
    ):
        raise InputError(field, value, allowed)
    arr = np.array(value, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr < low) or np.any(arr > high):
        raise InputError(field, value, f"{allowed}, finite and between {low:g} and {high:g}")
    return arr


def _text(table: dict, key: str, where: str, default: str) -> str:
    value = table.get(key, default)
    if not isinstance(value, str):
        raise InputError(f"{where}{key}", value, "must be a string")
    return value


def model_columns(model: str) -> tuple[str, ...]:
    """Every output column of the dynamics model `model`."""
    return COLUMNS + (TWO_BODY_COLUMNS if model == "9dof" else ())


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file."""
    path = Path(path)
    data = load_toml(path)
    check_keys(data, TOP_KEYS, "")
    if "system" not in data or not isinstance(data["system"], str):
        raise InputError("system", data.get("system"), "required: the path of a system file")
    system_file = (path.parent / data["system"]).resolve()
    system = load_system(system_file)
    altitude = _num(data, "altitude", "", 400.0, low=-1000.0, high=30_000.0, unit=" m")
    ground = _num(data, "ground_elevation_m", "", 0.0, low=-1000.0, high=6000.0, unit=" m")
    from ramair.dynamics.model import APPARENT_MASS_MODELS, DEFAULT_APPARENT_MASSES

    apparent = data.get("apparent_masses", DEFAULT_APPARENT_MASSES)
    if apparent not in APPARENT_MASS_MODELS:
        raise InputError(
            "apparent_masses", apparent, f"must be one of {', '.join(APPARENT_MASS_MODELS)}"
        )
    if not altitude > ground:
        raise InputError("altitude", altitude, f"must be above ground_elevation_m, {ground:g} m")
    duration = _num(data, "duration", "", None, positive=True, high=MAX_DURATION, unit=" s")
    dt = _num(data, "dt", "", 0.02, low=MIN_DT, high=10.0, unit=" s")
    every = data.get("record_every", 5)
    if isinstance(every, bool) or not isinstance(every, int) or not 1 <= every <= MAX_STEPS:
        raise InputError("record_every", every, "must be a whole number >= 1")
    if dt > duration:
        raise InputError("dt", dt, f"must be at most the duration, {duration:g} s")
    steps = math.ceil(duration / dt)
    if every > steps:
        raise InputError("record_every", every, f"must be at most the {steps:,} steps of the run")
    if steps > MAX_STEPS:
        raise InputError(
            "dt", dt, f"gives {steps:,} steps over {duration:g} s; at most {MAX_STEPS:,}"
        )
    if steps / every > MAX_RECORDED_ROWS:
        raise InputError(
            "record_every",
            every,
            f"records {steps // every:,} rows; at most {MAX_RECORDED_ROWS:,} (record less often)",
        )
    init = _table(data, "initial")
    check_keys(init, {"brakes_deg", "heading_deg"}, "initial")
    ramps = []
    for i, c in enumerate(_tables(data, "controls")):
        where = f"controls[{i}]."
        check_keys(c, {"start", "duration", "to_deg", "side"}, where.rstrip("."))
        ramps.append(
            Ramp(
                start=_num(c, "start", where, low=0.0, high=MAX_DURATION, unit=" s"),
                duration=_num(c, "duration", where, 0.0, low=0.0, high=MAX_DURATION, unit=" s"),
                to=math.radians(_num(c, "to_deg", where, low=0.0, high=120.0, unit=" deg")),
                side=_text(c, "side", where, "both"),
            )
        )
    b0 = math.radians(_num(init, "brakes_deg", "initial.", 0.0, low=0.0, high=120.0, unit=" deg"))
    gusts = []
    for i, g in enumerate(_tables(data, "gusts")):
        where = f"gusts[{i}]."
        check_keys(g, {"kind", "start", "duration", "velocity", "rise"}, where.rstrip("."))
        vel = _numbers(
            g.get("velocity"),
            f"{where}velocity",
            "must be [north, east, down] in m/s",
            -MAX_AIR_SPEED,
            MAX_AIR_SPEED,
        )
        if vel.shape != (3,):
            raise InputError(
                f"{where}velocity", g.get("velocity"), "must be [north, east, down] in m/s"
            )
        gusts.append(
            Gust(
                start=_num(g, "start", where, low=0.0, high=MAX_DURATION, unit=" s"),
                duration=_num(g, "duration", where, positive=True, high=MAX_DURATION, unit=" s"),
                velocity=tuple(float(v) for v in vel),
                kind=_text(g, "kind", where, "step"),
                rise=_num(g, "rise", where, 0.0, low=0.0, high=MAX_DURATION, unit=" s"),
            )
        )
    from ramair.dynamics.protocol import DEFAULT_MODEL, MODELS

    model = data.get("model", DEFAULT_MODEL)
    if model not in MODELS:
        raise InputError("model", model, f"must be one of {', '.join(MODELS)}")
    known = model_columns(model)
    outputs = data.get("outputs", [])
    if "outputs" in data and (not isinstance(outputs, list) or not outputs):
        raise InputError("outputs", outputs, "must be a list of column names")
    for name in outputs:
        if not isinstance(name, str) or name not in known:
            why = ' (the 9-DOF\'s: model = "9dof")' if name in TWO_BODY_COLUMNS else ""
            raise InputError("outputs", name, f"unknown column{why}; known: {', '.join(known)}")
    if len(set(outputs)) != len(outputs):
        raise InputError("outputs", outputs, "names a column twice")
    wind = WindProfile.calm()
    if "wind" in data:
        w = _table(data, "wind")
        check_keys(w, {"altitude", "speed", "direction_from_deg"}, "wind")
        for key in ("altitude", "speed", "direction_from_deg"):
            if key not in w:
                raise InputError(
                    f"wind.{key}",
                    None,
                    "required: wind needs altitude, speed and direction_from_deg lists",
                )
        h = _numbers(
            w["altitude"], "wind.altitude", "must be a list of altitudes, m", -1000.0, 30_000.0
        )
        sp = _numbers(w["speed"], "wind.speed", "must be a list of speeds, m/s", 0.0, MAX_AIR_SPEED)
        dr = _numbers(
            w["direction_from_deg"],
            "wind.direction_from_deg",
            "must be a list of directions, deg",
            -360.0,
            360.0,
        )
        if not (h.shape == sp.shape == dr.shape):
            raise InputError(
                "wind", "a table", "altitude, speed and direction_from_deg differ in length"
            )
        wind = WindProfile(h, from_meteorological(sp, dr))
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise InputError("name", name, "must be a string")
    return Scenario(
        name=name,
        system=system,
        altitude=altitude,
        duration=duration,
        dt=dt,
        record_every=every,
        initial_brakes=b0,
        heading=math.radians(_num(init, "heading_deg", "initial.", 0.0, low=-360.0, high=360.0)),
        controls=ControlSchedule(tuple(ramps), (b0, b0)),
        gusts=tuple(gusts),
        wind=wind,
        outputs=tuple(outputs),
        source=str(path),
        system_file=str(system_file),
        ground=ground,
        apparent_masses=apparent,
        model=model,
    )


def run_scenario(scenario: Scenario):
    """Build the scenario's model (6-DOF or 9-DOF), start it in its equilibrium glide,
    integrate. Returns the TimeHistory."""
    from ramair.dynamics.integrate import simulate
    from ramair.dynamics.modes import check_time_step
    from ramair.dynamics.protocol import build_model
    from ramair.environment import Environment

    env = Environment(wind=scenario.wind, ground=scenario.ground)
    model = build_model(
        scenario.system,
        scenario.model,
        scenario.altitude,
        environment=env,
        apparent_masses=scenario.apparent_masses,
    )
    check_time_step(model, scenario.dt, scenario.initial_brakes, scenario.altitude)
    w0 = scenario.wind.at(scenario.altitude)
    x0, _ = model.equilibrium(scenario.initial_brakes, scenario.altitude, scenario.heading, wind=w0)
    return simulate(
        model,
        x0,
        scenario.duration,
        scenario.dt,
        controls=scenario.controls,
        gusts=list(scenario.gusts),
        wind=scenario.wind,
        record_every=scenario.record_every,
    )
