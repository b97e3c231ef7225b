"""Linear modes about a trimmed glide: numerical Jacobian → eigenvalues → named modes.

The position states and the heading are ignorable (the glide does not depend on them); the
air density is held at the trim altitude. The remaining eight states split into the
longitudinal set (Θ, u, w, q) and the lateral one (φ, v, p, r); each eigenvector is assigned
to the set holding most of its (scaled) magnitude and named:

* longitudinal, oscillatory, by what the eigenvector moves: the phugoid exchanges speed and
  flight path at nearly constant incidence (|Δα| small beside |Δγ|, γ = Θ − α), the pendulum
  swings the system in pitch through the air (|Δα| comparable to |Δγ|, or larger). The
  oscillation with the smallest |Δα|/|Δγ| is the phugoid when that ratio is below
  PHUGOID_RATIO; the others are pendulum modes. Non-oscillatory longitudinal roots are
  "longitudinal subsidence". Naming by period instead fails on a heavy system: at 1808 kg
  with Lissaman & Brown's apparent masses the slower oscillation (24 s, ζ 0.96) is the
  pitch-and-incidence one, and the 7.9 s oscillation at nearly constant α is the phugoid
  (with Barrows' masses that pendulum is overdamped: two real roots);
* lateral (real roots by speed, which for them is what the eigenvector says: the fastest
  is all roll rate): an oscillation is the Dutch roll; of the real roots the fastest is the
  roll subsidence and the slowest the spiral.

The 9-DOF adds the payload's relative angles and its rates (the relative pitch and its rate
to the longitudinal set, relative roll and yaw to the lateral). A mode is a relative mode
when most of its kinetic energy is the payload turning against the canopy:
Σ I_J,i |Δ(ω_p − ω_c)_i|² (the payload's inertia about the confluence point J) above
m |Δv_c|² + Σ I_C,i |Δω_c,i|² (the whole system moving as one, about the canopy); it is
named by the axis holding most of that energy: "payload pitch", "payload roll" or "payload
yaw" (with "subsidence" for a real root). Energy, not angles, tells: a soft joint lets the
canopy roll and pitch about J while the payload hangs level (the 6-DOF's pendulum and
Dutch roll — large relative rates, but of the canopy's large inertia about J), and a
nearly point-like payload twisting about its own axis holds no energy worth a name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ramair.dynamics.eom import PA, S6
from ramair.dynamics.protocol import Dynamics
from ramair.dynamics.two_body import P9, S9
from ramair.errors import InputError
from ramair.quantities import Quantity, quantity
from ramair.steady.trim import TrimResult

#: The dynamic states of the 6-DOF (position and heading are ignorable), by set.
LONGITUDINAL = (S6.THETA, S6.U, S6.W, S6.Q)
LATERAL = (S6.PHI, S6.V, S6.P, S6.R)
STATES = (S6.PHI, S6.THETA, S6.U, S6.V, S6.W, S6.P, S6.Q, S6.R)
#: The 9-DOF's besides: the relative angles (the payload's rates go with them).
RELATIVE_LONGITUDINAL = (S9.THETA_R, S9.Q_P)
RELATIVE_LATERAL = (S9.PHI_R, S9.PSI_R, S9.P_P, S9.R_P)
RELATIVE_ANGLES = {S9.PHI_R: "payload roll", S9.THETA_R: "payload pitch", S9.PSI_R: "payload yaw"}
ANGLES = (S6.PHI, S6.THETA, *RELATIVE_ANGLES)
#: Above this |Δα|/|Δγ| an oscillation moves the incidence too much to be a phugoid.
PHUGOID_RATIO = 0.5


def dynamic_states(model: Dynamics) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The longitudinal and lateral dynamic states of `model`, as offsets of its state."""
    if model.state_layout.size > S6.R + 1:
        return LONGITUDINAL + RELATIVE_LONGITUDINAL, LATERAL + RELATIVE_LATERAL
    return LONGITUDINAL, LATERAL


@dataclass(frozen=True)
class Mode:
    """One eigenvalue λ = σ ± iω_d of the linearised motion."""

    name: str
    eigenvalue: complex
    period_s: float | None  # 2π/ω_d for an oscillation
    damping_ratio: float
    time_to_half_s: float | None  # ln 2/(−σ) if it decays
    time_to_double_s: float | None  # ln 2/σ if it grows

    COLUMNS: ClassVar[tuple[Quantity, ...]] = (
        quantity("name", "mode"),
        quantity("eigenvalue_text", "eigenvalue"),
        quantity("period_s", "period", "s", 2),
        quantity("damping_ratio", "damping ratio", "", 3),
        quantity("halving_text", "t½ / t×2", "s"),
    )

    def to_row(self) -> dict:
        """`to_dict` with the eigenvalue as σ ± ωi and the time to half (or ×2 to double)."""
        lam = self.eigenvalue
        if self.time_to_half_s:
            halving = f"{self.time_to_half_s:.2f}"
        elif self.time_to_double_s:
            halving = f"×2 in {self.time_to_double_s:.2f}"
        else:
            halving = "—"
        return {
            **self.to_dict(),
            # a real (non-oscillating) mode is one number, not σ ± 0i
            "eigenvalue_text": (
                f"{lam.real:.3f}" if lam.imag == 0.0 else f"{lam.real:.3f} ± {abs(lam.imag):.3f}i"
            ),
            "halving_text": halving,
        }

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "eigenvalue": [self.eigenvalue.real, self.eigenvalue.imag],
            "period_s": self.period_s,
            "damping_ratio": self.damping_ratio,
            "time_to_half_s": self.time_to_half_s,
            "time_to_double_s": self.time_to_double_s,
        }


@dataclass(frozen=True)
class ModesResult:
    """The named modes, the Jacobian over the dynamic states, the equilibrium state they
    are taken about and the §6 trim it was refined from."""

    modes: tuple[Mode, ...]
    jacobian: np.ndarray
    state: np.ndarray
    brake: float
    trim: TrimResult | None = None

    def named(self, name: str) -> Mode:
        for m in self.modes:
            if m.name == name:
                return m
        raise KeyError(name)

    def to_dict(self) -> dict:
        return {
            "brakes_deg": float(np.degrees(self.brake)),
            "modes": [m.to_dict() for m in self.modes],
        }


def jacobian(model: Dynamics, state: np.ndarray, brake: float, states=None) -> np.ndarray:
    """∂ẋ/∂x over the dynamic states (default STATES, the 6-DOF's eight) by central
    differences: steps of 1e-5 m/s in the speeds, 1e-6 rad and rad/s in the rest."""
    states = list(STATES if states is None else states)
    n = len(states)
    J = np.empty((n, n))
    speeds = (S6.U, S6.V, S6.W)
    for j, k in enumerate(states):
        step = 1e-5 if k in speeds else 1e-6
        dx = np.zeros(state.size)
        dx[k] = step
        f1 = model.state_derivative(state + dx, brake, brake)
        f0 = model.state_derivative(state - dx, brake, brake)
        J[:, j] = (f1[states] - f0[states]) / (2 * step)
    return J


#: Below this |λ| (1/s) a root is neutral: a free coordinate, as a joint axis with neither
#: spring nor damper (its "damping ratio" and times would be round-off).
NEUTRAL = 1e-6


def _mode(name: str, lam: complex) -> Mode:
    sigma, wd = lam.real, abs(lam.imag)
    wn = abs(lam)
    if wn < NEUTRAL:
        return Mode(f"{name.removesuffix(' subsidence')} (neutral)", 0j, None, 0.0, None, None)
    return Mode(
        name=name,
        eigenvalue=complex(sigma, wd) if wd > 0 else complex(sigma, 0.0),
        period_s=2 * np.pi / wd if wd > 1e-9 else None,
        damping_ratio=float(-sigma / wn) if wn > 0 else 0.0,
        time_to_half_s=float(np.log(2) / -sigma) if sigma < 0 else None,
        time_to_double_s=float(np.log(2) / sigma) if sigma > 0 else None,
    )


def incidence_to_path(vector: np.ndarray, state: np.ndarray, states=STATES) -> float:
    """|Δα|/|Δγ| of an eigenvector (over `states`) about the glide `state`: the incidence
    change α = atan(w/u) beside the flight-path change γ = Θ − α (complex amplitudes, so
    that their phases count)."""
    d = dict(zip(states, vector, strict=True))
    u0, w0 = state[S6.U], state[S6.W]
    d_alpha = (u0 * d[S6.W] - w0 * d[S6.U]) / (u0 * u0 + w0 * w0)
    d_gamma = d[S6.THETA] - d_alpha
    return float(abs(d_alpha) / max(abs(d_gamma), 1e-300))


def relative_angle(vector: np.ndarray, states, model: Dynamics) -> int | None:
    """The relative angle (RELATIVE_ANGLES) whose axis holds most of an eigenvector's
    kinetic energy of the payload turning against the canopy, if that energy exceeds the
    system's moving as one; else None. vector: over `states`, unscaled; relative rates as
    differences of body rates (the modes are taken about an equilibrium where the payload
    hangs within a degree of its rigged place)."""
    d = dict(zip(states, vector, strict=True))
    if S9.Q_P not in d:
        return None
    prm = model.params
    mp = prm[P9.MP]
    about_j = np.diag(prm[P9.IJ : P9.IJ + 9].reshape(3, 3))
    zc, xc = prm[PA.RPZ], prm[PA.RPX]
    about_c = (
        mp * zc * zc + prm[P9.ICX] + prm[P9.IAIRX],
        mp * (xc * xc + zc * zc) + prm[P9.ICY] + prm[P9.IAIRY],
        mp * xc * xc + prm[P9.ICZ] + prm[P9.IAIRZ],
    )
    axes = {S9.PHI_R: (S9.P_P, S6.P), S9.THETA_R: (S9.Q_P, S6.Q), S9.PSI_R: (S9.R_P, S6.R)}
    relative = {
        k: about_j[i] * abs(d[own] - d[canopy]) ** 2
        for i, (k, (own, canopy)) in enumerate(axes.items())
    }
    speeds = sum(abs(d[k]) ** 2 for k in (S6.U, S6.V, S6.W))
    system = (mp + prm[P9.MC]) * speeds + sum(
        i * abs(d[k]) ** 2 for i, k in zip(about_c, (S6.P, S6.Q, S6.R), strict=True)
    )
    if sum(relative.values()) <= system:
        return None
    return max(relative, key=relative.get)


def modes(model: Dynamics, brake: float = 0.0, altitude: float | None = None) -> ModesResult:
    """The named linear modes of the glide of `model` (6-DOF or 9-DOF) at symmetric brakes
    `brake` (rad), about the model's own equilibrium."""
    h = model.reference_altitude if altitude is None else altitude
    x0, trim = model.equilibrium(brake, h)
    lon_states, lat_states = dynamic_states(model)
    states = tuple(sorted(lon_states + lat_states))
    J = jacobian(model, x0, brake, states)
    lam, vec = np.linalg.eig(J)
    # scale the states so that angles, speeds and rates weigh alike: angles by 1 rad, speeds
    # by V, rates by V/R
    V0 = float(np.hypot(x0[S6.U], x0[S6.W]))
    R0 = float(np.linalg.norm(model.payload_offset))
    weights = np.array(
        [1.0 if k in ANGLES else (1 / V0 if k in (S6.U, S6.V, S6.W) else R0 / V0) for k in states]
    )
    lon_idx = [states.index(k) for k in lon_states]
    lat_idx = [states.index(k) for k in lat_states]
    lon, lat, relative = [], [], []
    seen = set()
    shape = {}  # eigenvalue → |Δα|/|Δγ| of its eigenvector
    for i, ev in enumerate(lam):
        if ev.imag < -1e-9:
            continue  # take each complex pair once
        key = (round(ev.real, 9), round(abs(ev.imag), 9))
        if key in seen:
            continue
        seen.add(key)
        which = relative_angle(vec[:, i], states, model)
        if which is not None:
            relative.append((RELATIVE_ANGLES[which], complex(ev)))
            continue
        v = np.abs(vec[:, i]) * weights
        (lon if np.sum(v[lon_idx] ** 2) >= np.sum(v[lat_idx] ** 2) else lat).append(complex(ev))
        shape[complex(ev)] = incidence_to_path(vec[:, i], x0, states)
    named: list[Mode] = []
    osc = sorted([ev for ev in lon if abs(ev.imag) > 1e-6], key=lambda ev: shape[ev])
    for j, ev in enumerate(osc):
        phugoid = j == 0 and shape[ev] < PHUGOID_RATIO
        named.append(_mode("phugoid" if phugoid else "pendulum", ev))
    for ev in sorted([ev for ev in lon if abs(ev.imag) <= 1e-6], key=lambda ev: ev.real):
        named.append(_mode("longitudinal subsidence", ev))
    for ev in [ev for ev in lat if abs(ev.imag) > 1e-6]:
        named.append(_mode("dutch roll", ev))
    real = sorted([ev for ev in lat if abs(ev.imag) <= 1e-6], key=lambda ev: ev.real)
    for j, ev in enumerate(real):
        name = (
            "roll"
            if j == 0 and len(real) > 1
            else ("spiral" if j == len(real) - 1 else "lateral subsidence")
        )
        named.append(_mode(name, ev))
    for name, ev in sorted(relative, key=lambda m: (m[0], m[1].real)):
        named.append(_mode(name if abs(ev.imag) > 1e-6 else f"{name} subsidence", ev))
    unique = []  # a free axis gives a double zero root: name it once
    for m in named:
        if not any(u.name == m.name and u.eigenvalue == m.eigenvalue for u in unique):
            unique.append(m)
    return ModesResult(modes=tuple(unique), jacobian=J, state=x0, brake=float(brake), trim=trim)


#: RK4's stability limit on the negative real axis is |λ|·dt ≈ 2.785 (±2.83 on the imaginary
#: axis); this margin below it keeps the fastest mode's error small as well as bounded.
RK4_STABLE = 2.5


def stable_time_step(model: Dynamics, brake: float = 0.0, altitude: float | None = None):
    """The largest time step (s) at which the batched RK4 stays stable for `model` gliding
    at brakes `brake` (rad): RK4_STABLE over the fastest eigenvalue's modulus."""
    h = model.reference_altitude if altitude is None else altitude
    x0, _ = model.equilibrium(brake, h)
    lon_states, lat_states = dynamic_states(model)
    J = jacobian(model, x0, brake, tuple(sorted(lon_states + lat_states)))
    fastest = float(np.max(np.abs(np.linalg.eigvals(J))))
    return RK4_STABLE / fastest if fastest > 0 else np.inf


def check_time_step(model: Dynamics, dt: float, brake: float = 0.0, altitude=None) -> None:
    """Refuse a time step `dt` (s) too large for RK4 on this system's fastest mode."""
    limit = stable_time_step(model, brake, altitude)
    if dt > limit:
        raise InputError(
            "dt",
            dt,
            f"is too large for this system: its fastest mode needs dt <= {limit:.3g} s "
            "for the RK4 integration to stay stable",
        )
