"""Reefing schedules and force-coefficient signatures for the opening (§9.2–9.3).

A schedule is a list of stages. Each stage opens the canopy to a larger fraction of its
area S0 and inflates in its own dimensionless time τ0 = V·ti/D (V: the speed when the stage
starts, D: the diameter of a circle of the stage's area). The first stage starts at line
stretch (t = 0); each later stage starts when it is disreefed — at a time after line
stretch, or when the speed has fallen to a given value. A slider is a stage with the
slider's τ0 (§9.3: 12–18, default 14); mid-span stages inflate freely once disreefed
(§9.3: "free, unrestrained inflation"), τ0 = 3.5 (ti = 3.5·D0/Vs; trials give 2–5, §9.1).

File (TOML), e.g. examples/inflation/ars-drop-test-10.toml:

    name = "ARS: mid-span reefing"
    steady_force_coefficient = 1.0     # C_F after full inflation, on S0 (§9.3: 1.0)
    force_coefficient_table = "cf.csv" # optional measured C_F(τ): columns tau, CF
    [[stages]]
    area_fraction = 0.259
    slider = false                     # or tau0 = 3.5, or inflation_time = 0.4 (s)
    [[stages]]
    area_fraction = 0.481
    disreef_time = 4.0                 # s after line stretch (or disreef_speed, m/s)
    [[stages]]
    area_fraction = 1.0
    disreef_time = 8.0
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ramair.errors import InputError, check_keys
from ramair.files import load_toml, read_csv_rows

#: Dimensionless inflation times τ0 = Vs·ti/D0 of §9.3.
SLIDER_TAU0 = 14.0
FREE_TAU0 = 3.5
#: Steady force coefficient after inflation, on S0 (§9.3: full brakes, 1.0).
STEADY_CF = 1.0

#: The envelope of a schedule: the smallest reefed area (of S0), the largest dimensionless
#: inflation time, and the latest inflation time or disreef after line stretch (s).
MIN_AREA_FRACTION = 0.01
MIN_TAU0, MAX_TAU0 = 0.5, 1000.0
MIN_TIME, MAX_TIME = 0.01, 600.0

STAGE_KEYS = {"area_fraction", "slider", "tau0", "inflation_time", "disreef_time", "disreef_speed"}
TOP_KEYS = {"name", "steady_force_coefficient", "force_coefficient_table", "stages"}


@dataclass(frozen=True)
class ForceSignature:
    """A measured inflation force signature C_F(τ), τ = Vs·t/D0 (§9.3).

    The last point is the end of inflation: τ0 = tau[-1] and the steady coefficient CF[-1].
    A jump at the end (as §9.3's curve, 1.5 then 1.0 at ti) is the last τ written twice.
    """

    tau: np.ndarray
    cf: np.ndarray
    source: str = ""

    def __post_init__(self) -> None:
        tau = np.asarray(self.tau, dtype=float)
        cf = np.asarray(self.cf, dtype=float)
        where = self.source or "force_coefficient_table"
        if tau.ndim != 1 or tau.shape != cf.shape or tau.size < 2:
            raise InputError(where, tau.size, "needs at least two rows of tau, CF")
        if not (np.all(np.isfinite(tau)) and np.all(np.isfinite(cf))):
            raise InputError(where, None, "tau and CF must be numbers")
        steps = np.diff(tau)
        if tau[0] != 0.0 or np.any(steps[:-1] <= 0.0) or steps[-1] < 0.0 or tau[-1] <= 0.0:
            raise InputError(
                f"{where}: tau",
                tau.tolist()[:4],
                "must start at 0 and increase (only the last value may repeat, for a jump)",
            )
        if np.any(cf < 0.0) or cf[-1] <= 0.0:
            raise InputError(f"{where}: CF", cf.tolist()[-3:], "must be >= 0, the last > 0")
        if not MIN_TAU0 <= tau[-1] <= MAX_TAU0 or np.any(cf > 5.0):
            raise InputError(
                where,
                None,
                f"tau must end between {MIN_TAU0:g} and {MAX_TAU0:g} and CF stay at most 5 "
                "(the envelope)",
            )
        object.__setattr__(self, "tau", tau)
        object.__setattr__(self, "cf", cf)

    @property
    def tau0(self) -> float:
        return float(self.tau[-1])

    @property
    def steady(self) -> float:
        return float(self.cf[-1])

    def normalised(self) -> tuple[np.ndarray, np.ndarray]:
        """(t/ti, C_F/C_F,steady): the shape a stage scales to its own τ0 and area."""
        return self.tau / self.tau0, self.cf / self.steady

    @classmethod
    def read_csv(cls, path: str | Path) -> ForceSignature:
        path = Path(path)
        rows = read_csv_rows(path, "force_coefficient_table")
        if not rows or not {"tau", "CF"} <= set(rows[0]):
            raise InputError("force_coefficient_table", str(path), "needs columns tau, CF")
        try:
            tau = [float(r["tau"]) for r in rows]
            cf = [float(r["CF"]) for r in rows]
        except (TypeError, ValueError):
            raise InputError(
                "force_coefficient_table", str(path), "tau and CF must be numbers"
            ) from None
        return cls(np.array(tau), np.array(cf), source=str(path))


@dataclass(frozen=True)
class Stage:
    """One reefing stage: the canopy opens to `area_fraction` of S0.

    tau0: dimensionless inflation time V·ti/D of the stage (default: the slider's 14 or free
    3.5; with a measured signature, its own τ0); inflation_time (s) fixes ti instead.
    disreef_time (s after line stretch) or disreef_speed (m/s, when the speed has fallen
    to it): when the stage starts; the first stage starts at line stretch.
    """

    area_fraction: float
    slider: bool = False
    tau0: float | None = None
    inflation_time: float | None = None
    disreef_time: float | None = None
    disreef_speed: float | None = None

    def tau0_for(self, signature: ForceSignature | None) -> float:
        if self.tau0 is not None:
            return self.tau0
        if signature is not None:
            return signature.tau0
        return SLIDER_TAU0 if self.slider else FREE_TAU0


@dataclass(frozen=True)
class Reefing:
    """A reefing schedule: stages of growing area, the last fully open."""

    stages: tuple[Stage, ...]
    steady_force_coefficient: float = STEADY_CF
    signature: ForceSignature | None = None
    name: str = ""
    source: str = ""  # the file the schedule was read from, if any

    @property
    def files(self) -> tuple[Path, ...]:
        """The files the schedule was read from: its own and its force table's."""
        given = (self.source, self.signature.source if self.signature else "")
        return tuple(Path(f) for f in given if f)

    def __post_init__(self) -> None:
        if not self.stages:
            raise InputError("stages", 0, "give at least one stage")
        previous_fraction, previous_time = 0.0, 0.0
        for i, s in enumerate(self.stages):
            at = f"stages[{i + 1}]"
            f = s.area_fraction
            if not (isinstance(f, int | float) and MIN_AREA_FRACTION <= f <= 1.0):
                raise InputError(
                    f"{at}.area_fraction", f, f"must be in (0, 1], at least {MIN_AREA_FRACTION:g}"
                )
            if not f > previous_fraction:
                raise InputError(
                    f"{at}.area_fraction",
                    f,
                    f"stages must grow: must be > the previous stage's {previous_fraction:g}",
                )
            for key, least, most in (
                ("tau0", MIN_TAU0, MAX_TAU0),
                ("inflation_time", MIN_TIME, MAX_TIME),
            ):
                v = getattr(s, key)
                if v is not None and not (np.isfinite(v) and least <= v <= most):
                    raise InputError(f"{at}.{key}", v, f"must be > 0: from {least:g} to {most:g}")
            if s.tau0 is not None and s.inflation_time is not None:
                raise InputError(f"{at}.tau0", s.tau0, "give tau0 or inflation_time, not both")
            triggers = (s.disreef_time is not None) + (s.disreef_speed is not None)
            if i == 0:
                if triggers:
                    raise InputError(
                        f"{at}.disreef_time",
                        s.disreef_time if s.disreef_time is not None else s.disreef_speed,
                        "the first stage starts at line stretch: give no disreef",
                    )
            elif triggers != 1:
                raise InputError(
                    f"{at}.disreef_time", None, "give one of disreef_time (s) or disreef_speed"
                )
            if s.disreef_time is not None:
                t = s.disreef_time
                if not (np.isfinite(t) and previous_time < t <= MAX_TIME):
                    allowed = (
                        "must be after deployment (line stretch is t = 0 s)"
                        if previous_time == 0.0
                        else f"must be after the previous disreef at {previous_time:g} s"
                    )
                    if np.isfinite(t) and t > MAX_TIME:
                        allowed = f"must be at most {MAX_TIME:g} s after line stretch"
                    raise InputError(f"{at}.disreef_time", t, allowed)
                previous_time = t
            if s.disreef_speed is not None and not (
                np.isfinite(s.disreef_speed) and 0 < s.disreef_speed <= 300.0
            ):
                raise InputError(
                    f"{at}.disreef_speed", s.disreef_speed, "must be > 0 and at most 300 m/s"
                )
            previous_fraction = f
        if previous_fraction != 1.0:
            raise InputError(
                f"stages[{len(self.stages)}].area_fraction",
                previous_fraction,
                "the last stage must open the canopy fully (1.0)",
            )
        cf = self.steady_force_coefficient
        if not (np.isfinite(cf) and 0 < cf <= 5.0):
            raise InputError("steady_force_coefficient", cf, "must be > 0 and at most 5")

    @classmethod
    def unreefed(cls, slider: bool = True, signature: ForceSignature | None = None) -> Reefing:
        """One stage to full open: slider-reefed (τ0 14) or free (τ0 3.5)."""
        steady = signature.steady if signature is not None else STEADY_CF
        return cls((Stage(1.0, slider=slider),), steady, signature)

    def tau0s(self) -> np.ndarray:
        return np.array([s.tau0_for(self.signature) for s in self.stages])


def load_reefing(path: str | Path) -> Reefing:
    """Read and validate a reefing schedule (TOML); a force table is relative to the file."""
    path = Path(path)
    data = load_toml(path, "reefing")
    check_keys(data, TOP_KEYS)
    raw = data.get("stages")
    if not isinstance(raw, list) or not raw:
        raise InputError("stages", raw, "give at least one [[stages]] table")
    stages = []
    for i, table in enumerate(raw):
        at = f"stages[{i + 1}]"
        if not isinstance(table, dict):
            raise InputError(at, table, "must be a table")
        check_keys(table, STAGE_KEYS, at)
        if "area_fraction" not in table:
            raise InputError(f"{at}.area_fraction", None, "required field is missing")
        values = {}
        for key, v in table.items():
            if key == "slider":
                if not isinstance(v, bool):
                    raise InputError(f"{at}.slider", v, "must be true or false")
            elif isinstance(v, bool) or not isinstance(v, int | float):
                raise InputError(f"{at}.{key}", v, "must be a number")
            elif not math.isfinite(v):
                raise InputError(f"{at}.{key}", v, "must be a finite number")
            values[key] = v if key == "slider" else float(v)
        stages.append(Stage(**values))
    signature = None
    if "force_coefficient_table" in data:
        table = data["force_coefficient_table"]
        if not isinstance(table, str):
            raise InputError("force_coefficient_table", table, "must be the path of a CSV file")
        signature = ForceSignature.read_csv(path.parent / table)
    steady = data.get("steady_force_coefficient")
    if steady is None:
        steady = signature.steady if signature is not None else STEADY_CF
    elif isinstance(steady, bool) or not isinstance(steady, int | float):
        raise InputError("steady_force_coefficient", steady, "must be a number")
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise InputError("name", name, "must be a string")
    return Reefing(tuple(stages), float(steady), signature, name, str(path))
