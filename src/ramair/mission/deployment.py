"""The deployment phase: from the aircraft's door to steady glide.

A mission may give the deployment's height loss h_d outright, or the aircraft's true airspeed
and heading and, for a high-altitude drop, the altitude where the canopy opens. Then the
phase is flown in three parts, each in the mission's air:

1. free fall (or drogue descent) from the release to the opening altitude, a point mass
   with drag ½ρ|v_a|v_a·(C_D·S), v_a the velocity through the air, started at the
   aircraft's airspeed — skipped when the lines stretch at the release (static line);
2. the opening (§9.3, `ramair.inflation.inflate`) from line stretch at the snatch speed and
   path angle the fall ended with, to full open;
3. the settling: the 6-DOF (`ramair.dynamics`) from the state at full open — the speed and
   path of the opening, the canopy at its trimmed pitch attitude, facing the direction it
   was thrown — until the air-relative speed and path angle stay within SETTLED_SPEED and
   SETTLED_PATH of the trimmed glide at each height.

Two motions are the deployment's *travel*: the **throw**, the horizontal distance moved
through the air by the momentum the aircraft gave (the free fall's and the opening's), and
the **drift** with the wind over the whole phase. The canopy also glides through the air
while it settles, in the direction it was thrown and before guidance takes over: the plan
starts the steady glide from release + travel + that settling glide (`shift`), and h_d
runs from the release to the end of the settling.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from scipy.integrate import solve_ivp

from ramair.environment import Environment
from ramair.environment.wind import KNOT
from ramair.errors import AnalysisError, InputError
from ramair.quantities import Quantity
from ramair.system import G0, System

#: The air-relative speed and path angle of a settled glide are within these of the trim.
SETTLED_SPEED = 0.02  # fraction of the trimmed speed at that height
SETTLED_PATH = math.radians(1.0)
#: The longest settling flown, s; a canopy not settled by then is reported as not settling.
SETTLING_LIMIT = 240.0
#: The settling is flown in pieces of this length (s) and stops once the glide has stayed
#: in the band for SETTLED_HOLD s: a settled canopy is not flown on to SETTLING_LIMIT.
SETTLING_CHUNK = 30.0
SETTLED_HOLD = 60.0
#: The 6-DOF step (s) for the settling; halving it changes h_d by < 0.5 % (tested).
SETTLING_DT = 0.02
#: Below this airspeed a static-line deployment has no snatch speed to speak of: give an
#: opening altitude, so that a free fall builds it.
MIN_STATIC_LINE_SPEED = 20.0  # m/s
FREE_FALL_LIMIT = 900.0  # s
#: The steepest path a settling starts on: at the trimmed incidence its pitch attitude is
#: then inside the 6-DOF's 80° limit (starts from 30–90 m/s on paths to 80° recover, tested).
MAX_START_PATH = math.radians(80.0)


@dataclass(frozen=True)
class DeploymentInputs:
    """The `[deployment]` table: either `height_loss` (m) alone, or the aircraft's true
    airspeed `speed` (m/s) and `heading` (rad, true) with an optional `opening_altitude`
    (m MSL) and the free fall's drag area `fall_drag_area` (m²; default the payload's)."""

    height_loss: float | None = None
    speed: float | None = None
    heading: float = 0.0
    opening_altitude: float | None = None
    fall_drag_area: float | None = None
    #: The key the file gave the speed by (an error names it and the value as written).
    speed_key: str = "speed_m_s"

    @property
    def computed(self) -> bool:
        return self.height_loss is None


@dataclass(frozen=True)
class DeploymentPhase:
    """What the deployment costs the plan: the height lost (m), the travel (north, east; m)
    = throw + drift, and the times (s) of its parts."""

    height_loss: float
    throw: np.ndarray
    drift: np.ndarray
    free_fall_time: float = 0.0
    opening_time: float = 0.0
    settling_time: float = 0.0
    snatch_speed: float = math.nan
    snatch_angle: float = math.nan  # rad below the horizontal
    settling_glide: np.ndarray = field(default_factory=lambda: np.zeros(2))
    computed: bool = False
    warnings: tuple[str, ...] = ()

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        Quantity("deployment.height_loss_m", "deployment height loss h_d", "m", 0),
        Quantity("deployment.travel_north_m", "deployment travel, north", "m", 0),
        Quantity("deployment.travel_east_m", "deployment travel, east", "m", 0),
        Quantity("deployment.throw_m", "forward throw (through the air)", "m", 0),
        Quantity("deployment.duration_s", "deployment duration", "s", 1),
        Quantity("deployment.snatch_speed_m_s", "snatch speed", "m/s", 1),
        Quantity("deployment.settling_glide_m", "glide while settling", "m", 0),
        Quantity("deployment.shift_north_m", "release-to-glide shift, north", "m", 0),
        Quantity("deployment.shift_east_m", "release-to-glide shift, east", "m", 0),
    )

    @property
    def travel(self) -> np.ndarray:
        return self.throw + self.drift

    @property
    def shift(self) -> np.ndarray:
        """Where the steady glide begins, from the release point (N-E, m): the travel plus
        the glide while settling."""
        return self.travel + self.settling_glide

    @property
    def duration(self) -> float:
        return self.free_fall_time + self.opening_time + self.settling_time

    def to_dict(self) -> dict:
        def number(x):
            return None if not math.isfinite(x) else float(x)

        return {
            "computed": self.computed,
            "height_loss_m": float(self.height_loss),
            "travel_north_m": float(self.travel[0]),
            "travel_east_m": float(self.travel[1]),
            "throw_north_m": float(self.throw[0]),
            "throw_east_m": float(self.throw[1]),
            "throw_m": float(np.hypot(*self.throw)),
            "drift_north_m": float(self.drift[0]),
            "drift_east_m": float(self.drift[1]),
            "duration_s": float(self.duration) if self.computed else None,
            "free_fall_s": float(self.free_fall_time),
            "opening_s": float(self.opening_time),
            "settling_s": float(self.settling_time),
            "snatch_speed_m_s": number(self.snatch_speed),
            "snatch_angle_deg": number(math.degrees(self.snatch_angle)),
            "settling_glide_north_m": float(self.settling_glide[0]),
            "settling_glide_east_m": float(self.settling_glide[1]),
            "settling_glide_m": float(np.hypot(*self.settling_glide)),
            "shift_north_m": float(self.shift[0]),
            "shift_east_m": float(self.shift[1]),
            "warnings": list(self.warnings),
        }


def _horizontal(v: np.ndarray) -> np.ndarray:
    return np.array([v[0], v[1]])


def free_fall(
    system: System,
    env: Environment,
    release_altitude: float,
    opening_altitude: float,
    airspeed: float,
    heading: float,
    drag_area: float,
):
    """The fall from `release_altitude` to `opening_altitude` (m MSL) with drag area
    `drag_area` (C_D·S, m²), released at true `airspeed` (m/s) on `heading` (rad):
    m dv/dt = m g ẑ − ½ρ|v_a|v_a C_D S, v_a = v − w(h). Returns (time s, ground
    displacement N-E m, wind drift N-E m, air-relative velocity NED m/s at the end)."""
    m = system.mass
    direction = np.array([math.cos(heading), math.sin(heading), 0.0])
    # the air's density tabulated every 10 m over the fall: the ISA library costs ms a call
    heights = np.linspace(
        opening_altitude - 50.0,
        release_altitude + 50.0,
        max(2, int((release_altitude - opening_altitude) / 10.0) + 12),
    )
    rho = np.asarray(env.density(heights), dtype=float)  # fmt: skip

    def wind(h):
        return np.asarray(env.wind_at(np.atleast_1d(h)), dtype=float).reshape(3)

    def rates(_t, y):
        # y: north, east, altitude, v_n, v_e, v_d (ground-relative), drift_n, drift_e
        h = y[2]
        w = wind(h)
        va = y[3:6] - w
        drag = 0.5 * np.interp(h, heights, rho) * np.linalg.norm(va) * drag_area / m
        a = -drag * va
        a[2] += G0
        return [y[3], y[4], -y[5], a[0], a[1], a[2], w[0], w[1]]

    def opened(_t, y):
        return y[2] - opening_altitude

    opened.terminal, opened.direction = True, -1
    v0 = airspeed * direction + wind(release_altitude)
    y0 = [0.0, 0.0, release_altitude, *v0, 0.0, 0.0]
    sol = solve_ivp(
        rates, (0.0, FREE_FALL_LIMIT), y0, events=opened, rtol=1e-8, atol=1e-6, max_step=5.0
    )
    if sol.status != 1:
        raise AnalysisError(
            f"the free fall did not reach the opening altitude {opening_altitude:.0f} m "
            f"within {FREE_FALL_LIMIT:.0f} s"
        )
    y = sol.y_events[0][0]
    va = y[3:6] - wind(y[2])
    return float(sol.t_events[0][0]), y[0:2].copy(), y[6:8].copy(), va


def _wind_drift(env: Environment, t: np.ndarray, altitude: np.ndarray) -> np.ndarray:
    """∫ w(h(t)) dt (N-E, m) along a recorded history, by the trapezium rule."""
    w = np.asarray(env.wind_at(np.asarray(altitude, dtype=float)), dtype=float)[:, :2]
    return np.trapezoid(w, t, axis=0) if t.size > 1 else np.zeros(2)


def deployment_phase(
    system: System, env: Environment, release_altitude: float, spec: DeploymentInputs
) -> DeploymentPhase:
    """Fly the deployment (module docstring); with `spec.height_loss` given, only that."""
    if not spec.computed:
        return DeploymentPhase(spec.height_loss, np.zeros(2), np.zeros(2))
    from ramair.inflation.opening import Deployment, inflate

    heading = spec.heading
    throw, drift = np.zeros(2), np.zeros(2)
    t_fall = 0.0
    forward = np.array([math.cos(heading), math.sin(heading)])
    line_stretch = release_altitude
    if spec.opening_altitude is not None:
        area = spec.fall_drag_area
        if area is None:
            area = system.payload_drag_coefficient * system.canopy.area
        if not area > 0:
            raise InputError(
                "deployment.fall_drag_area_m2",
                area,
                "the free fall needs a drag area > 0 m² (the payload has none): give "
                "the payload's or the drogue's C_D·S",
            )
        t_fall, moved, drift, va = free_fall(
            system, env, release_altitude, spec.opening_altitude, spec.speed, heading, area
        )
        throw = moved - drift
        line_stretch = spec.opening_altitude
        horizontal = float(np.hypot(va[0], va[1]))
        snatch, angle = float(np.linalg.norm(va)), math.atan2(va[2], horizontal)
        if horizontal > 1e-9:
            forward = _horizontal(va) / horizontal
    else:
        if spec.speed < MIN_STATIC_LINE_SPEED:
            knots = spec.speed_key == "speed_kt"
            written = spec.speed / KNOT if knots else spec.speed
            floor = f"{MIN_STATIC_LINE_SPEED / KNOT:.3g} kt" if knots else ""
            raise InputError(
                f"deployment.{spec.speed_key}",
                round(written, 6),
                f"below {MIN_STATIC_LINE_SPEED:g} m/s{f' ({floor})' if floor else ''} the lines "
                "cannot stretch at the release: give opening_altitude_m, so that a free fall "
                "builds the snatch speed",
            )
        snatch, angle = spec.speed, 0.0
    from ramair.inflation.opening import MAX_SNATCH_SPEED

    if snatch > MAX_SNATCH_SPEED:
        raise AnalysisError(
            f"the free fall reaches {snatch:.0f} m/s at the opening altitude, beyond the "
            f"{MAX_SNATCH_SPEED:g} m/s an opening is modelled for: open higher, or give a "
            "larger fall_drag_area_m2 (a drogue)"
        )
    opening = inflate(system, Deployment(snatch, line_stretch, angle), environment=env)
    hist = opening.history
    t_open = opening.full_open_time
    upto = hist.t <= t_open + 1e-12
    t_o, h_o = hist.t[upto], hist.altitude[upto]
    distance = float(np.interp(t_open, hist.t, hist.distance))
    throw = throw + distance * forward
    drift = drift + _wind_drift(env, t_o, h_o)
    settle = settling(
        system,
        env,
        line_stretch - opening.height_lost,
        opening.final_speed,
        opening.final_angle,
        math.atan2(forward[1], forward[0]),
    )
    return DeploymentPhase(
        height_loss=release_altitude - settle.altitude,
        throw=throw,
        drift=drift + settle.drift,
        free_fall_time=t_fall,
        opening_time=t_open,
        settling_time=settle.time,
        snatch_speed=snatch,
        snatch_angle=angle,
        settling_glide=settle.glide,
        computed=True,
        warnings=(
            (
                f"the opening ended on a path {math.degrees(opening.final_angle):.0f}° below "
                f"the horizontal; the settling starts from {math.degrees(MAX_START_PATH):.0f}° "
                "(the steepest the 6-DOF starts from), so h_d is approximate",
            )
            if settle.steepened
            else ()
        ),
    )


@dataclass(frozen=True)
class Settling:
    """The settling into steady glide: its duration (s), the altitude it ends at (m MSL),
    the wind's drift over it (N-E, m) and the distance glided through the air (m)."""

    time: float
    altitude: float
    drift: np.ndarray
    glide: np.ndarray  # N-E, m
    steepened: bool = False  # the opening's path was steeper than MAX_START_PATH


def _unsettled(states: np.ndarray, wind: np.ndarray, trim, env: Environment) -> np.ndarray:
    """Records whose air-relative speed or path angle lies outside the band of the trimmed
    glide at their height (SETTLED_SPEED, SETTLED_PATH)."""
    from ramair.dynamics.eom import S6
    from ramair.dynamics.history import canopy_velocity_ned

    air = canopy_velocity_ned(states) - wind
    v = np.linalg.norm(air, axis=1)
    gamma = np.arctan2(air[:, 2], np.hypot(air[:, 0], air[:, 1]))
    density = np.asarray(env.density(-states[:, S6.Z]), dtype=float)
    v_trim = trim.V * np.sqrt(trim.density / density)
    return (np.abs(v / v_trim - 1.0) > SETTLED_SPEED) | (np.abs(gamma - trim.gamma) > SETTLED_PATH)


def settling(
    system: System,
    env: Environment,
    altitude: float,
    speed: float,
    angle: float,
    heading: float,
    dt: float = SETTLING_DT,
) -> Settling:
    """The 6-DOF from full open at `altitude` (m MSL), air-relative `speed` (m/s) on a path
    `angle` (rad) below the horizontal towards `heading` (rad), wings level at the trimmed
    incidence, until the glide is steady (SETTLED_SPEED, SETTLED_PATH)."""
    from ramair.dynamics.eom import S6
    from ramair.dynamics.equilibrium import trimmed_state
    from ramair.dynamics.integrate import simulate
    from ramair.dynamics.model import DynamicsModel
    from ramair.dynamics.stepping import RUNNING
    from ramair.environment.wind import tabulated
    from ramair.frames import body_to_ned

    model = DynamicsModel.from_system(system, altitude, environment=env)
    _, trim = trimmed_state(model, 0.0, altitude, heading)
    # the canopy leaves the opening at its trimmed incidence to the path the opening ended
    # on; the 6-DOF's Euler angles stop at 80° of pitch, so a steeper path starts at
    # MAX_START_PATH with the same speed (the part of the glide this changes is the
    # settling glide, which the plan does not count)
    path = min(angle, MAX_START_PATH)
    pitch = trim.alpha - path
    air_ned = speed * np.array(
        [math.cos(path) * math.cos(heading), math.cos(path) * math.sin(heading), math.sin(path)]
    )
    x = np.zeros(model.state_layout.size)
    x[S6.Z], x[S6.THETA], x[S6.PSI] = -altitude, pitch, heading
    w0 = env.wind_at(np.array([altitude]))[0]
    x[S6.U : S6.W + 1] = body_to_ned(0.0, pitch, heading).T @ (air_ned + w0)
    heights = np.linspace(env.ground - 10.0, altitude + 10.0, 400)
    air_profile = tabulated(env.wind, heights)
    every = max(1, round(0.1 / dt))
    steps = round(SETTLING_CHUNK / dt / every) * every  # whole records a piece
    # Nothing here depends on time (no controls, no gusts, a wind of height alone), so
    # flying on from a piece's last state repeats the steps of one long run exactly.
    pieces, flown, last_out = [], 0.0, 0.0  # last_out: time of the last record outside
    while True:
        history = simulate(model, x, steps * dt, dt=dt, record_every=every, wind=air_profile)
        valid = history.valid[0]
        piece = (history.states[0][valid], history.t[valid] + flown, history.wind[0][valid])
        if pieces:  # a piece's first record is the last one of the piece before
            piece = tuple(a[1:] for a in piece)
        out = _unsettled(piece[0], piece[2], trim, env)
        pieces.append((*piece, out))
        if out.any():
            last_out = float(piece[1][np.flatnonzero(out)[-1]])
        x, flown = piece[0][-1], float(piece[1][-1])
        if (
            history.status[0] != RUNNING
            or flown >= SETTLING_LIMIT - 1e-9
            or flown - last_out >= SETTLED_HOLD
        ):
            break
    states, t, wind, unsettled = (np.concatenate(parts) for parts in zip(*pieces, strict=True))
    last = np.flatnonzero(unsettled)
    h = -states[:, S6.Z]
    if last.size and last[-1] == t.size - 1:
        why = history.reason()
        raise AnalysisError(
            f"the canopy did not settle into steady glide after opening ({why} at "
            f"t = {t[-1]:.0f} s, {h[-1]:.0f} m MSL)"
        )
    k = int(last[-1]) + 1 if last.size else 0
    drift = np.trapezoid(wind[: k + 1, :2], t[: k + 1], axis=0) if k else np.zeros(2)
    moved = np.array([states[k, S6.X] - states[0, S6.X], states[k, S6.Y] - states[0, S6.Y]])
    return Settling(float(t[k]), float(h[k]), drift, moved - drift, angle > MAX_START_PATH)
