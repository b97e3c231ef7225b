"""Opening loads (§9.3): the force-coefficient and added-mass methods, with reefing.

`inflate(system, Deployment(speed, altitude, angle))` flies one opening and gives each
stage's peak force and time, the payload's g-load, the inflation factor (peak over the
steady drag at snatch speed, ½ρVs²·C_F·S0), the speed and flight-path angle at full open
and the height lost. `inflation_sweep` flies a grid of speeds × altitudes × masses in
parallel. The equations are in `ramair.inflation.kernel` and docs/inflation.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ramair.environment import Environment
from ramair.environment.atmosphere import MAX_ALTITUDE, density
from ramair.errors import AnalysisError, InputError
from ramair.inflation import kernel as K
from ramair.inflation.reefing import Reefing
from ramair.quantities import Quantity, quantity
from ramair.system import G0, System

METHODS = {"cf": K.METHOD_CF, "added-mass": K.METHOD_ADDED_MASS}
#: RK4 steps per stage inflation; halving the step changes the peak by < 0.01 % (tested).
DEFAULT_STEPS = 200
#: Flown after full open, in units of the last stage's inflation time.
DEFAULT_AFTER = 1.0
#: The fastest snatch speed an opening may start at, m/s (a drop from 35,000 ft after a
#: free fall is below 200 m/s).
MAX_SNATCH_SPEED = 250.0
#: No opening, hold or wait for a disreef speed lasts longer than this (s).
TIME_LIMIT = 600.0
_DH = 10.0  # m, density table spacing
_H_LOW = -500.0


@dataclass(frozen=True)
class Deployment:
    """Conditions at line stretch: snatch speed Vs (m/s), altitude (m above mean sea level,
    ISA) and flight-path angle below the horizontal (rad; 0 level, π/2 straight down —
    Fig 55's θ, measured from the vertical, is π/2 − angle)."""

    speed: float
    altitude: float
    angle: float = 0.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.speed) and 0 < self.speed <= MAX_SNATCH_SPEED):
            raise InputError(
                "speed", self.speed, f"must be > 0 m/s and at most {MAX_SNATCH_SPEED:g} m/s"
            )
        if not (np.isfinite(self.altitude) and 0.0 <= self.altitude <= 25000.0):
            raise InputError("altitude", self.altitude, "must be between 0 and 25,000 m MSL")
        if not (np.isfinite(self.angle) and abs(self.angle) <= math.pi / 2 + 1e-12):
            raise InputError(
                "angle_deg", math.degrees(self.angle), "must be between -90 and 90 degrees"
            )


@dataclass(frozen=True)
class StagePeak:
    """The largest force while a stage is the canopy's state (from its start to the next)."""

    stage: int
    area_fraction: float
    force_N: float
    time_s: float
    g_load: float

    COLUMNS: ClassVar[tuple[Quantity, ...]] = (
        quantity("stage", "stage"),
        quantity("area_fraction", "open fraction", "", 3),
        quantity("force_kN", "peak force", "kN", 2),
        quantity("time_s", "at", "s", 3),
        quantity("g_load", "payload load", "g", 2),
    )

    def to_dict(self) -> dict:
        return {
            "stage": self.stage,
            "area_fraction": self.area_fraction,
            "force_N": self.force_N,
            "force_kN": self.force_N / 1000.0,
            "time_s": self.time_s,
            "g_load": self.g_load,
        }


@dataclass(frozen=True)
class OpeningHistory:
    """The opening against time: speed (m/s), flight-path angle below the horizontal
    (rad), altitude and distance flown (m), line force (N), stage (1-based) and the open
    fraction of S0 (force-coefficient method: C_F/C_F,steady; added mass: (D/D0)²).
    A discontinuity of the force law appears as two rows at the same time."""

    t: np.ndarray
    speed: np.ndarray
    angle: np.ndarray
    altitude: np.ndarray
    distance: np.ndarray
    force: np.ndarray
    stage: np.ndarray
    area_fraction: np.ndarray

    def columns(self, mass: float) -> dict[str, np.ndarray]:
        return {
            "t": self.t,
            "speed": self.speed,
            "gamma_deg": np.degrees(self.angle),
            "h": self.altitude,
            "x": self.distance,
            "force_N": self.force,
            "g_load": self.force / (mass * G0),
            "stage": self.stage,
            "area_fraction": self.area_fraction,
        }


@dataclass(frozen=True)
class Opening:
    """Result of one opening (§9.3)."""

    method: str
    deployment: Deployment
    mass: float
    peaks: tuple[StagePeak, ...]
    inflation_factor: float
    snatch_drag: float
    full_open_time: float
    final_speed: float
    final_angle: float
    height_lost: float
    warnings: tuple[str, ...] = ()
    history: OpeningHistory | None = field(default=None, repr=False)

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("inflation_factor", "inflation factor (peak / ½ρVs²·CF·S0)", "", 3),
        quantity("snatch_drag_N", "steady drag at snatch speed", "N", 0),
        quantity("full_open_time_s", "fully open at", "s", 3),
        quantity("final_speed", "speed at full open", "m/s", 2),
        quantity("final_angle_deg", "path angle at full open (below horizontal)", "deg", 1),
        quantity("height_lost_m", "height lost to full open", "m", 1),
    )

    @property
    def weight(self) -> float:
        """The system's weight, N (the g-loads are forces over it)."""
        return self.mass * G0

    @property
    def peak(self) -> StagePeak:
        return max(self.peaks, key=lambda p: p.force_N)

    def to_dict(self) -> dict:
        return {
            "method": self.method,
            "speed": self.deployment.speed,
            "altitude": self.deployment.altitude,
            "angle_deg": math.degrees(self.deployment.angle),
            "mass": self.mass,
            "peaks": [p.to_dict() for p in self.peaks],
            "max_force_N": self.peak.force_N,
            "max_g_load": self.peak.g_load,
            "inflation_factor": self.inflation_factor,
            "snatch_drag_N": self.snatch_drag,
            "full_open_time_s": self.full_open_time,
            "final_speed": self.final_speed,
            "final_angle_deg": math.degrees(self.final_angle),
            "height_lost_m": self.height_lost,
            "warnings": list(self.warnings),
        }


def _method(method: str) -> int:
    if method not in METHODS:
        raise InputError("method", method, f"must be one of {', '.join(METHODS)}")
    return METHODS[method]


def _inputs(system: System, reefing: Reefing, method: int, steps: int, after: float,
            top: float, constant_speed: bool, air=None):  # fmt: skip
    """The kernel's constants, stage arrays, signature and density table. The kernel's
    altitude is the height above the ground; `air` gives the density (kg/m³) at a height
    above the ground (default ISA with the ground at sea level)."""
    if not (isinstance(steps, int | np.integer) and steps >= 8):
        raise InputError("steps", steps, "must be a whole number >= 8")
    if not (np.isfinite(after) and after >= 0):
        raise InputError("after", after, "must be >= 0 (inflation times)")
    stages = reefing.stages
    frac = np.array([s.area_fraction for s in stages])
    tau0 = reefing.tau0s()
    ti_fixed = np.array([s.inflation_time or 0.0 for s in stages])
    kind = np.array(
        [0]
        + [K.TRIGGER_TIME if s.disreef_time is not None else K.TRIGGER_SPEED for s in stages[1:]],
        dtype=np.int64,
    )
    value = np.array(
        [0.0]
        + [s.disreef_time if s.disreef_time is not None else s.disreef_speed for s in stages[1:]]
    )
    if reefing.signature is not None and method == K.METHOD_CF:
        sig_x, sig_c = (np.ascontiguousarray(a) for a in reefing.signature.normalised())
    else:
        sig_x = sig_c = np.empty(0)
    n_h = int(np.ceil((top + 20.0 - _H_LOW) / _DH)) + 1
    heights = _H_LOW + _DH * np.arange(n_h)
    rho_t = np.asarray(density(heights) if air is None else air(heights), dtype=float)
    c = np.zeros(K.N_CONST)
    c[K.C_S0], c[K.C_D0], c[K.C_G] = system.canopy.area, system.canopy.nominal_diameter, G0
    c[K.C_CF], c[K.C_METHOD] = reefing.steady_force_coefficient, method
    c[K.C_HOLD], c[K.C_STEPS], c[K.C_AFTER] = float(constant_speed), steps, after
    c[K.C_TMAX], c[K.C_H0], c[K.C_DH], c[K.C_NH] = TIME_LIMIT, _H_LOW, _DH, n_h
    return frac, tau0, ti_fixed, kind, value, c, sig_x, sig_c, rho_t


def _failure(status: int, summary: np.ndarray, reefing: Reefing, rec: np.ndarray) -> str | None:
    if status == K.NEVER_DISREEFED:
        k = next(i for i in range(len(reefing.stages)) if summary[K.N_SUMMARY + 2 * i] == 0.0)
        s = reefing.stages[k]
        return (
            f"stage {k + 1} never disreefed: the speed did not fall to its "
            f"disreef_speed {s.disreef_speed:g} m/s within {TIME_LIMIT:g} s"
        )
    if status == K.NOT_FINITE:
        return "the speed fell to zero or the state stopped being finite"
    if status == K.GROUND:
        last = rec[int(summary[K.S_NREC]) - 1]
        return (
            f"the payload reached the ground at t = {last[K.R_T]:.1f} s, in stage "
            f"{int(last[K.R_STAGE])}, before the canopy was fully open"
        )
    return None


#: The longest history an opening may record, rows.
MAX_RECORDED_ROWS = 5_000_000


def inflate(
    system: System,
    deployment: Deployment,
    method: str = "added-mass",
    reefing: Reefing | None = None,
    steps: int = DEFAULT_STEPS,
    after: float = DEFAULT_AFTER,
    constant_speed: bool = False,
    environment: Environment | None = None,
) -> Opening:
    """One opening from line stretch to `after` inflation times past full open (§9.3).

    system: its canopy area S0 and mass m (payload + canopy); method: "cf" (force
    coefficient) or "added-mass"; reefing: the stages (default: one slider-reefed stage,
    τ0 14); steps: RK4 steps per stage inflation; constant_speed: hold V and the path
    (the infinite-mass limit); environment: its atmosphere gives the density, and its
    ground ends the opening (default ISA, ground at sea level), so that density altitude
    and height above the ground are separate. Raises AnalysisError if the opening cannot
    finish.
    """
    code = _method(method)
    reefing = reefing or Reefing.unreefed()
    env = environment or Environment()
    height = deployment.altitude - env.ground
    if not height > 0:
        raise InputError(
            "altitude",
            deployment.altitude,
            f"must be above the ground's {env.ground:g} m (line stretch above the drop zone)",
        )
    frac, tau0, ti_fixed, kind, value, c, sig_x, sig_c, rho_t = _inputs(
        system, reefing, code, steps, after, height, constant_speed,
        air=lambda h: env.density(np.clip(env.ground + h, -5000.0, MAX_ALTITUDE)),
    )  # fmt: skip
    m = system.mass
    if not m > 0:
        raise InputError(
            "payload.mass", system.payload.mass, "an opening needs a mass: payload + canopy > 0 kg"
        )
    th0 = math.pi / 2 - deployment.angle
    summary = np.zeros(K.N_SUMMARY + 2 * frac.size)
    rows = frac.size * (steps + 3) + int(after * steps) + 8 * steps
    while True:
        rec = np.full((rows, K.N_REC), np.nan)
        K.open_case(
            deployment.speed, th0, height, m, frac, tau0, ti_fixed, kind, value, c,
            sig_x, sig_c, rho_t, rec, summary,
        )  # fmt: skip
        if int(summary[K.S_STATUS]) != K.FULL:
            break
        if rows > MAX_RECORDED_ROWS:
            raise AnalysisError(
                f"the opening did not finish within {MAX_RECORDED_ROWS:,} recorded steps "
                "(stages that never disreef, or a speed that never falls to disreef_speed?)"
            )
        rows *= 4
    status = int(summary[K.S_STATUS])
    reason = _failure(status, summary, reefing, rec)
    if reason:
        raise AnalysisError(f"the opening did not finish: {reason}")
    rec = rec[: int(summary[K.S_NREC])]
    rec[:, K.R_H] += env.ground  # back to altitude MSL
    return _opening(method, system, deployment, reefing, summary, rec, c, m, env)


def _opening(method, system, deployment, reefing, summary, rec, c, m, env) -> Opening:
    rho0 = float(env.density(deployment.altitude))
    snatch = 0.5 * rho0 * deployment.speed**2 * c[K.C_CF] * system.canopy.area
    peaks = tuple(
        StagePeak(
            stage=k + 1,
            area_fraction=s.area_fraction,
            force_N=float(summary[K.N_SUMMARY + 2 * k]),
            time_s=float(summary[K.N_SUMMARY + 2 * k + 1]),
            g_load=float(summary[K.N_SUMMARY + 2 * k]) / (m * G0),
        )
        for k, s in enumerate(reefing.stages)
    )
    warnings = ()
    if int(summary[K.S_WARN]) & K.WARN_LATE_DISREEF:
        warnings = (
            "a disreef time came before the previous stage had inflated: that stage started "
            "when the previous one was open",
        )
    history = OpeningHistory(
        t=rec[:, K.R_T],
        speed=rec[:, K.R_V],
        angle=math.pi / 2 - rec[:, K.R_TH],
        altitude=rec[:, K.R_H],
        distance=rec[:, K.R_X],
        force=rec[:, K.R_F],
        stage=rec[:, K.R_STAGE].astype(int),
        area_fraction=rec[:, K.R_AREA],
    )
    return Opening(
        method=method,
        deployment=deployment,
        mass=m,
        peaks=peaks,
        inflation_factor=max(p.force_N for p in peaks) / snatch,
        snatch_drag=snatch,
        full_open_time=float(summary[K.S_TFULL]),
        final_speed=float(summary[K.S_VFULL]),
        final_angle=math.pi / 2 - float(summary[K.S_THFULL]),
        height_lost=deployment.altitude - env.ground - float(summary[K.S_HFULL]),
        warnings=warnings,
        history=history,
    )


@dataclass(frozen=True)
class OpeningSweep:
    """Openings over a grid; every array has the grid's shape. status 0 is a finished
    opening; otherwise (1 never disreefed, 2 not finite, 4 reached the ground first) the
    case's results are NaN."""

    speed: np.ndarray
    altitude: np.ndarray
    mass: np.ndarray
    peak_force: np.ndarray
    peak_time: np.ndarray
    inflation_factor: np.ndarray
    final_speed: np.ndarray
    full_open_time: np.ndarray
    height_lost: np.ndarray
    status: np.ndarray

    def to_dict(self) -> dict:
        return {k: np.asarray(getattr(self, k)).tolist() for k in self.__dataclass_fields__}


def inflation_sweep(
    system: System,
    speed,
    altitude,
    mass=None,
    angle: float = 0.0,
    method: str = "added-mass",
    reefing: Reefing | None = None,
    steps: int = DEFAULT_STEPS,
) -> OpeningSweep:
    """Openings for every combination that NumPy broadcasting makes of `speed` (m/s),
    `altitude` (m) and `mass` (kg; default the system's), run in parallel."""
    code = _method(method)
    reefing = reefing or Reefing.unreefed()
    V, h, m = np.broadcast_arrays(
        np.asarray(speed, float), np.asarray(altitude, float),
        np.asarray(system.mass if mass is None else mass, float),
    )  # fmt: skip
    for name, arr in (("speed", V), ("mass", m)):
        if not np.all(np.isfinite(arr) & (arr > 0)):
            raise InputError(name, float(arr[~(arr > 0)].ravel()[0]), "must be > 0")
    if not np.all((h > 0) & (h <= min(25000.0, MAX_ALTITUDE))):
        raise InputError("altitude", float(h[~((h > 0) & (h <= 25000))].ravel()[0]),
                         "must be between 0 and 25,000 m")  # fmt: skip
    Deployment(1.0, 1.0, angle)  # validates the angle
    frac, tau0, ti_fixed, kind, value, c, sig_x, sig_c, rho_t = _inputs(
        system, reefing, code, steps, DEFAULT_AFTER, float(h.max()), False
    )
    flat = [np.ascontiguousarray(a.ravel()) for a in (V, h, m)]
    n = flat[0].size
    th0 = np.full(n, math.pi / 2 - angle)
    out = np.zeros((n, K.N_SUMMARY + 2 * frac.size))
    K.open_batch(
        flat[0], th0, flat[1], flat[2], frac, tau0, ti_fixed, kind, value, c, sig_x, sig_c,
        rho_t, out,
    )  # fmt: skip
    forces = out[:, K.N_SUMMARY :: 2]
    times = out[:, K.N_SUMMARY + 1 :: 2]
    best = np.argmax(forces, axis=1)
    peak = forces[np.arange(n), best]
    rho0 = np.interp(flat[1], _H_LOW + _DH * np.arange(rho_t.size), rho_t)
    snatch = 0.5 * rho0 * flat[0] ** 2 * c[K.C_CF] * system.canopy.area
    shape = V.shape
    failed = out[:, K.S_STATUS] != K.OK
    for j in (K.S_VFULL, K.S_TFULL, K.S_HFULL):
        out[failed, j] = np.nan
    peak = np.where(failed, np.nan, peak)
    return OpeningSweep(
        speed=V,
        altitude=h,
        mass=m,
        peak_force=peak.reshape(shape),
        peak_time=times[np.arange(n), best].reshape(shape),
        inflation_factor=(peak / snatch).reshape(shape),
        final_speed=out[:, K.S_VFULL].reshape(shape),
        full_open_time=out[:, K.S_TFULL].reshape(shape),
        height_lost=(flat[1] - out[:, K.S_HFULL]).reshape(shape),
        status=out[:, K.S_STATUS].astype(int).reshape(shape),
    )
