"""A steady turn flown in the 6-DOF: one side's brake pulled and held until the turn settles.

The counterpart of eq (19) (`ramair.steady.turn`), keeping what eq (19) drops: sideslip,
roll damping and the roll the yaw brings, the payload's pendulum, the apparent masses. The
system starts trimmed, the brake of one side is pulled over a second and held; the turn is
read over the last `window` seconds once its rate has stopped changing. The deflection is
signed: positive pulls the right side and turns right (heading increasing), negative the
left; rates and bank carry that sign.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ramair.environment import Environment
from ramair.errors import AnalysisError, InputError
from ramair.quantities import Quantity
from ramair.system import System

#: Seconds flown and the final window the turn is read over.
DURATION, WINDOW = 90.0, 20.0
#: The turn counts as settled when its rate varies by less than this over the window.
SETTLED_RATE = 0.02  # fraction of the mean rate
#: The window's middle is within this of the altitude asked (m).
ALTITUDE_TOLERANCE = 10.0


@dataclass(frozen=True)
class FlownTurn:
    """A settled 6-DOF turn: rate (rad/s, + right), radius (m), bank (rad, + right wing
    down), sideslip β (rad, + air from the right), incidence α (rad), speed V and rate of
    descent w (m/s), at the window's mean altitude (m)."""

    asymmetric: float
    turn_rate: float
    radius: float
    bank: float
    sideslip: float
    alpha: float
    V: float
    w: float
    altitude: float
    rate_variation: float
    model: str = "6dof"

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        Quantity("direction", "turn direction"),
        Quantity("turn_rate_deg_s", "turn rate r", "deg/s", 2),
        Quantity("radius_m", "radius", "m", 1),
        Quantity("bank_deg", "bank φ", "deg", 1),
        Quantity("sideslip_deg", "sideslip β", "deg", 2),
        Quantity("alpha_deg", "angle of attack α", "deg", 2),
        Quantity("V", "speed V", "m/s", 2),
        Quantity("w", "rate of descent w", "m/s", 2),
        Quantity("altitude_m", "at altitude", "m", 0),
    )

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "asym_deg": math.degrees(self.asymmetric),
            "direction": "right" if self.turn_rate > 0 else "left",
            "turn_rate_deg_s": math.degrees(self.turn_rate),
            "radius_m": self.radius,
            "bank_deg": math.degrees(self.bank),
            "sideslip_deg": math.degrees(self.sideslip),
            "alpha_deg": math.degrees(self.alpha),
            "V": self.V,
            "w": self.w,
            "altitude_m": self.altitude,
            "rate_variation": self.rate_variation,
        }


def flown_turn(
    system: System,
    asymmetric: float,
    altitude: float = 1000.0,
    dt: float = 0.02,
    duration: float = DURATION,
    window: float = WINDOW,
    model: str = "6dof",
) -> FlownTurn:
    """Fly `system` trimmed in the dynamics `model` ("6dof" or "9dof"), pull one side's
    brake to `asymmetric` (rad; + right side) over 1 s from t = 2 s and hold it; read the
    turn over the last `window` s. The run starts high enough that the window's middle is
    at `altitude` (m, within 10 m)."""
    from ramair.dynamics.eom import S6
    from ramair.dynamics.history import canopy_velocity_ned
    from ramair.dynamics.inputs import ControlSchedule, Ramp
    from ramair.dynamics.integrate import simulate
    from ramair.dynamics.protocol import build_model

    size = abs(asymmetric)
    if not 0 < size <= system.brakes.max:
        raise InputError(
            "asym_deg",
            math.degrees(asymmetric),
            f"must be non-zero and within ±{math.degrees(system.brakes.max):g}",
        )
    # start so that the window's middle is at `altitude`: first guess from the glide's sink,
    # then corrected by what the run lost (a turn sinks faster)
    from ramair.steady.trim import trim

    side = "right" if asymmetric > 0 else "left"
    controls = ControlSchedule((Ramp(2.0, 1.0, size, side),))
    middle = duration - window / 2
    start = altitude + trim(system, 0.0, altitude).w * middle
    env = Environment(ground=altitude - 3000.0)
    for _ in range(3):
        dynamics = build_model(system, model, start, environment=env)
        x0, _ = dynamics.equilibrium(0.0, start)
        history = simulate(dynamics, x0, duration, dt=dt, controls=controls, record_every=5)
        if int(history.status[0]) != 0:
            raise AnalysisError(f"the flown turn did not finish: {history.reason()}")
        reached = float(np.interp(middle, history.t, -history.states[0][:, S6.Z]))
        if abs(reached - altitude) < ALTITUDE_TOLERANCE:
            break
        start += altitude - reached
    s = history.states[0]
    t = history.t
    last = t >= t[-1] - window
    heading = np.unwrap(s[:, S6.PSI])
    rate = np.gradient(heading, t)
    mean_rate = float(np.mean(rate[last]))
    variation = float(np.ptp(rate[last]) / abs(mean_rate)) if mean_rate else math.inf
    if not variation < SETTLED_RATE:
        raise AnalysisError(
            f"the turn did not settle within {duration:g} s: its rate still varies by "
            f"{100 * variation:.0f} % over the last {window:g} s"
        )
    v_ned = canopy_velocity_ned(s)
    ground = np.hypot(v_ned[last, 0], v_ned[last, 1])
    speed = np.linalg.norm(s[last, S6.U : S6.W + 1], axis=1)
    return FlownTurn(
        asymmetric=float(asymmetric),
        turn_rate=mean_rate,
        radius=float(np.mean(ground) / abs(mean_rate)),
        bank=float(np.mean(s[last, S6.PHI])),
        sideslip=float(np.mean(np.arcsin(s[last, S6.V] / speed))),
        alpha=float(np.mean(np.arctan2(s[last, S6.W], s[last, S6.U]))),
        V=float(np.mean(speed)),
        w=float(np.mean(v_ned[last, 2])),
        altitude=float(np.mean(-s[last, S6.Z])),
        rate_variation=variation,
        model=model,
    )
