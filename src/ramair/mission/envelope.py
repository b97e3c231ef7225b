"""The brake envelope and the launch acceptability region (LAR).

With the brakes free to change with height, the ground points a system can reach from a
release point form a convex set whose support function in the horizontal direction n is

    σ(n) = ∫ max_δ (u_δ + v_wind·n)/w_δ dh   from z_g + h_a up to h₀ − h_d
           + ∫ v_wind·n/w_0 dh              from z_g up to z_g + h_a,

u_δ, w_δ the trimmed glide at brake δ and each height's density (the approach reserve is
flown at zero brakes, as `plan` takes it). At zero brakes throughout this is σ₀(n) = R + d·n,
`plan`'s footprint circle; braking can only add to it, and does where the extra drift of a
slower sink outweighs the glide it costs — downwind in a strong wind. The LAR is the set of
release points from which the target lies in that set with a margin m: the reflection of
the set {x: x·n ≤ σ(n) − m} about the target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ramair.errors import AnalysisError
from ramair.mission.geometry import GlideTable

#: Directions the support function is evaluated in, brake deflections tried, and the
#: heights the envelope is integrated over (with the ends of its two parts).
DIRECTIONS = 180
BRAKE_STEPS = 10
HEIGHTS = 241


@dataclass(frozen=True)
class BrakeEnvelope:
    """σ(n) (m) against the direction θ of n (rad, clockwise from north), with σ₀(n) at zero
    brakes, and the brake (deg) that is best at the top of the glide in each direction."""

    theta: np.ndarray
    support: np.ndarray
    zero_brake: np.ndarray

    def boundary(self, margin: float = 0.0) -> np.ndarray:
        """(m, 2) (north, east) points of the set {x: x·n ≤ σ(n) − margin}, from the support
        function: x(θ) = (σ − m)·n + σ'·n⊥. σ may be negative in some directions (a wind
        the canopy cannot make way against): the set then lies away from the release point.
        A margin larger than the set's inradius leaves no set; the points then cross."""
        s = self.support - margin
        dtheta = self.theta[1] - self.theta[0]
        ds = (np.roll(s, -1) - np.roll(s, 1)) / (2 * dtheta)
        n = np.column_stack([np.cos(self.theta), np.sin(self.theta)])
        t = np.column_stack([-np.sin(self.theta), np.cos(self.theta)])
        return s[:, None] * n + ds[:, None] * t

    @property
    def gain(self) -> np.ndarray:
        """σ(n) − σ₀(n): how much farther braking reaches in each direction, m (≥ 0)."""
        return self.support - self.zero_brake


def brake_envelope(
    system,
    table: GlideTable,
    bottom: float,
    approach_top: float,
    top: float,
    directions: int = DIRECTIONS,
) -> BrakeEnvelope:
    """The brake envelope of `system` in the column of air of `table` (its densities and
    winds), gliding from `top` down to `approach_top` with the brakes free and on to
    `bottom` at zero brakes (all m MSL)."""
    from ramair.steady.trim import brake_sweep

    sweep = brake_sweep(system, np.linspace(0.0, system.brakes.max, BRAKE_STEPS), 0.0)
    usable = [t for t in sweep.trims if t is not None and not t.stalled]
    if not usable or usable[0].brake != 0.0:
        raise AnalysisError("the system has no unstalled trim at zero brakes")
    u0 = np.array([t.u for t in usable])  # at the trims' density
    w0 = np.array([t.w for t in usable])
    rho_trim = usable[0].density
    theta = np.linspace(0.0, 2 * np.pi, directions, endpoint=False)
    n = np.column_stack([np.cos(theta), np.sin(theta)])
    # a coarser grid than the plan's is enough for the envelope, and keeps it fast
    h = np.unique(np.r_[np.linspace(bottom, top, HEIGHTS), approach_top])
    density = np.interp(h, table.altitude, table.density)
    wind = np.column_stack([np.interp(h, table.altitude, table.wind[:, k]) for k in (0, 1)])
    scale = np.sqrt(rho_trim / density)  # V ∝ 1/√ρ
    v_n = wind @ n.T  # (k, m)

    def integrate(f: np.ndarray, lo: float, hi: float) -> np.ndarray:
        inside = (h >= lo) & (h <= hi)
        return np.trapezoid(f[inside], h[inside], axis=0)

    # glide part: max over brakes of (u_δ + v·n)/w_δ at each height, (k, m)
    best = np.full(v_n.shape, -np.inf)
    for u, w in zip(u0, w0, strict=True):
        best = np.maximum(best, u / w + v_n / (w * scale[:, None]))
    zero = u0[0] / w0[0] + v_n / (w0[0] * scale[:, None])
    drift_only = v_n / (w0[0] * scale[:, None])
    support = integrate(best, approach_top, top) + integrate(drift_only, bottom, approach_top)
    zero_support = integrate(zero, approach_top, top) + integrate(drift_only, bottom, approach_top)
    return BrakeEnvelope(theta, support, zero_support)
