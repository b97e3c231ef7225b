"""The steady glide as an equilibrium of the equations of motion: the starting state of a run.

The trim of §6 (eq 16) is an equilibrium of the rigid-body equations by construction: in a
steady glide every point of the system sees the same air velocity. The tabulated
aerodynamics of the 6-DOF differ from the analytical model by interpolation only, so the
trim is refined by Newton iteration on (V, α, Θ) until the accelerations vanish. The 9-DOF
adds the payload's relative pitch θ_r (it hangs where gravity, its drag and the joint's
spring balance about the confluence point), found the same way from θ_r = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ramair.dynamics.eom import S6
from ramair.dynamics.model import DynamicsModel, TwoBodyModel
from ramair.dynamics.two_body import S9
from ramair.errors import AnalysisError, InputError
from ramair.frames import body_to_ned
from ramair.quantities import Quantity, quantity
from ramair.steady.trim import TrimResult, trim


def glide_state(
    V: float, alpha: float, pitch: float, altitude: float, heading: float = 0.0
) -> np.ndarray:
    """State of a wings-level glide: speed V (m/s), α and body pitch Θ (rad), heading (rad)."""
    x = np.zeros(S6.R + 1)
    x[S6.Z] = -altitude
    x[S6.THETA] = pitch
    x[S6.PSI] = heading
    x[S6.U] = V * np.cos(alpha)
    x[S6.W] = V * np.sin(alpha)
    return x


def trimmed_state(
    model: DynamicsModel,
    brake: float = 0.0,
    altitude: float = 0.0,
    heading: float = 0.0,
    wind: np.ndarray | None = None,
) -> tuple[np.ndarray, TrimResult]:
    """The equilibrium glide of `model` at symmetric brakes `brake` (rad), its canopy
    quarter chord at `altitude` (m), flying towards `heading` (rad) in a uniform `wind`
    (NED, m/s; the air-relative glide is the same). Returns the state and the §6 trim."""
    _require(model, DynamicsModel)
    t = trim(model.system, brake, altitude, aero=model.aero)
    w = np.zeros(3) if wind is None else np.asarray(wind, dtype=float)

    def state(z):
        V, a, th = z
        x = glide_state(V, a, th, altitude, heading)
        # add the wind to the ground-relative body velocity (wings level)
        x[S6.U : S6.W + 1] += body_to_ned(0.0, th, heading).T @ w
        return x

    z = _newton(model, state, (S6.U, S6.W, S6.Q), [t.V, t.alpha, t.alpha - t.gamma], brake, w)
    return state(z), t


def two_body_state(
    model: TwoBodyModel,
    brake: float = 0.0,
    altitude: float = 0.0,
    heading: float = 0.0,
    wind: np.ndarray | None = None,
) -> tuple[np.ndarray, TrimResult]:
    """The equilibrium glide of the 9-DOF `model` (arguments as `trimmed_state`'s): the
    canopy's (V, α, Θ) and the payload's relative pitch θ_r with the accelerations zero.
    Returns the state and the §6 trim it started from."""
    _require(model, TwoBodyModel)
    t = trim(model.system, brake, altitude, aero=model.aero)
    w = np.zeros(3) if wind is None else np.asarray(wind, dtype=float)

    def state(z):
        V, a, th, rel = z
        x = np.zeros(model.state_layout.size)
        x[: S6.R + 1] = glide_state(V, a, th, altitude, heading)
        x[S9.U : S9.W + 1] += body_to_ned(0.0, th, heading).T @ w
        x[S9.THETA_R] = rel
        return x

    z0 = [t.V, t.alpha, t.alpha - t.gamma, 0.0]
    z = _newton(model, state, (S9.U, S9.W, S9.Q, S9.Q_P), z0, brake, w)
    return state(z), t


def _require(model, cls) -> None:
    if not isinstance(model, cls):
        raise InputError(
            "model", model.name, f"this equilibrium is the {cls.name}'s: use model.equilibrium"
        )


def _newton(model, state, rows, z0, brake, wind) -> np.ndarray:
    """The unknowns z (first three V, α, Θ; then others, all angles) that zero the
    derivative's `rows` at state(z), by Newton's method from z0."""
    rows = list(rows)

    def residual(z):
        return model.state_derivative(state(z), brake, brake, wind=wind)[rows]

    z = np.array(z0, dtype=float)
    steps = (1e-6,) + (1e-7,) * (len(z) - 1)
    for _ in range(30):
        r = residual(z)
        if np.max(np.abs(r)) < 1e-10:
            return z
        J = np.empty((len(z), len(z)))
        for k, h in enumerate(steps):
            dz = np.zeros(len(z))
            dz[k] = h
            J[:, k] = (residual(z + dz) - residual(z - dz)) / (2 * h)
        z = z - np.linalg.solve(J, r)
    raise AnalysisError(
        f"the {model.name} equilibrium glide did not converge from the §6 trim "
        f"(largest acceleration left {np.max(np.abs(residual(z))):.3g})"
    )


@dataclass(frozen=True)
class EquilibriumOffset:
    """How far a model's own equilibrium glide lies from the §6 trim (`ramair trim`):
    speed V (m/s), incidence α and glide angle γ (rad) of each, and the payload's angle to
    the canopy θ_r (rad; zero in the 6-DOF)."""

    model: str
    V: float
    V_trim: float
    alpha: float
    alpha_trim: float
    gamma: float
    gamma_trim: float
    theta_r: float

    QUANTITIES: ClassVar[tuple[Quantity, ...]] = (
        quantity("V", "speed V, equilibrium", "m/s", 3),
        quantity("V_trim", "speed V, §6 trim", "m/s", 3),
        quantity("alpha_deg", "incidence α, equilibrium", "deg", 2),
        quantity("alpha_trim_deg", "incidence α, §6 trim", "deg", 2),
        quantity("gamma_deg", "glide angle γ, equilibrium", "deg", 2),
        quantity("gamma_trim_deg", "glide angle γ, §6 trim", "deg", 2),
        quantity("theta_r_deg", "payload's angle to the canopy θ_r", "deg", 2),
    )

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "V": self.V,
            "V_trim": self.V_trim,
            "alpha_deg": math.degrees(self.alpha),
            "alpha_trim_deg": math.degrees(self.alpha_trim),
            "gamma_deg": math.degrees(self.gamma),
            "gamma_trim_deg": math.degrees(self.gamma_trim),
            "theta_r_deg": round(math.degrees(self.theta_r), 9) + 0.0,  # no "-0.00"
        }


def equilibrium_offset(model, state: np.ndarray, trim_result: TrimResult) -> EquilibriumOffset:
    """The equilibrium `state` of `model` (calm air, wings level) beside the §6 trim."""
    u, w = state[S6.U], state[S6.W]
    alpha = float(np.arctan2(w, u))
    layout = model.state_layout.index
    theta_r = float(state[layout.THETA_R]) if "THETA_R" in layout.__members__ else 0.0
    return EquilibriumOffset(
        model=model.name,
        V=float(np.hypot(u, w)),
        V_trim=float(trim_result.V),
        alpha=alpha,
        alpha_trim=float(trim_result.alpha),
        gamma=float(alpha - state[S6.THETA]),
        gamma_trim=float(trim_result.gamma),
        theta_r=theta_r,
    )
